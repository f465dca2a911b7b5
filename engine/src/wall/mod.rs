//! Walls: infinite planes, finite rectangles and cylinders ([`shape`]), and triangle meshes
//! ([`mesh`]).
//!
//! A plane wall is a point on the plane and a unit normal pointing into the half-space where
//! the particles live. A sphere of radius r at x touches the wall when its signed distance
//! d = (x − p)·n is below r; the overlap is δ = r − d. A rectangle and a cylinder give the
//! distance to their nearest surface point in the same way ([`shape`]). For the contact law the
//! wall has infinite mass and radius, so the reduced mass is m and the reduced radius is r.
//!
//! A wall may move (see [`control`]): `velocity` is its current velocity, which the contact laws
//! see as the velocity of the second body.

pub mod control;
pub mod mesh;
pub mod shape;
pub mod triangle;

pub use control::{
    Cycles, Pressure, StressControl, WallArea, WallControl, WallDrive, WallMotion, WallStage, Wave,
};

pub use mesh::{MeshError, MeshGrid, MeshHit, TriangleMesh};
pub use shape::{Nearest, WallShape};

use crate::Vec3;

/// A wall of a simple shape: an infinite plane unless `shape` says otherwise.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Wall {
    pub name: String,
    /// A point on the plane, the rectangle's centre, or a point on the cylinder's axis [m].
    pub point: Vec3,
    /// Unit normal pointing towards the particles (a rectangle's either side); a cylinder's
    /// axis.
    pub normal: Vec3,
    /// The plane, a rectangle or a cylinder.
    #[serde(default)]
    pub shape: WallShape,
    /// The wall's partner index in the E* table (see [`crate::material::ModulusTable`]).
    pub partner: usize,
    /// The wall's velocity [m/s]; zero for a fixed wall.
    pub velocity: Vec3,
    /// A frictionless wall takes only the normal part of the contact law.
    pub frictionless: bool,
    /// R* of a contact with this wall as a fraction of the particle's radius: 1 (the limit of
    /// R1·R2/(R1 + R2) for R2 → ∞, the engine's, LIGGGHTS's and LAMMPS's), or ½ (YADE's walls,
    /// which give the sphere's radius to both bodies of the contact geometry).
    pub reduced_radius_factor: f64,
}

impl Wall {
    /// Creates a wall; the normal is normalised. Returns `None` for a zero normal.
    pub fn new(name: impl Into<String>, point: Vec3, normal: Vec3, partner: usize) -> Option<Self> {
        let len = normal.norm();
        if !(len > 0.0) || !len.is_finite() {
            return None;
        }
        Some(Wall {
            name: name.into(),
            point,
            normal: normal / len,
            partner,
            velocity: Vec3::zeros(),
            frictionless: false,
            reduced_radius_factor: 1.0,
            shape: WallShape::Plane,
        })
    }

    /// A cylinder of `radius` about the axis through `point` along `axis` (normalised), between
    /// the axial coordinates `span` from `point` (`[-∞, ∞]` for an infinite one). `None` for a
    /// zero axis, a radius that is not positive, or an empty span.
    pub fn cylinder(
        name: impl Into<String>,
        point: Vec3,
        axis: Vec3,
        radius: f64,
        span: [f64; 2],
        partner: usize,
    ) -> Option<Self> {
        if !(radius > 0.0 && radius.is_finite() && span[0] < span[1]) {
            return None;
        }
        let mut wall = Wall::new(name, point, axis, partner)?;
        wall.shape = WallShape::Cylinder { radius, span };
        Some(wall)
    }

    /// A rectangle centred on `point` in the plane of `normal`, with half-sides `half` along
    /// `edge` (its part in the plane, normalised) and along normal × edge. `None` for a zero
    /// normal, an edge along the normal, or a half-side that is not positive.
    pub fn rectangle(
        name: impl Into<String>,
        point: Vec3,
        normal: Vec3,
        edge: Vec3,
        half: [f64; 2],
        partner: usize,
    ) -> Option<Self> {
        let mut wall = Wall::new(name, point, normal, partner)?;
        let in_plane = edge - wall.normal * edge.dot(&wall.normal);
        let len = in_plane.norm();
        if !(len > 1e-12 * edge.norm()) || !half.iter().all(|h| *h > 0.0 && h.is_finite()) {
            return None;
        }
        wall.shape = WallShape::Rectangle {
            edge: in_plane / len,
            half,
        };
        Some(wall)
    }

    /// The nearest point of the wall's surface to `x`: the unit normal from there into the
    /// wall and the distance ([`shape`]).
    #[inline(always)]
    pub fn nearest(&self, x: &Vec3) -> Nearest {
        self.shape.nearest(&self.point, &self.normal, x)
    }

    /// Whether the wall is an infinite plane (the only shape that walls can drive or
    /// stress-control).
    pub fn is_plane(&self) -> bool {
        self.shape == WallShape::Plane
    }

    /// The coordinate axis (0, 1, 2) the normal lies along, or `None` for a tilted wall.
    pub fn axis(&self) -> Option<usize> {
        (0..3).find(|&a| (self.normal[a].abs() - 1.0).abs() < 1e-12)
    }

    /// Signed distance of a point from the plane, positive on the particle side [m]; the plane
    /// of the normal through the point for a rectangle or a cylinder (see [`Wall::nearest`]).
    #[inline(always)]
    pub fn distance(&self, x: &Vec3) -> f64 {
        (x - self.point).dot(&self.normal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_is_signed_along_the_normal() {
        let w = Wall::new("floor", Vec3::zeros(), Vec3::new(0.0, 0.0, 2.0), 0).unwrap();
        assert_eq!(w.normal, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(w.distance(&Vec3::new(3.0, 1.0, 0.25)), 0.25);
        assert_eq!(w.distance(&Vec3::new(0.0, 0.0, -1.0)), -1.0);
        assert!(Wall::new("bad", Vec3::zeros(), Vec3::zeros(), 0).is_none());
    }
}
