//! A checkpoint: a simulation's state after some step, as bytes the caller stores.
//!
//! This is the data type only, so that an observer can receive one without naming the
//! simulation (no link back: the simulation imports this module); `Simulation::checkpoint`
//! writes it and `simulation::resume` continues from it (the module `simulation::checkpoint`
//! says what it keeps).

use serde::{Deserialize, Serialize};

/// A simulation's state after some step, encoded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Steps done.
    pub step: u64,
    /// Particles in the scene.
    pub particles: usize,
    /// The contact law's Rust type: a checkpoint continues only under the law that wrote it.
    pub law: String,
    /// Δt [s] of the run.
    pub dt: f64,
    /// The state, encoded with postcard.
    pub state: Vec<u8>,
}
