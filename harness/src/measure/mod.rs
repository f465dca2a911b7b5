//! Measurements computed from a series, the same for every code.

pub mod collision;
pub mod motion;
