//! Contacts: geometry, the contact laws, their parameters and their composition.
//!
//! - [`geometry`]: overlap, normal, contact point and relative velocities of a pair.
//! - [`context`]: what a law sees of the step (t, Δt, per-particle fields).
//! - [`normal`]: the normal laws, one file each, with their parameter structs.
//! - [`friction`]: sliding, rolling and torsion resistance, and their Coulomb spring.
//! - [`law`]: the composition of a law from its parts.
//! - [`select`]: the laws a scene can name, and the choice of the concrete law once per run.
//! - [`param`]: the checks the parameter structs share.
//! - [`real`]: the floating-point type the laws compute in (f64 or f32).
//!
//! See the crate docs, "Adding a contact law".

pub mod context;
pub mod friction;
pub mod geometry;
pub mod law;
pub mod normal;
pub mod param;
pub mod real;
pub mod select;

pub use context::{ContactContext, StepContext};
pub use geometry::{ContactKinematics, PairProperties};
pub use law::{ContactForce, ContactHistory, ContactLaw, Law};
pub use param::ParamError;
pub use select::{with_law, FrictionLoad, LawSpec, LawVisitor, NormalModel, TangentialModel};

/// What a contact's history must be, for a whole law and for each of its parts: plain data,
/// copied into the slot of a contact that survives a neighbour-list rebuild, shared across
/// threads, and serialisable for checkpoints (the simulation's `checkpoint` module). Implemented
/// for every type that is all of these.
pub trait History:
    Copy
    + Default
    + Send
    + Sync
    + std::fmt::Debug
    + serde::Serialize
    + serde::de::DeserializeOwned
    + 'static
{
}

impl<T> History for T where
    T: Copy
        + Default
        + Send
        + Sync
        + std::fmt::Debug
        + serde::Serialize
        + serde::de::DeserializeOwned
        + 'static
{
}
