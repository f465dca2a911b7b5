//! Case files: one physical scene each, code-neutral, in SI units.
//!
//! - [`schema`]: the TOML format (serde, unknown fields rejected).
//! - [`load`]: reading a file, with errors that name the file, the field and what was expected.
//! - [`build`]: validation and the translation into an engine [`engine::simulation::Scene`].
//! - [`lattice`]: the seeded particle generator for bulk scenes.
//! - [`gas`]: the seeded random gas of a periodic box.

pub mod build;
pub mod gas;
pub mod lattice;
pub mod load;
pub mod packing;
pub mod pile;
pub mod schema;
mod schema_gas;
mod schema_mesh;
mod schema_pile;
mod schema_run;
mod schema_silo;
mod schema_sweep;
pub mod silo;

pub use load::{load, Case, CaseError};
pub use schema::{CaseFile, CaseKind};
