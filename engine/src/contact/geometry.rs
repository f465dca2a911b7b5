//! Contact geometry: overlap, normal and the normal relative velocity.
//!
//! For spheres a and b at x_a, x_b with radii r_a, r_b, the unit normal points from a to b,
//! n = (x_b − x_a)/|x_b − x_a|, and the overlap is δ = r_a + r_b − |x_b − x_a|. The approach speed
//! is δ̇ = (v_a − v_b)·n, positive while the bodies move towards each other.
//!
//! For a sphere a against a plane wall with normal n_w (pointing at the particle), the normal from
//! the sphere into the wall is n = −n_w, the overlap is δ = r_a − (x_a − p)·n_w and δ̇ = v_a·n.

use crate::wall::PlaneWall;
use crate::Vec3;

/// The kinematics of one contact at the current positions and velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactKinematics {
    /// Unit normal from body a to body b.
    pub normal: Vec3,
    /// Overlap δ > 0 [m].
    pub overlap: f64,
    /// Approach speed δ̇ = dδ/dt [m/s], positive while approaching.
    pub approach_speed: f64,
}

/// The properties of the pair that the laws need, resolved once per contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairProperties {
    /// m* [kg]; m for a wall contact.
    pub reduced_mass: f64,
    /// R* [m]; r for a wall contact.
    pub reduced_radius: f64,
    /// Partner indices into the E* table: materials, then walls.
    pub partner_a: usize,
    pub partner_b: usize,
}

/// Sphere–sphere kinematics, or `None` when the spheres do not overlap.
#[inline(always)]
pub fn sphere_sphere(
    xa: &Vec3,
    xb: &Vec3,
    ra: f64,
    rb: f64,
    va: &Vec3,
    vb: &Vec3,
) -> Option<ContactKinematics> {
    let d = xb - xa;
    let dist2 = d.norm_squared();
    let reach = ra + rb;
    if dist2 >= reach * reach {
        return None;
    }
    let dist = dist2.sqrt();
    let normal = d / dist;
    Some(ContactKinematics {
        normal,
        overlap: reach - dist,
        approach_speed: (va - vb).dot(&normal),
    })
}

/// Sphere–wall kinematics, or `None` when the sphere does not touch the wall.
#[inline(always)]
pub fn sphere_wall(x: &Vec3, r: f64, v: &Vec3, wall: &PlaneWall) -> Option<ContactKinematics> {
    let overlap = r - wall.distance(x);
    if overlap <= 0.0 {
        return None;
    }
    let normal = -wall.normal;
    Some(ContactKinematics {
        normal,
        overlap,
        approach_speed: v.dot(&normal),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_spheres_overlap_and_approach() {
        let k = sphere_sphere(
            &Vec3::new(-4.0e-4, 0.0, 0.0),
            &Vec3::new(4.0e-4, 0.0, 0.0),
            5.0e-4,
            5.0e-4,
            &Vec3::new(0.5, 0.0, 0.0),
            &Vec3::new(-0.5, 0.0, 0.0),
        )
        .unwrap();
        assert_eq!(k.normal, Vec3::new(1.0, 0.0, 0.0));
        assert!((k.overlap - 2.0e-4).abs() < 1e-18);
        assert_eq!(k.approach_speed, 1.0);
        assert!(sphere_sphere(
            &Vec3::zeros(),
            &Vec3::new(1.0, 0.0, 0.0),
            0.5,
            0.5,
            &Vec3::zeros(),
            &Vec3::zeros()
        )
        .is_none());
    }

    #[test]
    fn sphere_on_floor() {
        let floor = PlaneWall::new("floor", Vec3::zeros(), Vec3::new(0.0, 0.0, 1.0), 1).unwrap();
        let k = sphere_wall(
            &Vec3::new(0.3, 0.2, 4.0e-4),
            5.0e-4,
            &Vec3::new(0.0, 0.0, -1.0),
            &floor,
        )
        .unwrap();
        assert_eq!(k.normal, Vec3::new(0.0, 0.0, -1.0));
        assert!((k.overlap - 1.0e-4).abs() < 1e-18);
        assert_eq!(k.approach_speed, 1.0);
    }
}
