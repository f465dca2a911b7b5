//! Contact geometry: overlap, normal and the normal relative velocity.
//!
//! For spheres a and b at x_a, x_b with radii r_a, r_b, the unit normal points from a to b,
//! n = (x_b − x_a)/|x_b − x_a|, and the overlap is δ = r_a + r_b − |x_b − x_a|. The approach speed
//! is δ̇ = (v_a − v_b)·n, positive while the bodies move towards each other.
//!
//! For a sphere a against a plane wall with normal n_w (pointing at the particle), the normal from
//! the sphere into the wall is n = −n_w, the overlap is δ = r_a − (x_a − p)·n_w and
//! δ̇ = (v_a − v_w)·n, with v_w the wall's velocity.
//!
//! **Range.** A law may act before the bodies touch, up to a gap of `range` [m] (see
//! [`crate::contact::normal::NormalForce::range`]): the kinematics exist while δ > −range, so
//! the overlap of a contact can be negative. For the laws that act only in contact, range = 0
//! and a contact is δ > 0.
//!
//! **Contact point.** The contact point lies in the middle of the overlap, at the distance
//! r − δ/2 from each centre along ±n (LIGGGHTS's convention, for walls too; LAMMPS uses r). The
//! relative velocity of a's contact point against b's is
//! v_rel = (v_a + ω_a × (r_a − δ/2)·n) − (v_b − ω_b × (r_b − δ/2)·n), and its tangential part is
//! v_t = v_rel − (v_rel·n)·n. These are computed on demand, so a law without friction never pays
//! for them.

use super::real::{cast3, Real};
use crate::wall::{TriangleMesh, Wall};
use crate::Vec3;
use nalgebra::Vector3;

/// The kinematics of one contact at the current positions and velocities, in the laws'
/// floating-point type S (computed in f64, see [`crate::contact::real`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactKinematics<S: Real = f64> {
    /// Unit normal from body a to body b.
    pub normal: Vector3<S>,
    /// Overlap δ [m]: positive in contact, above −range for a law that acts at a distance.
    pub overlap: S,
    /// Approach speed δ̇ = dδ/dt [m/s], positive while approaching.
    pub approach_speed: S,
    /// Velocities and angular velocities of both bodies (zero for a wall).
    pub velocity_a: Vector3<S>,
    pub velocity_b: Vector3<S>,
    pub spin_a: Vector3<S>,
    pub spin_b: Vector3<S>,
    /// Distances from the centres to the contact point, r − δ/2 [m].
    pub arm_a: S,
    pub arm_b: S,
}

impl ContactKinematics<f64> {
    /// Kinematics of a purely normal contact with the bodies at rest but for the approach.
    pub fn normal_only(normal: Vec3, overlap: f64, approach_speed: f64) -> Self {
        ContactKinematics {
            normal,
            overlap,
            approach_speed,
            velocity_a: approach_speed * normal,
            velocity_b: Vec3::zeros(),
            spin_a: Vec3::zeros(),
            spin_b: Vec3::zeros(),
            arm_a: 0.0,
            arm_b: 0.0,
        }
    }

    /// The same kinematics rounded to the laws' type S.
    #[inline(always)]
    pub fn cast<S: Real>(&self) -> ContactKinematics<S> {
        ContactKinematics {
            normal: cast3(&self.normal),
            overlap: S::of(self.overlap),
            approach_speed: S::of(self.approach_speed),
            velocity_a: cast3(&self.velocity_a),
            velocity_b: cast3(&self.velocity_b),
            spin_a: cast3(&self.spin_a),
            spin_b: cast3(&self.spin_b),
            arm_a: S::of(self.arm_a),
            arm_b: S::of(self.arm_b),
        }
    }
}

impl<S: Real> ContactKinematics<S> {
    /// v_rel: the velocity of a's contact point relative to b's.
    #[inline(always)]
    pub fn contact_velocity(&self) -> Vector3<S> {
        let n = self.normal;
        (self.velocity_a + self.spin_a.cross(&n) * self.arm_a)
            - (self.velocity_b - self.spin_b.cross(&n) * self.arm_b)
    }

    /// v_t = v_rel − (v_rel·n)·n.
    #[inline(always)]
    pub fn tangential_velocity(&self) -> Vector3<S> {
        let v = self.contact_velocity();
        v - self.normal * v.dot(&self.normal)
    }

    /// ω_a − ω_b.
    #[inline(always)]
    pub fn relative_spin(&self) -> Vector3<S> {
        self.spin_a - self.spin_b
    }
}

