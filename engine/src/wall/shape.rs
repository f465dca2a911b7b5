//! The simple shapes of a wall: the infinite plane, the finite rectangle and the cylinder, each
//! as the point of its surface nearest to a sphere's centre.
//!
//! For a sphere of radius r at x, a shape gives the distance d from x to its surface and the
//! unit normal n from the sphere into the wall; the overlap is δ = r − d and the contact law
//! sees n as for a plane. With p the wall's point:
//!
//! - **Plane** (unit normal n̂, one-sided): d = (x − p)·n̂, signed, and n = −n̂. A sphere behind
//!   the plane has d < 0 and a large overlap.
//! - **Rectangle** (centre p, unit normal n̂, unit edge û, v̂ = n̂ × û, half-sides a and b,
//!   both faces): with s_u = (x − p)·û and s_v = (x − p)·v̂, over the face (|s_u| ≤ a and
//!   |s_v| ≤ b) d = |(x − p)·n̂| and n = −sign((x − p)·n̂)·n̂, the plane's numbers on the normal's
//!   side; past an edge or a corner the nearest point is q = p + clamp(s_u, ±a)·û +
//!   clamp(s_v, ±b)·v̂, d = |x − q| and n = (q − x)/d (Ericson, *Real-Time Collision Detection*,
//!   2005, §5.1.4).
//! - **Cylinder** (axis through p along unit â, radius R, axial span [s₀, s₁], both sides):
//!   with s = (x − p)·â, the radial vector ρ = (x − p) − s·â and ê = ρ/|ρ|, inside the span
//!   d = |R − |ρ|| and n = ê from inside (|ρ| < R), −ê from outside; past an end of the span the
//!   nearest point is on its rim, q = p + clamp(s, s₀, s₁)·â + R·ê, and d = |x − q|,
//!   n = (q − x)/d. The span is (−∞, ∞) for an infinite cylinder (LIGGGHTS's
//!   `primitive … zcylinder`, LAMMPS's `wall/gran … zcylinder`).
//!
//! The wall's curvature does not enter R*: as for a plane, R* = r times the wall's
//! `reduced_radius_factor` (LIGGGHTS's choice for its cylinders; LAMMPS's `zcylinder` takes the
//! wall's radius as −2R inside, which changes R* of a Hertz contact by r/(2R)).

use crate::Vec3;
use serde::{Deserialize, Serialize};

/// The shape of a wall (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum WallShape {
    /// The infinite plane through the wall's point with its normal; particles on the normal's
    /// side.
    #[default]
    Plane,
    /// The rectangle centred on the wall's point in the plane of its normal, with half-sides
    /// `half[0]` along the unit `edge` (in the plane) and `half[1]` along normal × edge.
    Rectangle { edge: Vec3, half: [f64; 2] },
    /// The cylinder of `radius` about the axis through the wall's point along its normal (unit),
    /// between the axial coordinates `span[0]` and `span[1]` from that point.
    Cylinder { radius: f64, span: [f64; 2] },
}

/// The nearest point of a wall's surface to a sphere's centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Unit normal from the sphere into the wall.
    pub normal: Vec3,
    /// Distance from the centre to the surface [m]; signed for a plane.
    pub distance: f64,
}

impl WallShape {
    /// The nearest point of the shape to `x`, for a wall at `point` with unit `normal` (the
    /// plane's and the rectangle's normal, the cylinder's axis).
    #[inline(always)]
    pub fn nearest(&self, point: &Vec3, normal: &Vec3, x: &Vec3) -> Nearest {
        let rel = x - point;
        match *self {
            WallShape::Plane => Nearest {
                normal: -normal,
                distance: rel.dot(normal),
            },
            WallShape::Rectangle { edge, half } => {
                let across = normal.cross(&edge);
                let (su, sv, sn) = (rel.dot(&edge), rel.dot(&across), rel.dot(normal));
                if su.abs() <= half[0] && sv.abs() <= half[1] {
                    Nearest {
                        normal: if sn >= 0.0 { -normal } else { *normal },
                        distance: sn.abs(),
                    }
                } else {
                    let q =
                        edge * su.clamp(-half[0], half[0]) + across * sv.clamp(-half[1], half[1]);
                    towards(q - rel, -normal * sn.signum())
                }
            }
            WallShape::Cylinder { radius, span } => {
                let s = rel.dot(normal);
                let radial = rel - normal * s;
                let rho = radial.norm();
                let e = if rho > 0.0 {
                    radial / rho
                } else {
                    perpendicular(normal)
                };
                if s >= span[0] && s <= span[1] {
                    // Inside (gap ≥ 0) the wall lies outwards along ê, outside inwards.
                    let gap = radius - rho;
                    Nearest {
                        normal: if gap >= 0.0 { e } else { -e },
                        distance: gap.abs(),
                    }
                } else {
                    let q = normal * s.clamp(span[0], span[1]) + e * radius;
                    towards(q - rel, -normal * s.signum())
                }
            }
        }
    }
}

