//! `dembench bench`: the same bulk case in each code, one after another in one invocation, so
//! the throughput ratios are measured side by side on the same machine state.
//!
//! For each code: particle-steps per second of wall time (the code's own main-loop time where
//! it reports one), particle-steps per CPU-second (the OS accounting of the child process, or
//! of this process for the engine), and the ratio engine/code of both. The engine runs twice:
//! with its contact laws in f64 (the reference row) and in f32 (`engine/f32`), so the table
//! shows what single precision buys. Writes `bench.json` and an `index.html` of the table.

use crate::backend::{engine::Engine, Code, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::{self, build, Case};
use crate::outcome::{BenchReport, BenchResult, CodeStatus};
use crate::report::{html, page::Page};
use std::path::Path;

fn record(code: &str, built: &BuiltCase, status: RunStatus) -> BenchResult {
    let mut r = BenchResult {
        code: code.into(),
        status: status.status(),
        message: None,
        particles: built.scene.particles.len(),
        steps: built.scene.steps,
        wall_seconds: None,
        cpu_seconds: None,
        particle_steps_per_second: None,
        particle_steps_per_cpu_second: None,
        engine_ratio_wall: None,
        engine_ratio_cpu: None,
        final_kinetic_energy: None,
        phases: None,
    };
    match status {
        RunStatus::Finished(s) => {
            r.wall_seconds = Some(s.wall_seconds);
            r.cpu_seconds = Some(s.cpu_seconds);
            r.particle_steps_per_second = Some(s.particle_steps_per_second);
            r.particle_steps_per_cpu_second = Some(s.particle_steps_per_cpu_second);
            r.final_kinetic_energy = s.bulk.map(|b| b.final_kinetic_energy);
            r.phases = s.phases;
        }
        RunStatus::Failed { message, log, .. } => {
            r.message = Some(format!("{message} (log: {})", log.display()))
        }
        RunStatus::Unsupported(m) => r.message = Some(format!("unsupported: {m}")),
        RunStatus::NotInstalled { install } => {
            r.message = Some(format!("not installed: {install}"))
        }
    }
    r
}

/// Runs the benchmark case in the engine and in each external code.
pub fn run(
    path: &Path,
    out: &Path,
    codes: &[&dyn Code],
    steps: Option<u64>,
) -> Result<BenchReport, String> {
    let case = case::load(path).map_err(|e| e.to_string())?;
    let mut built = build::build(&case).map_err(|e| e.to_string())?;
    if let Some(n) = steps {
        built.scene.steps = n;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut results = Vec::new();
    let mut bench = |name: &str, code: &dyn Code, case: &Case, built: &BuiltCase, dir: &Path| {
        eprintln!("bench: {name} ...");
        results.push(record(name, built, code.run(case, built, dir)));
    };
    bench("engine", &Engine, &case, &built, out);
    let mut single = built.clone();
    single.scene.precision = ::engine::contact::real::Precision::F32;
    bench("engine/f32", &Engine, &case, &single, &out.join("f32"));
    for code in codes {
        bench(code.name(), *code, &case, &built, out);
    }
    let (ew, ec) = (
        results[0].particle_steps_per_second,
        results[0].particle_steps_per_cpu_second,
    );
    for r in results.iter_mut().skip(1) {
        if r.status == CodeStatus::Finished {
            r.engine_ratio_wall = ew.zip(r.particle_steps_per_second).map(|(e, c)| e / c);
            r.engine_ratio_cpu = ec.zip(r.particle_steps_per_cpu_second).map(|(e, c)| e / c);
        }
    }
    let report = BenchReport {
        case: case.name().into(),
        threads_engine: rayon::current_num_threads(),
        results,
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("bench.json"), json + "\n").map_err(|e| e.to_string())?;
    let mut page = Page::new(&format!("dembench bench: {}", report.case));
    page.paragraph(&format!(
        "{} particles, {} steps; the engine on {} threads.",
        report.results.first().map_or(0, |r| r.particles),
        report.results.first().map_or(0, |r| r.steps),
        report.threads_engine
    ));
    html::bench_table(&mut page, &report);
    std::fs::write(out.join("index.html"), page.finish()).map_err(|e| e.to_string())?;
    Ok(report)
}

/// The benchmark table as text.
pub fn table(report: &BenchReport) -> String {
    let mut phases = Vec::new();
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
        if let Some(p) = r.phases {
            phases.push(format!(
                "{:<9} phases [s]: integrate {:.3}, neighbours {:.3}, pairs {:.3}, particles {:.3}, \
                 walls {:.3}, observe {:.3}",
                r.code, p.integrate, p.neighbors, p.pairs, p.particles, p.walls, p.observe
            ));
        }
        let value = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or("-".to_string(), f);
        s.push_str(&format!(
            "{:<9} {:>14} {:>16} {:>12} {:>12}  {}{}\n",
            r.code,
            value(r.particle_steps_per_second, &|v| format!("{v:.4e}")),
            value(r.particle_steps_per_cpu_second, &|v| format!("{v:.4e}")),
            value(r.engine_ratio_wall, &|v| format!("{v:.3}")),
            value(r.engine_ratio_cpu, &|v| format!("{v:.3}")),
            r.status.word(),
            r.message
                .as_ref()
                .map(|m| format!(": {m}"))
                .unwrap_or_default()
        ));
    }
    for p in phases {
        s.push_str(&p);
        s.push('\n');
    }
    s
}
