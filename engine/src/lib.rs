//! # dembench engine
//!
//! A discrete element method (DEM) engine for granular materials after Stefan Luding's discrete
//! particle model. Spheres move under Newton's and Euler's equations, gravity, planar walls and
//! pairwise contact laws.
//!
//! The module tree follows the physics:
//! - [`state`]: particle state as structure-of-arrays.
//! - [`material`]: materials and the mixing rules for E*, R* and m*.
//! - [`dimension`]: 2D (discs in the x–z plane) or 3D (spheres).
//! - [`wall`]: infinite planar walls.
//! - [`wall_control`]: fixed, strain-controlled and stress-controlled walls.
//! - [`neighbor`]: the cell list and the Verlet neighbour list.
//! - [`contact`]: contact geometry and the contact laws (one file per law).
//! - [`integrate`]: the time integrator (velocity Verlet).
//! - [`real`]: the floating-point type of the contact laws (f64 or f32).
//! - [`timestep`]: the critical and recommended time step of a scene.
//! - [`stability`]: detection of runs that go unstable.
//! - [`observe`]: energies, the contact stress tensor and coordination, and the per-step view
//!   handed to observers.
//! - [`simulation`]: the scene description and one time step, composed once per run.
//! - [`prescribed`]: a contact law driven along a prescribed overlap path (loading loops).
//!
//! The engine does no I/O; the harness turns case files into a [`simulation::Scene`].

// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod contact;
pub mod dimension;
pub mod integrate;
pub mod material;
pub mod neighbor;
pub mod observe;
pub mod prescribed;
pub mod real;
pub mod simulation;
pub mod stability;
pub mod state;
pub mod timestep;
pub mod wall;
pub mod wall_control;

/// The vector type used throughout the engine.
pub type Vec3 = nalgebra::Vector3<f64>;
