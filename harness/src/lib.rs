//! # dembench harness
//!
//! Case loading, the backends that run a case, closed-form references, measurement, comparison
//! and verdicts. The `dembench` binary (`main.rs`) is a thin CLI over this library.
//!
//! The flow: `case.toml` → [`case::load`] → [`case::build::build`] (validation, engine scene) →
//! [`backend::engine::run`] (series.csv, summary.json) → [`verify::compare`] against
//! [`reference`] → verdicts.

// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod backend;
pub mod bench;
pub mod case;
pub mod compare;
pub mod cpu;
pub mod measure;
pub mod prepare;
pub mod reference;
pub mod report;
pub mod series;
pub mod stability;
pub mod summary;
pub mod sweep;
pub mod translate;
pub mod verify;
pub mod vtk;
