//! Measurements computed from a series, the same for every code.

pub mod biaxial;
pub mod collision;
pub mod motion;
pub mod staged;
