//! Studies: many runs of one case, each through the [`crate::runner`], summarised.
//!
//! - [`dt_sweep`]: the case over a range of time steps, with errors, costs and fitted orders.
//! - [`stability`]: one parameter swept to its extremes, each run classified.

pub mod dt_sweep;
pub mod stability;
