//! What `dembench bench` writes: `bench.json`.

use serde::{Deserialize, Serialize};

/// One code's benchmark result. Throughputs are `None` where the run did not finish.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchResult {
    pub code: String,
    pub status: super::CodeStatus,
    pub message: Option<String>,
    pub particles: usize,
    pub steps: u64,
    pub wall_seconds: Option<f64>,
    pub cpu_seconds: Option<f64>,
    pub particle_steps_per_second: Option<f64>,
    pub particle_steps_per_cpu_second: Option<f64>,
    /// Engine throughput over this code's, wall and CPU.
    pub engine_ratio_wall: Option<f64>,
    pub engine_ratio_cpu: Option<f64>,
    pub final_kinetic_energy: Option<f64>,
    /// The engine's wall seconds by phase of the step.
    #[serde(default)]
    pub phases: Option<super::Phases>,
}

/// The whole benchmark, as written to `bench.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchReport {
    pub case: String,
    pub threads_engine: usize,
    pub results: Vec<BenchResult>,
}
