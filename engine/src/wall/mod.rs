//! Walls: infinite planes, and triangle meshes ([`mesh`]).
//!
//! A wall is a point on the plane and a unit normal pointing into the half-space where the
//! particles live. A sphere of radius r at x touches the wall when its signed distance
//! d = (x − p)·n is below r; the overlap is δ = r − d. For the contact law the wall has infinite
//! mass and radius, so the reduced mass is m and the reduced radius is r.
//!
//! A wall may move (see [`control`]): `velocity` is its current velocity, which the contact laws
//! see as the velocity of the second body.

pub mod control;
pub mod mesh;
pub mod triangle;

pub use control::{
    Cycles, Pressure, StressControl, WallArea, WallControl, WallDrive, WallMotion, WallStage, Wave,
};

pub use mesh::{MeshError, MeshGrid, MeshHit, TriangleMesh};

use crate::Vec3;

/// An infinite plane wall.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct PlaneWall {
    pub name: String,
    /// A point on the plane [m].
    pub point: Vec3,
    /// Unit normal pointing towards the particles.
    pub normal: Vec3,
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

impl PlaneWall {
    /// Creates a wall; the normal is normalised. Returns `None` for a zero normal.
    pub fn new(name: impl Into<String>, point: Vec3, normal: Vec3, partner: usize) -> Option<Self> {
        let len = normal.norm();
        if !(len > 0.0) || !len.is_finite() {
            return None;
        }
        Some(PlaneWall {
            name: name.into(),
            point,
            normal: normal / len,
            partner,
            velocity: Vec3::zeros(),
            frictionless: false,
            reduced_radius_factor: 1.0,
        })
    }

    /// The coordinate axis (0, 1, 2) the normal lies along, or `None` for a tilted wall.
    pub fn axis(&self) -> Option<usize> {
        (0..3).find(|&a| (self.normal[a].abs() - 1.0).abs() < 1e-12)
    }

    /// Signed distance of a point from the plane, positive on the particle side [m].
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
        let w = PlaneWall::new("floor", Vec3::zeros(), Vec3::new(0.0, 0.0, 2.0), 0).unwrap();
        assert_eq!(w.normal, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(w.distance(&Vec3::new(3.0, 1.0, 0.25)), 0.25);
        assert_eq!(w.distance(&Vec3::new(0.0, 0.0, -1.0)), -1.0);
        assert!(PlaneWall::new("bad", Vec3::zeros(), Vec3::zeros(), 0).is_none());
    }
}
