//! Studies: many runs of one case, each through the [`crate::runner`], summarised.
//!
//! - [`dt_sweep`]: the case over a range of time steps, with errors, costs and fitted orders.
//! - [`bulk_sweep`]: a bulk case's macroscopic answers over Δt and the engine's settings,
//!   against the finest run and the sample's noise floor ([`bulk_report`] writes it).
//! - [`stability`]: one parameter swept to its extremes, each run classified.
//! - [`bulk_map`]: a bulk case's parameter taken to its extremes against Δt·ω_max, each run
//!   stable, inaccurate against its finest run and noise floor, or unstable ([`map_report`]
//!   writes it).

pub mod bulk_map;
pub mod bulk_report;
pub mod bulk_sweep;
pub mod dt_sweep;
pub mod map_report;
pub mod stability;
