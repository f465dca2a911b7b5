//! Periodic boundaries: a box [lo, hi) that repeats along any subset of x, y and z.
//!
//! A particle that leaves the box through one face comes back through the opposite one, and two
//! particles interact through their nearest images (the minimum-image convention, Allen &
//! Tildesley, *Computer Simulation of Liquids*, 2nd ed., OUP 2017, §1.6.3): along a periodic
//! axis of length L the separation d = x_b − x_a is taken as d − L·round(d/L). The convention is
//! unambiguous while every interaction reaches less than L/2, so a box must be longer than twice
//! the largest reach, 2·(2·r_max + range + skin), along each periodic axis
//! ([`PeriodicBox::check_reach`]).
//!
//! How the engine uses it:
//! - positions are wrapped into the box at each neighbour-list rebuild (never between them, so
//!   the list's displacement criterion keeps working), and each wrap is counted per particle
//!   ([`PeriodicBox::wrap`]) so that unwrapped positions, and with them the potential energy of
//!   gravity along a periodic axis, stay continuous;
//! - the pair pass adds to a pair's separation d = x_b − x_a the image shift −L·round(d/L)
//!   ([`PeriodicBox::separation`]): zero, exactly, for a pair inside the box, so an interior
//!   pair computes the same bits as without periodicity, and antisymmetric, so a pair seen from
//!   its other body computes the mirrored contact bit for bit;
//! - contact history is keyed by particle ids, so a wrap (a jump of L in a position) leaves
//!   every spring as it was.
//!
//! The cell is fixed. A deforming cell (Lees–Edwards shear, or cell vectors that change in time)
//! fits the same design: the shift becomes a function of the time and of the image index, and
//! the velocity of an image gains the cell's velocity across the boundary.

use crate::Vec3;

/// A box that is periodic along the axes marked in `periodic`; along the other axes `lo` and
/// `hi` mean nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicBox {
    pub lo: Vec3,
    pub hi: Vec3,
    pub periodic: [bool; 3],
}

impl PeriodicBox {
    /// A box periodic along the given axes.
    pub fn new(lo: Vec3, hi: Vec3, periodic: [bool; 3]) -> Self {
        PeriodicBox { lo, hi, periodic }
    }

    /// The box's length along axis k [m].
    #[inline(always)]
    pub fn length(&self, k: usize) -> f64 {
        self.hi[k] - self.lo[k]
    }

    /// What the engine cannot run: a periodic axis of non-positive or non-finite length, or one
    /// shorter than twice the reach (the minimum image would be ambiguous).
    pub fn check_reach(&self, reach: f64) -> Result<(), String> {
        for k in 0..3 {
            if !self.periodic[k] {
                continue;
            }
            let axis = ["x", "y", "z"][k];
            let l = self.length(k);
            if !(l > 0.0) || !l.is_finite() {
                return Err(format!(
                    "periodic box along {axis}: length {l} m, expected a finite positive length"
                ));
            }
            if !(l > 2.0 * reach) {
                return Err(format!(
                    "periodic box along {axis}: length {l} m is not above twice the reach of a \
                     pair, 2·(2·r_max + range + skin) = {} m (the nearest image would be \
                     ambiguous); make the box longer or the skin smaller",
                    2.0 * reach
                ));
            }
        }
        Ok(())
    }

    /// The shift that takes the second body of a pair with separation `d` = x_b − x_a to its
    /// nearest image: −L·round(d/L) along each periodic axis, exactly zero where |d| < L/2.
    #[inline(always)]
    pub fn image_shift(&self, d: &Vec3) -> Vec3 {
        let mut s = Vec3::zeros();
        for k in 0..3 {
            if self.periodic[k] {
                let l = self.length(k);
                s[k] = -l * (d[k] / l).round();
            }
        }
        s
    }

    /// The nearest-image separation of x_b from x_a: exactly −(the separation of x_a from x_b).
    #[inline(always)]
    pub fn separation(&self, xa: &Vec3, xb: &Vec3) -> Vec3 {
        let d = xb - xa;
        d + self.image_shift(&d)
    }

    /// Brings `x` into [lo, hi) along the periodic axes, and adds the number of box lengths it
    /// moved by (+1 for a particle that left through the upper face) to `image`.
    pub fn wrap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        for k in 0..3 {
            if !self.periodic[k] {
                continue;
            }
            let l = self.length(k);
            let n = ((x[k] - self.lo[k]) / l).floor();
            if n != 0.0 {
                x[k] -= n * l;
                image[k] += n as i32;
            }
            // Round-off may leave x just at hi (x = hi − tiny − n·L rounding up).
            if x[k] >= self.hi[k] {
                x[k] -= l;
                image[k] += 1;
            }
        }
    }

    /// The unwrapped position: x plus the box lengths the particle has crossed.
    #[inline(always)]
    pub fn unwrapped(&self, x: &Vec3, image: &[i32; 3]) -> Vec3 {
        let mut u = *x;
        for k in 0..3 {
            if self.periodic[k] {
                u[k] += image[k] as f64 * self.length(k);
            }
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> PeriodicBox {
        PeriodicBox::new(
            Vec3::new(-1.0, 0.0, 2.0),
            Vec3::new(1.0, 3.0, 6.0),
            [true, false, true],
        )
    }

    #[test]
    fn the_nearest_image_is_within_half_a_box() {
        let b = unit_box();
        let d = b.separation(&Vec3::new(0.9, 0.5, 2.1), &Vec3::new(-0.9, 2.5, 5.9));
        assert!((d - Vec3::new(0.2, 2.0, -0.2)).norm() < 1e-12, "{d}");
        // Inside the box the shift is exactly zero: the same bits as without periodicity.
        let (xa, xb) = (Vec3::new(0.1, 0.2, 3.0), Vec3::new(0.3, 0.1, 3.7));
        assert_eq!(b.separation(&xa, &xb), xb - xa);
        assert_eq!(b.image_shift(&(xb - xa)), Vec3::zeros());
    }

    #[test]
    fn wrapping_counts_the_crossings_and_unwrapping_undoes_them() {
        let b = unit_box();
        let x0 = Vec3::new(5.5, 7.0, 1.0);
        let (mut x, mut image) = (x0, [0; 3]);
        b.wrap(&mut x, &mut image);
        assert!(x.x >= -1.0 && x.x < 1.0 && x.z >= 2.0 && x.z < 6.0, "{x}");
        assert_eq!(x.y, 7.0, "y is not periodic");
        assert_eq!(image, [3, 0, -1]);
        assert!((b.unwrapped(&x, &image) - x0).norm() < 1e-12);
        // Just below lo by round-off still lands in [lo, hi).
        let (mut x, mut image) = (Vec3::new(-1.0 - 2e-16, 0.0, 2.0), [0; 3]);
        b.wrap(&mut x, &mut image);
        assert!(x.x >= -1.0 && x.x < 1.0, "{}", x.x);
    }

    #[test]
    fn a_box_shorter_than_twice_the_reach_is_refused() {
        let b = unit_box();
        assert!(b.check_reach(0.99).is_ok());
        let e = b.check_reach(1.0).unwrap_err();
        assert!(e.contains("along x") && e.contains("ambiguous"), "{e}");
        let flat = PeriodicBox::new(Vec3::zeros(), Vec3::zeros(), [false, true, false]);
        assert!(flat.check_reach(0.1).unwrap_err().contains("along y"));
    }
}
