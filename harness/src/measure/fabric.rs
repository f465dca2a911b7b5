//! The fabric of a packing from its positions: the coordination number and the fabric tensor,
//! the same for every code.
//!
//! F = (1/C) Σ_c n_c ⊗ n_c over the C overlapping particle pairs (the contact criterion of
//! [`super::clusters`]), n_c the unit branch vector (Satake 1982; the engine's
//! `engine::observe::stress::fabric`, which an engine run's own positions reproduce). Its trace
//! is 1: I/3 for normals spread evenly over the sphere, I/2 in the x–z plane of 2D discs.
//!
//! In a box loaded along the axial axis a, the fabric anisotropy is
//! a_F = F_aa − mean(F_ll) over the lateral axes l (the two others in 3D, the other in-plane
//! axis in 2D): zero for an isotropic fabric, positive when the contact normals lean towards
//! the axial direction. For an axisymmetric fabric it is (3/2)·F'_aa, F' the deviator.

use engine::boundary::PeriodicBox;
use engine::Vec3;
use nalgebra::Matrix3;

/// The fabric columns of a biaxial-family series, after `coordination`.
pub const COLUMNS: [&str; 4] = ["fabric_xx", "fabric_yy", "fabric_zz", "fabric_anisotropy"];

/// The contacts of one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fabric {
    pub contacts: usize,
    pub particles: usize,
    /// F; zero without contacts.
    pub tensor: Matrix3<f64>,
}

impl Fabric {
    /// Z = 2C/N.
    pub fn coordination(&self) -> f64 {
        2.0 * self.contacts as f64 / self.particles.max(1) as f64
    }
}

/// The fabric of particles at `positions` (inside the periodic box, if there is one).
pub fn of_positions(positions: &[Vec3], radii: &[f64], periodic: Option<&PeriodicBox>) -> Fabric {
    let mut sum = Matrix3::zeros();
    let mut contacts = 0;
    super::clusters::for_each_bond(positions, radii, periodic, |_, _, d| {
        let n = d.normalize();
        sum += n * n.transpose();
        contacts += 1;
    });
    Fabric {
        contacts,
        particles: positions.len(),
        tensor: if contacts > 0 {
            sum / contacts as f64
        } else {
            sum
        },
    }
}

/// a_F = F_aa − mean(F_ll) (see the module docs).
pub fn anisotropy(f: &Matrix3<f64>, axial: usize, two_d: bool) -> f64 {
    let lateral: Vec<usize> = (0..3)
        .filter(|&k| k != axial && !(two_d && k == 1))
        .collect();
    f[(axial, axial)] - lateral.iter().map(|&k| f[(k, k)]).sum::<f64>() / lateral.len() as f64
}

/// The row of [`COLUMNS`].
pub fn row(f: &Matrix3<f64>, axial: usize, two_d: bool) -> [f64; 4] {
    [f[(0, 0)], f[(1, 1)], f[(2, 2)], anisotropy(f, axial, two_d)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two chains, along z and along x, of three spheres each, apart from each other: four
    /// contacts, two along each axis, F = diag(½, 0, ½), and a_F = ½ − ¼ about z in 3D, 0 in
    /// 2D (the x–z plane).
    #[test]
    fn two_chains() {
        let r = 1.0;
        let mut x = Vec::new();
        for k in 0..3 {
            x.push(Vec3::new(0.0, 0.0, 1.9 * k as f64));
            x.push(Vec3::new(10.0 + 1.9 * k as f64, 0.0, 0.0));
        }
        let f = of_positions(&x, &[r; 6], None);
        assert_eq!(f.contacts, 4);
        assert!((f.coordination() - 8.0 / 6.0).abs() < 1e-15);
        let want = Matrix3::from_diagonal(&Vec3::new(0.5, 0.0, 0.5));
        assert!((f.tensor - want).abs().max() < 1e-15, "{}", f.tensor);
        assert!((anisotropy(&f.tensor, 2, false) - 0.25).abs() < 1e-15);
        assert!(anisotropy(&f.tensor, 2, true).abs() < 1e-15);
        assert_eq!(of_positions(&x[..1], &[r], None).tensor, Matrix3::zeros());
    }
}
