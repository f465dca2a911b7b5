//! What `dembench bench` writes: `bench.json`.

use serde::{Deserialize, Serialize};

/// One run of one code in a benchmark. Throughputs are `None` where the run did not finish.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchResult {
    pub code: String,
    pub status: super::CodeStatus,
    pub message: Option<String>,
    pub particles: usize,
    pub steps: u64,
    /// The threads the code ran on: the engine's pool, YADE's `-j` (the other external codes
    /// run one thread per process).
    #[serde(default)]
    pub threads: Option<usize>,
    /// The MPI ranks of a code under mpirun (`--ranks`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranks: Option<usize>,
    pub wall_seconds: Option<f64>,
    pub cpu_seconds: Option<f64>,
    pub particle_steps_per_second: Option<f64>,
    pub particle_steps_per_cpu_second: Option<f64>,
    /// The reference engine row's throughput over this code's, wall and CPU.
    pub engine_ratio_wall: Option<f64>,
    pub engine_ratio_cpu: Option<f64>,
    pub final_kinetic_energy: Option<f64>,
    /// The engine's wall seconds by phase of the step.
    #[serde(default)]
    pub phases: Option<super::Phases>,
    /// The engine's peak heap during the run, or an external code's peak resident set [bytes].
    #[serde(default)]
    pub peak_memory_bytes: Option<u64>,
    /// `bench --repeat N`: each repeat's particle-steps per CPU-second, in order; the row's
    /// figures are those of the median repeat (by this throughput). Empty for one run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub samples_cpu: Vec<f64>,
    /// Each repeat's particle-steps per wall second, in the same order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub samples_wall: Vec<f64>,
}

impl BenchResult {
    /// Peak memory per particle [bytes].
    pub fn bytes_per_particle(&self) -> Option<f64> {
        self.peak_memory_bytes
            .map(|b| b as f64 / self.particles.max(1) as f64)
    }
}

/// One deck in every code, as written to `bench.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchReport {
    pub case: String,
    /// The thread count of the reference engine row (the first of `--threads`).
    pub threads_engine: usize,
    pub results: Vec<BenchResult>,
    /// With several thread counts: the engine's wall time on the first over that on each
    /// (thread count, speed-up).
    #[serde(default)]
    pub thread_speedup: Vec<(usize, f64)>,
    /// With several thread counts: whether the engine's series is byte-identical on each.
    #[serde(default)]
    pub identical_across_threads: Option<bool>,
}

/// `dembench bench`: its decks, and the scaling study when asked.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct BenchSuite {
    /// What it ran on (CPU, cores, memory, OS) and the date (UTC).
    #[serde(default)]
    pub machine: std::collections::BTreeMap<String, String>,
    #[serde(default)]
    pub date: String,
    pub cases: Vec<BenchReport>,
    /// `--scaling`: the same deck at growing particle counts, one report per count.
    #[serde(default)]
    pub scaling: Vec<BenchReport>,
}

impl BenchSuite {
    /// Reads `bench.json`: a suite, or the single-deck report of earlier versions.
    pub fn from_json(text: &str) -> Result<BenchSuite, String> {
        serde_json::from_str::<BenchSuite>(text).or_else(|e| {
            serde_json::from_str::<BenchReport>(text)
                .map(|r| BenchSuite {
                    cases: vec![r],
                    ..Default::default()
                })
                .map_err(|_| e.to_string())
        })
    }
}
