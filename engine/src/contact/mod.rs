//! Contacts: geometry, the contact laws, and their composition.
//!
//! A contact law is composed of parts (see [`law`]); each part lives in a file named after its
//! physics, e.g. [`normal::hertz`] for the Hertz normal force.

pub mod geometry;
pub mod law;
pub mod normal;
pub mod tangential;
pub mod tangential_spring;

pub use geometry::{ContactKinematics, PairProperties};
pub use law::{ContactForce, ContactHistory, ContactLaw, Law};
