//! # dembench harness
//!
//! Case loading, the codes that run a case, closed-form references, measurement, comparison,
//! verdicts, studies and reports. The `dembench` binary (`main.rs`, `cli/`) is a thin CLI over
//! this library.
//!
//! The flow: `case.toml` → [`case::load`] → [`case::build::build`] (validation, engine scene) →
//! [`runner::run_case`] (the engine and each [`backend::Code`]: series.csv, summary.json) →
//! [`compare`] against [`reference`] and the engine → [`outcome`] verdicts → [`report`].
//! [`verify`] runs every case; [`study`] sweeps one; [`bench`] times them.
//!
//! Dependencies run one way: `outcome` and `case` are leaves; `measure`, `reference`,
//! `translate` and `series` sit on them; `backend` runs codes; `compare` judges; `runner` runs a
//! case; `study` and `verify` run many; `report` writes what they produced and imports none of
//! them.

// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod alloc;
pub mod backend;
pub mod baseline;
pub mod bench;
pub mod case;
#[cfg(feature = "polars")]
pub mod columnar;
pub mod compare;
pub mod cpu;
pub mod diff;
pub mod interrupt;
pub mod measure;
pub mod outcome;
pub mod particles;
pub mod plan;
pub mod prepare;
pub mod prepare_silo;
pub mod reference;
pub mod report;
pub mod runner;
pub mod series;
pub mod study;
pub mod translate;
pub mod verify;
pub mod vtk;
