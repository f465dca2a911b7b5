//! `dembench bench`: the same bulk case in each code, one after another in one invocation, so
//! the throughput ratios are measured side by side on the same machine state.
//!
//! For each code: particle-steps per second of wall time (the code's own main-loop time where
//! it reports one), particle-steps per CPU-second (the OS accounting of the child process, or
//! of this process for the engine), and the ratio engine/code of both. The engine runs twice:
//! with its contact laws in f64 (the reference row) and in f32 (`engine/f32`), so the table
//! shows what single precision buys.

use crate::backend::{engine, external, ExternalCode, RunStatus};
use crate::case::{self, build};
use serde::Serialize;
use std::path::Path;

/// One code's benchmark result.
#[derive(Clone, Debug, Serialize)]
pub struct BenchResult {
    pub code: String,
    pub status: String,
    pub message: Option<String>,
    pub particles: usize,
    pub steps: u64,
    pub wall_seconds: f64,
    pub cpu_seconds: f64,
    pub particle_steps_per_second: f64,
    pub particle_steps_per_cpu_second: f64,
    /// Engine throughput over this code's, wall and CPU.
    pub engine_ratio_wall: Option<f64>,
    pub engine_ratio_cpu: Option<f64>,
    pub final_kinetic_energy: Option<f64>,
}

/// The whole benchmark, as written to `bench.json`.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    pub case: String,
    pub threads_engine: usize,
    pub results: Vec<BenchResult>,
}

/// Runs the benchmark case in the engine and in each code.
pub fn run(
    path: &Path,
    out: &Path,
    codes: &[&dyn ExternalCode],
    steps: Option<u64>,
) -> Result<BenchReport, String> {
    let case = case::load(path).map_err(|e| e.to_string())?;
    let mut built = build::build(&case).map_err(|e| e.to_string())?;
    if let Some(n) = steps {
        built.scene.steps = n;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut results = Vec::new();
    let record = |code: &str, status: RunStatus| -> BenchResult {
        let mut r = BenchResult {
            code: code.into(),
            status: status.word().into(),
            message: None,
            particles: built.scene.particles.len(),
            steps: built.scene.steps,
            wall_seconds: f64::NAN,
            cpu_seconds: f64::NAN,
            particle_steps_per_second: f64::NAN,
            particle_steps_per_cpu_second: f64::NAN,
            engine_ratio_wall: None,
            engine_ratio_cpu: None,
            final_kinetic_energy: None,
        };
        match status {
            RunStatus::Finished(s) => {
                r.wall_seconds = s.wall_seconds;
                r.cpu_seconds = s.cpu_seconds;
                r.particle_steps_per_second = s.particle_steps_per_second;
                r.particle_steps_per_cpu_second = s.particle_steps_per_cpu_second;
                r.final_kinetic_energy = s.bulk.map(|b| b.final_kinetic_energy);
            }
            RunStatus::Failed { message, log } => {
                r.message = Some(format!("{message} (log: {})", log.display()))
            }
            RunStatus::Unsupported(m) => r.message = Some(format!("unsupported: {m}")),
            RunStatus::NotInstalled { install } => {
                r.message = Some(format!("not installed: {install}"))
            }
        }
        r
    };
    eprintln!("bench: engine ...");
    let status = engine::run(&case, &built, out).unwrap_or_else(|e| RunStatus::Failed {
        message: e,
        log: out.join("engine"),
    });
    results.push(record("engine", status));
    eprintln!("bench: engine with f32 contact laws ...");
    let mut single = built.clone();
    single.scene.precision = ::engine::real::Precision::F32;
    let status =
        engine::run(&case, &single, &out.join("f32")).unwrap_or_else(|e| RunStatus::Failed {
            message: e,
            log: out.join("f32/engine"),
        });
    results.push(record("engine/f32", status));
    for code in codes {
        eprintln!("bench: {} ...", code.name());
        let status = external::run(*code, &case, &built, out, external::DEFAULT_TIMEOUT);
        results.push(record(code.name(), status));
    }
    let (ew, ec) = (
        results[0].particle_steps_per_second,
        results[0].particle_steps_per_cpu_second,
    );
    for r in results.iter_mut().skip(1) {
        if r.status == "finished" {
            r.engine_ratio_wall = Some(ew / r.particle_steps_per_second);
            r.engine_ratio_cpu = Some(ec / r.particle_steps_per_cpu_second);
        }
    }
    let report = BenchReport {
        case: case.name().into(),
        threads_engine: rayon::current_num_threads(),
        results,
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("bench.json"), json + "\n").map_err(|e| e.to_string())?;
    Ok(report)
}

/// The benchmark table as text.
pub fn table(report: &BenchReport) -> String {
    let mut s = format!(
        "{}: {} particles, {} steps\n{:<9} {:>14} {:>16} {:>12} {:>12}  status\n",
        report.case,
        report.results.first().map_or(0, |r| r.particles),
        report.results.first().map_or(0, |r| r.steps),
        "code",
        "p-steps/s",
        "p-steps/CPU-s",
        "engine/wall",
        "engine/CPU"
    );
    for r in &report.results {
        let ratio = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
        s.push_str(&format!(
            "{:<9} {:>14.4e} {:>16.4e} {:>12} {:>12}  {}{}\n",
            r.code,
            r.particle_steps_per_second,
            r.particle_steps_per_cpu_second,
            ratio(r.engine_ratio_wall),
            ratio(r.engine_ratio_cpu),
            r.status,
            r.message
                .as_ref()
                .map(|m| format!(": {m}"))
                .unwrap_or_default()
        ));
    }
    s
}