/// The properties of the pair that the laws need, resolved once per contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairProperties<S: Real = f64> {
    /// m* [kg]; m for a wall contact.
    pub reduced_mass: S,
    /// R* [m]; r for a wall contact.
    pub reduced_radius: S,
    /// Partner indices into the E* table: materials, then walls.
    pub partner_a: usize,
    pub partner_b: usize,
    /// No friction parts act on this contact (a frictionless wall).
    pub frictionless: bool,
    /// The second body is a wall.
    pub wall: bool,
}

impl PairProperties<f64> {
    /// The same properties in the laws' type S.
    #[inline(always)]
    pub fn cast<S: Real>(&self) -> PairProperties<S> {
        PairProperties {
            reduced_mass: S::of(self.reduced_mass),
            reduced_radius: S::of(self.reduced_radius),
            partner_a: self.partner_a,
            partner_b: self.partner_b,
            frictionless: self.frictionless,
            wall: self.wall,
        }
    }

    /// The properties of particles a and b: m* = m_a·m_b/(m_a + m_b), R* = r_a·r_b/(r_a + r_b).
    #[inline(always)]
    pub fn of_particles(s: &crate::state::ParticleState, a: usize, b: usize) -> Self {
        PairProperties {
            reduced_mass: crate::material::reduced_mass(s.mass[a], s.mass[b]),
            reduced_radius: crate::material::reduced_radius(s.radius[a], s.radius[b]),
            partner_a: s.material[a],
            partner_b: s.material[b],
            frictionless: false,
            wall: false,
        }
    }

    /// The properties of particle i against a wall: m* = m, R* = r (times the wall's factor).
    #[inline(always)]
    pub fn of_wall(s: &crate::state::ParticleState, i: usize, wall: &Wall) -> Self {
        Self::of_surface(
            s,
            i,
            wall.reduced_radius_factor,
            wall.partner,
            wall.frictionless,
        )
    }

    /// The properties of particle i against a triangle mesh, as against a wall.
    #[inline(always)]
    pub fn of_mesh(s: &crate::state::ParticleState, i: usize, mesh: &TriangleMesh) -> Self {
        Self::of_surface(
            s,
            i,
            mesh.reduced_radius_factor,
            mesh.partner,
            mesh.frictionless,
        )
    }

    /// Particle i against a surface (a wall or a mesh): m* = m, R* = r · `factor`.
    #[inline(always)]
    fn of_surface(
        s: &crate::state::ParticleState,
        i: usize,
        factor: f64,
        partner: usize,
        frictionless: bool,
    ) -> Self {
        PairProperties {
            reduced_mass: s.mass[i],
            reduced_radius: s.radius[i] * factor,
            partner_a: s.material[i],
            partner_b: partner,
            frictionless,
            wall: true,
        }
    }
}

/// The state of one body that the contact geometry reads.
#[derive(Clone, Copy, Debug)]
pub struct BodyState<'a> {
    pub position: &'a Vec3,
    pub velocity: &'a Vec3,
    pub spin: &'a Vec3,
    pub radius: f64,
}

impl<'a> BodyState<'a> {
    pub fn new(position: &'a Vec3, velocity: &'a Vec3, spin: &'a Vec3, radius: f64) -> Self {
        BodyState {
            position,
            velocity,
            spin,
            radius,
        }
    }
}

/// Sphere–sphere kinematics, or `None` when the spheres are farther apart than r_a + r_b + range.
#[inline(always)]
pub fn sphere_sphere(a: BodyState<'_>, b: BodyState<'_>, range: f64) -> Option<ContactKinematics> {
    sphere_sphere_at(b.position - a.position, a, b, range)
}

/// Sphere–sphere kinematics for the separation d = x_b − x_a given (in a periodic box, through
/// the nearest image): seen from the other body, −d gives the same contact mirrored, bit for
/// bit.
#[inline(always)]
pub fn sphere_sphere_at(
    d: Vec3,
    a: BodyState<'_>,
    b: BodyState<'_>,
    range: f64,
) -> Option<ContactKinematics> {
    let (ra, rb) = (a.radius, b.radius);
    let dist2 = d.norm_squared();
    let reach = ra + rb + range;
    if dist2 >= reach * reach {
        return None;
    }
    let dist = dist2.sqrt();
    let normal = d / dist;
    let overlap = (ra + rb) - dist;
    Some(ContactKinematics {
        normal,
        overlap,
        approach_speed: (a.velocity - b.velocity).dot(&normal),
        velocity_a: *a.velocity,
        velocity_b: *b.velocity,
        spin_a: *a.spin,
        spin_b: *b.spin,
        arm_a: ra - 0.5 * overlap,
        arm_b: rb - 0.5 * overlap,
    })
}

