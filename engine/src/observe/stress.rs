//! The stress tensor of a packing from its contacts, its coordination number and its fabric
//! tensor.
//!
//! σ = −(1/V) Σ_c f_c ⊗ l_c, compression positive (Luding, "Micro–macro transition for
//! anisotropic, frictional granular packings", IJSS 41 (2004) 5821, eq. 5, with the sign of soil
//! mechanics). For a particle pair, f is the force on the first particle a and l = x_b − x_a the
//! branch vector (through the nearest image in a periodic box); for a wall contact, f is the
//! force on the particle and l = (r − δ)·n the vector from its centre to the wall plane, so that
//! in static equilibrium the sum over all contacts equals the boundary average: a box side of
//! area A carrying the force F gives σ = F/A.
//! The kinetic (Reynolds) part Σ m v ⊗ v is left out: it vanishes in the quasi-static limit.
//!
//! The fabric tensor is F = (1/C) Σ_c n_c ⊗ n_c over the C particle–particle contacts, n_c the
//! unit branch vector (Satake, "Fabric tensor in granular materials", IUTAM Conference on
//! Deformation and Failure of Granular Materials, Delft 1982; the definition of YADE's
//! `utils.fabricTensor`). Its trace is 1; it is I/3 for contact normals spread evenly over the
//! sphere (I/2 in the x–z plane of 2D discs), and its deviatoric part measures how the normals
//! lean towards the loading direction. A contact is a pair that overlaps, δ > 0, as for the
//! coordination number.

use super::{Body, StepView};
use nalgebra::Matrix3;

/// σ [Pa] of the contacts in a volume V [m³] (an area times the unit thickness in 2D).
pub fn contact_stress(view: &StepView<'_>, volume: f64) -> Matrix3<f64> {
    let r = &view.state.radius;
    let mut sum = Matrix3::zeros();
    for c in view.contacts() {
        let branch = match c.b {
            Body::Particle(b) => view.separation(c.a, b),
            Body::Wall(w) => {
                let x = &view.state.position[c.a];
                view.walls[w].nearest(x).normal * (r[c.a] - c.overlap)
            }
        };
        sum += c.force_on_a * branch.transpose();
    }
    -sum / volume
}

/// The coordination number Z = 2·C/N of the particle–particle contacts.
pub fn coordination(view: &StepView<'_>) -> f64 {
    let n = view.state.len();
    if n == 0 {
        return 0.0;
    }
    let pairs = view
        .interacting_pairs()
        .filter(|(_, p)| p.overlap > 0.0)
        .count();
    2.0 * pairs as f64 / n as f64
}

/// The fabric tensor F = (1/C) Σ n ⊗ n of the particle–particle contacts (δ > 0); zero when
/// there is none.
pub fn fabric(view: &StepView<'_>) -> Matrix3<f64> {
    let mut sum = Matrix3::zeros();
    let mut count = 0usize;
    for (k, p) in view.interacting_pairs() {
        if p.overlap > 0.0 {
            let [a, b] = view.pairs[k];
            let n = view.separation(a as usize, b as usize).normalize();
            sum += n * n.transpose();
            count += 1;
        }
    }
    if count == 0 {
        return sum;
    }
    sum / count as f64
}
