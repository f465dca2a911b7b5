//! Measurements computed from a series, the same for every code.

pub mod agglomeration;
pub mod biaxial;
pub mod bulk;
pub mod clusters;
pub mod collision;
pub mod cooling;
pub mod cyclic;
pub mod fabric;
pub mod motion;
pub mod pile;
pub mod silo;
pub mod staged;