/// The nearest point at `to` (from the sphere's centre to the surface); `fallback` when the
/// centre lies on it.
#[inline(always)]
fn towards(to: Vec3, fallback: Vec3) -> Nearest {
    let d = to.norm();
    Nearest {
        normal: if d > 0.0 { to / d } else { fallback },
        distance: d,
    }
}

/// A unit vector perpendicular to the unit `a`.
fn perpendicular(a: &Vec3) -> Vec3 {
    let other = if a.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    a.cross(&other).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    const CYLINDER: WallShape = WallShape::Cylinder {
        radius: 2.0,
        span: [f64::NEG_INFINITY, f64::INFINITY],
    };

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).norm() < 1e-14
    }

    #[test]
    fn a_plane_is_one_sided_and_signed() {
        let n = Vec3::z();
        let at = |z| WallShape::Plane.nearest(&Vec3::zeros(), &n, &Vec3::new(3.0, -1.0, z));
        assert_eq!(at(0.25).distance, 0.25);
        assert_eq!(at(-0.5).distance, -0.5);
        assert_eq!(at(0.25).normal, -n);
    }

    #[test]
    fn inside_a_cylinder_the_normal_points_out_along_the_radius() {
        // A centre at radius 1.5 from the z axis through (1, 1, 0), in the direction (3, 4)/5.
        let p = Vec3::new(1.0, 1.0, 0.0);
        let x = p + Vec3::new(0.9, 1.2, 7.0);
        let hit = CYLINDER.nearest(&p, &Vec3::z(), &x);
        assert!((hit.distance - 0.5).abs() < 1e-15);
        assert!(close(hit.normal, Vec3::new(0.6, 0.8, 0.0)));
    }

    #[test]
    fn outside_a_cylinder_the_normal_points_in() {
        let x = Vec3::new(0.0, -3.0, 0.5);
        let hit = CYLINDER.nearest(&Vec3::zeros(), &Vec3::z(), &x);
        assert_eq!(hit.distance, 1.0);
        assert!(close(hit.normal, Vec3::y()));
    }

    #[test]
    fn past_a_cylinder_end_the_rim_is_nearest() {
        // A tube about z from z = 0 to 1; a centre above the rim at (2, 0, 1), 0.3 up and 0.4 out.
        let tube = WallShape::Cylinder {
            radius: 2.0,
            span: [0.0, 1.0],
        };
        let hit = tube.nearest(&Vec3::zeros(), &Vec3::z(), &Vec3::new(2.4, 0.0, 1.3));
        assert!((hit.distance - 0.5).abs() < 1e-15);
        assert!(close(hit.normal, Vec3::new(-0.8, 0.0, -0.6)));
    }

    #[test]
    fn a_rectangle_face_is_the_plane_to_the_bit_and_its_edges_and_corners_are_radial() {
        let (p, n) = (Vec3::new(0.1, 0.2, 0.3), Vec3::z());
        let rect = WallShape::Rectangle {
            edge: Vec3::x(),
            half: [1.0, 0.5],
        };
        for x in [Vec3::new(0.7, -0.1, 0.55), Vec3::new(-0.8, 0.6, 0.31)] {
            let face = rect.nearest(&p, &n, &x);
            assert_eq!(face, WallShape::Plane.nearest(&p, &n, &x));
        }
        // Below the face: the other side, the normal up.
        let below = rect.nearest(&p, &n, &Vec3::new(0.1, 0.2, 0.0));
        assert!((below.distance - 0.3).abs() < 1e-15);
        assert_eq!(below.normal, n);
        // Past the edge x = 1.1, 0.3 out and 0.4 up: the edge at 0.5 along (−0.6, 0, −0.8).
        let edge = rect.nearest(&p, &n, &Vec3::new(1.4, 0.2, 0.7));
        assert!((edge.distance - 0.5).abs() < 1e-15);
        assert!(close(edge.normal, Vec3::new(-0.6, 0.0, -0.8)));
        // Past the corner (1.1, 0.7, 0.3) by (2, 2, 1)/3·0.3: distance 0.3.
        let off = Vec3::new(2.0, 2.0, 1.0) * 0.1;
        let corner = rect.nearest(&p, &n, &(Vec3::new(1.1, 0.7, 0.3) + off));
        assert!((corner.distance - 0.3).abs() < 1e-15);
        assert!(close(corner.normal, -off / 0.3));
    }

    #[test]
    fn on_the_axis_a_cylinder_picks_a_perpendicular_normal() {
        let hit = CYLINDER.nearest(&Vec3::zeros(), &Vec3::z(), &Vec3::new(0.0, 0.0, 4.0));
        assert_eq!(hit.distance, 2.0);
        assert!(hit.normal.dot(&Vec3::z()).abs() < 1e-15);
        assert!((hit.normal.norm() - 1.0).abs() < 1e-15);
    }
}