/// Sphere–wall kinematics, or `None` when the sphere is farther from the wall than r + range.
#[inline(always)]
pub fn sphere_wall(a: BodyState<'_>, wall: &Wall, range: f64) -> Option<ContactKinematics> {
    let nearest = wall.nearest(a.position);
    let overlap = a.radius - nearest.distance;
    if overlap <= -range {
        return None;
    }
    let normal = nearest.normal;
    Some(ContactKinematics {
        normal,
        overlap,
        approach_speed: (a.velocity - wall.velocity).dot(&normal),
        velocity_a: *a.velocity,
        velocity_b: wall.velocity,
        spin_a: *a.spin,
        spin_b: Vec3::zeros(),
        arm_a: a.radius - 0.5 * overlap,
        arm_b: 0.0,
    })
}

/// The kinematics of sphere `a` against a surface point at `normal` (unit, from the sphere
/// into the wall) and `overlap`, the wall moving at `wall_velocity`: a mesh contact, the same
/// as [`sphere_wall`] with that plane.
#[inline]
pub fn sphere_surface(
    a: BodyState<'_>,
    normal: Vec3,
    overlap: f64,
    wall_velocity: Vec3,
) -> ContactKinematics {
    ContactKinematics {
        normal,
        overlap,
        approach_speed: (a.velocity - wall_velocity).dot(&normal),
        velocity_a: *a.velocity,
        velocity_b: wall_velocity,
        spin_a: *a.spin,
        spin_b: Vec3::zeros(),
        arm_a: a.radius - 0.5 * overlap,
        arm_b: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_spheres_overlap_and_approach() {
        let w = Vec3::zeros();
        let k = sphere_sphere(
            BodyState::new(
                &Vec3::new(-4.0e-4, 0.0, 0.0),
                &Vec3::new(0.5, 0.0, 0.0),
                &w,
                5.0e-4,
            ),
            BodyState::new(
                &Vec3::new(4.0e-4, 0.0, 0.0),
                &Vec3::new(-0.5, 0.0, 0.0),
                &w,
                5.0e-4,
            ),
            0.0,
        )
        .unwrap();
        assert_eq!(k.normal, Vec3::new(1.0, 0.0, 0.0));
        assert!((k.overlap - 2.0e-4).abs() < 1e-18);
        assert_eq!(k.approach_speed, 1.0);
        assert_eq!(k.tangential_velocity(), Vec3::zeros());
        assert!((k.arm_a - 4.0e-4).abs() < 1e-18);
        let z = Vec3::zeros();
        let far = Vec3::new(1.0, 0.0, 0.0);
        assert!(sphere_sphere(
            BodyState::new(&z, &z, &z, 0.5),
            BodyState::new(&far, &z, &z, 0.5),
            0.0
        )
        .is_none());
        // Within a law's range the pair interacts at a negative overlap.
        let near = Vec3::new(1.1, 0.0, 0.0);
        let gap = sphere_sphere(
            BodyState::new(&z, &z, &z, 0.5),
            BodyState::new(&near, &z, &z, 0.5),
            0.2,
        )
        .unwrap();
        assert!((gap.overlap + 0.1).abs() < 1e-15);
        assert!(sphere_sphere(
            BodyState::new(&z, &z, &z, 0.5),
            BodyState::new(&near, &z, &z, 0.5),
            0.05
        )
        .is_none());
    }

    #[test]
    fn sphere_on_floor() {
        let floor = Wall::new("floor", Vec3::zeros(), Vec3::new(0.0, 0.0, 1.0), 1).unwrap();
        let spin = Vec3::new(0.0, 100.0, 0.0);
        let k = sphere_wall(
            BodyState::new(
                &Vec3::new(0.3, 0.2, 4.0e-4),
                &Vec3::new(0.0, 0.0, -1.0),
                &spin,
                5.0e-4,
            ),
            &floor,
            0.0,
        )
        .unwrap();
        assert_eq!(k.normal, Vec3::new(0.0, 0.0, -1.0));
        assert!((k.overlap - 1.0e-4).abs() < 1e-18);
        assert_eq!(k.approach_speed, 1.0);
        // Spinning about +y, the bottom of the sphere moves along −x.
        let vt = k.tangential_velocity();
        assert!(
            (vt - Vec3::new(-100.0 * 4.5e-4, 0.0, 0.0)).norm() < 1e-15,
            "{vt}"
        );
        let above = Vec3::new(0.0, 0.0, 6.0e-4);
        let still = Vec3::zeros();
        let body_above = BodyState::new(&above, &still, &spin, 5.0e-4);
        assert!(sphere_wall(body_above, &floor, 0.0).is_none());
        let k = sphere_wall(body_above, &floor, 2.0e-4).unwrap();
        assert!((k.overlap + 1.0e-4).abs() < 1e-18);
    }
}
