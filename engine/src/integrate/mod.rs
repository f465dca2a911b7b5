//! Time integration.

pub mod verlet;
