//! `dembench bench`: the same bulk decks in each code, one after another in one invocation, so
//! the throughput ratios are measured side by side on the same machine state.
//!
//! For each deck and code: particle-steps per second of wall time (the code's own main-loop
//! time where it reports one), particle-steps per CPU-second (the OS accounting of the child
//! process, or of this process for the engine), the ratio of the reference engine row to the
//! code, and the memory the run took (the engine's peak heap above what was in use before the
//! run; an external code's peak resident set). The engine runs on each thread count asked for
//! (the first is the reference row), and once in f32 (`engine/f32`) on the first. With several
//! thread counts the table gives the speed-up and whether the engine's series is byte-identical
//! on all of them. `--scaling` runs one deck at growing particle counts in the engine, LIGGGHTS
//! and LAMMPS. Writes `bench.json` and an `index.html`.

use crate::backend::{engine::Engine, Code, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::{self, build, Case};
use crate::outcome::{case_dir, BenchReport, BenchResult, BenchSuite, CodeStatus};
use crate::report::plot::{self, Curve};
use crate::report::{html, page::Page};
use std::path::{Path, PathBuf};

/// What to benchmark.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    pub cases: Vec<PathBuf>,
    /// Engine thread counts; empty: the current pool only.
    pub threads: Vec<usize>,
    /// Steps per run instead of the case's.
    pub steps: Option<u64>,
    /// Particle counts for the scaling study of the first case; empty: none.
    pub scaling: Vec<usize>,
    /// The date (UTC) written into the report.
    pub date: String,
    /// Runs of each deck (every code once per round, round after round); 1: no repeats.
    pub repeat: usize,
}

/// The particle counts of `--scaling`.
pub const SCALING_SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

/// Steps of a scaling run of n particles: 1e7 particle-steps, at least 1000 steps.
pub fn scaling_steps(n: usize) -> u64 {
    (10_000_000 / n.max(1) as u64).max(1000)
}

fn record(code: &str, built: &BuiltCase, threads: Option<usize>, status: RunStatus) -> BenchResult {
    let mut r = BenchResult {
        code: code.into(),
        status: status.status(),
        message: None,
        particles: built.scene.particles.len(),
        steps: built.scene.steps,
        threads,
        ranks: None,
        wall_seconds: None,
        cpu_seconds: None,
        particle_steps_per_second: None,
        particle_steps_per_cpu_second: None,
        engine_ratio_wall: None,
        engine_ratio_cpu: None,
        final_kinetic_energy: None,
        phases: None,
        peak_memory_bytes: None,
        samples_cpu: Vec::new(),
        samples_wall: Vec::new(),
    };
    match status {
        RunStatus::Finished(s) => {
            r.wall_seconds = Some(s.wall_seconds);
            r.cpu_seconds = Some(s.cpu_seconds);
            r.particle_steps_per_second = Some(s.particle_steps_per_second);
            r.particle_steps_per_cpu_second = Some(s.particle_steps_per_cpu_second);
            r.final_kinetic_energy = s.bulk.map(|b| b.final_kinetic_energy);
            r.phases = s.phases;
            r.peak_memory_bytes = s.peak_memory_bytes;
            r.ranks = s.ranks;
            if r.threads.is_none() && s.ranks.is_none() && s.threads > 1 {
                r.threads = Some(s.threads);
            }
        }
        RunStatus::Failed { message, log, .. } => {
            r.message = Some(format!("{message} (log: {})", log.display()))
        }
        // The status word says "unsupported" or "not installed" already.
        RunStatus::Unsupported(m) => r.message = Some(m),
        RunStatus::NotInstalled { install } => r.message = Some(format!("install: {install}")),
    }
    r
}

/// Runs the engine on a pool of `threads` threads (the current pool for `None`).
fn engine_on(
    threads: Option<usize>,
    case: &Case,
    built: &BuiltCase,
    dir: &Path,
) -> Result<RunStatus, String> {
    match threads {
        None => Ok(Engine.run(case, built, dir)),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| format!("cannot start {n} threads: {e}"))?;
            Ok(pool.install(|| Engine.run(case, built, dir)))
        }
    }
}

/// One deck in the engine (each thread count, then f32) and in each external code.
fn bench_case(
    case: &Case,
    built: &BuiltCase,
    out: &Path,
    codes: &[&dyn Code],
    threads: &[usize],
    with_f32: bool,
) -> Result<BenchReport, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let counts: Vec<Option<usize>> = if threads.is_empty() {
        vec![None]
    } else {
        threads.iter().map(|&n| Some(n)).collect()
    };
    let mut results = Vec::new();
    let mut series = Vec::new();
    for (k, &n) in counts.iter().enumerate() {
        let dir = match (k, n) {
            (0, _) | (_, None) => out.to_path_buf(),
            (_, Some(n)) => out.join(format!("threads-{n}")),
        };
        eprintln!(
            "bench: {} engine on {} threads ...",
            case.name(),
            n.unwrap_or_else(rayon::current_num_threads)
        );
        let status = engine_on(n, case, built, &dir)?;
        let used = n.or(Some(rayon::current_num_threads()));
        results.push(record("engine", built, used, status));
        series.push(std::fs::read(dir.join("engine/series.csv")).ok());
    }
    if with_f32 {
        let mut single = built.clone();
        single.scene.precision = ::engine::contact::real::Precision::F32;
        eprintln!("bench: {} engine/f32 ...", case.name());
        let status = engine_on(counts[0], case, &single, &out.join("f32"))?;
        let used = counts[0].or(Some(rayon::current_num_threads()));
        results.push(record("engine/f32", &single, used, status));
    }
    for code in codes {
        eprintln!("bench: {} {} ...", case.name(), code.name());
        results.push(record(
            code.name(),
            built,
            Some(1),
            code.run(case, built, out),
        ));
    }
    engine_ratios(&mut results);
    let engine_rows = &results[..counts.len()];
    let thread_speedup = if counts.len() > 1 {
        engine_rows
            .iter()
            .filter_map(|r| {
                let t = r.wall_seconds?;
                Some((r.threads?, engine_rows[0].wall_seconds? / t))
            })
            .collect()
    } else {
        Vec::new()
    };
    let identical_across_threads = (series.len() > 1)
        .then(|| series.iter().all(|s| s.is_some()) && series.windows(2).all(|w| w[0] == w[1]));
    Ok(BenchReport {
        case: case.name().into(),
        threads_engine: results[0].threads.unwrap_or(1),
        results,
        thread_speedup,
        identical_across_threads,
    })
}

/// The reference engine row's throughputs over each other finished row's.
fn engine_ratios(results: &mut [BenchResult]) {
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
}

/// The rounds of one deck as one report: each row the median round's (by particle-steps per
/// CPU-second), with every round's throughputs as its samples, and the ratios of those rows.
/// The thread speed-up and the identity across threads are the middle round's.
fn combine(mut rounds: Vec<BenchReport>) -> BenchReport {
    if rounds.len() == 1 {
        return rounds.remove(0);
    }
    let mut out = rounds[rounds.len() / 2].clone();
    for (k, row) in out.results.iter_mut().enumerate() {
        let mut all: Vec<&BenchResult> = rounds.iter().filter_map(|r| r.results.get(k)).collect();
        let samples = |f: fn(&BenchResult) -> Option<f64>| -> Vec<f64> {
            all.iter().filter_map(|r| f(r)).collect()
        };
        let samples_cpu = samples(|r| r.particle_steps_per_cpu_second);
        let samples_wall = samples(|r| r.particle_steps_per_second);
        all.sort_by(|a, b| {
            let t = |r: &BenchResult| r.particle_steps_per_cpu_second.unwrap_or(f64::NAN);
            t(a).total_cmp(&t(b))
        });
        let median = all[all.len() / 2].clone();
        *row = BenchResult {
            samples_cpu,
            samples_wall,
            ..median
        };
    }
    engine_ratios(&mut out.results);
    out
}

/// The deck at about `n` particles: a case with one lattice keeps its proportions, and every
/// wall point moves with the lattice's extent along each axis.
pub fn scaled(case: &Case, n: usize) -> Result<Case, String> {
    let mut c = case.clone();
    let [lattice] = c.file.lattices.as_mut_slice() else {
        return Err(format!(
            "{}: --scaling needs a case with exactly one [[lattice]]",
            case.path.display()
        ));
    };
    let old = lattice.count;
    let total0 = (old[0] * old[1] * old[2]).max(1) as f64;
    let s = (n as f64 / total0).cbrt();
    let nx = ((old[0] as f64 * s).round() as usize).max(1);
    let ny = ((old[1] as f64 * s).round() as usize).max(1);
    let nz = ((n as f64 / (nx * ny) as f64).round() as usize).max(1);
    let new = [nx, ny, nz];
    lattice.count = new;
    for wall in &mut c.file.walls {
        if let Some(p) = &mut wall.point {
            for axis in 0..3 {
                p[axis] *= new[axis] as f64 / old[axis].max(1) as f64;
            }
        }
    }
    let total = nx * ny * nz;
    c.file.case.name = format!("{}@{}", case.name(), total);
    Ok(c)
}

/// Runs the benchmark decks in the engine and in each external code.
pub fn run(options: &BenchOptions, out: &Path, codes: &[&dyn Code]) -> Result<BenchSuite, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut suite = BenchSuite {
        machine: crate::verify::machine(),
        date: options.date.clone(),
        ..Default::default()
    };
    let mut loaded = Vec::new();
    for path in &options.cases {
        let case = case::load(path).map_err(|e| e.to_string())?;
        let mut built = build::build(&case).map_err(|e| e.to_string())?;
        if let Some(n) = options.steps {
            built.scene.steps = n;
        }
        loaded.push((case, built));
    }
    for (case, built) in &loaded {
        let dir = case_dir(out, case.name());
        let mut rounds = Vec::new();
        for round in 0..options.repeat.max(1) {
            if options.repeat > 1 {
                eprintln!(
                    "bench: {} round {} of {}",
                    case.name(),
                    round + 1,
                    options.repeat
                );
            }
            rounds.push(bench_case(
                case,
                built,
                &dir,
                codes,
                &options.threads,
                true,
            )?);
        }
        suite.cases.push(combine(rounds));
        write(&suite, out)?;
    }
    if let (false, Some((case, _))) = (options.scaling.is_empty(), loaded.first()) {
        let peers: Vec<&dyn Code> = codes
            .iter()
            .copied()
            .filter(|c| matches!(c.name(), "liggghts" | "lammps"))
            .collect();
        for &n in &options.scaling {
            let c = scaled(case, n)?;
            let mut built = build::build(&c).map_err(|e| e.to_string())?;
            built.scene.steps = options
                .steps
                .unwrap_or_else(|| scaling_steps(built.scene.particles.len()));
            let dir = case_dir(&out.join("scaling"), c.name());
            let threads = options
                .threads
                .first()
                .map(|&t| vec![t])
                .unwrap_or_default();
            suite
                .scaling
                .push(bench_case(&c, &built, &dir, &peers, &threads, false)?);
            write(&suite, out)?;
        }
    }
    Ok(suite)
}

/// Writes `bench.json` and `index.html` (after every deck, so that an interrupted bench keeps
/// what it measured).
fn write(suite: &BenchSuite, out: &Path) -> Result<(), String> {
    let json = serde_json::to_string_pretty(suite).map_err(|e| e.to_string())?;
    let path = out.join("bench.json");
    std::fs::write(&path, json + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    if !suite.scaling.is_empty() {
        scaling_plots(suite, out)?;
    }
    let mut page = Page::new("dembench bench");
    html::bench_suite(&mut page, suite);
    let path = out.join("index.html");
    std::fs::write(&path, page.finish()).map_err(|e| format!("{}: {e}", path.display()))
}

/// The scaling plots: CPU nanoseconds per particle-step and bytes per particle against N, one
/// curve per code (`scaling-cost.svg`, `scaling-memory.svg`).
fn scaling_plots(suite: &BenchSuite, out: &Path) -> Result<(), String> {
    let curve = |code: &str, y: &dyn Fn(&BenchResult) -> Option<f64>| Curve {
        code: code.into(),
        points: suite
            .scaling
            .iter()
            .flat_map(|c| &c.results)
            .filter(|r| r.code == code)
            .filter_map(|r| Some((r.particles as f64, y(r)?)))
            .collect(),
    };
    let codes: Vec<String> = suite
        .scaling
        .iter()
        .flat_map(|c| &c.results)
        .filter(|r| r.status == CodeStatus::Finished)
        .map(|r| r.code.clone())
        .fold(Vec::new(), |mut v, c| {
            if !v.contains(&c) {
                v.push(c);
            }
            v
        });
    let cost: Vec<Curve> = codes
        .iter()
        .map(|c| curve(c, &|r| r.particle_steps_per_cpu_second.map(|p| 1e9 / p)))
        .collect();
    plot::log_plot(
        &out.join(html::SCALING_COST),
        "Cost per particle-step",
        "particles",
        "CPU time per particle-step [ns]",
        &cost,
    )?;
    let memory: Vec<Curve> = codes
        .iter()
        .map(|c| curve(c, &|r| r.bytes_per_particle()))
        .collect();
    plot::log_plot(
        &out.join(html::SCALING_MEMORY),
        "Peak memory per particle",
        "particles",
        "memory per particle [bytes]",
        &memory,
    )
}

fn number(x: Option<f64>, f: &dyn Fn(f64) -> String) -> String {
    x.map_or("-".to_string(), f)
}

/// One deck's table as text.
pub fn table(report: &BenchReport) -> String {
    let mut phases = Vec::new();
    let mut s = format!(
        "{}: {} particles, {} steps\n{:<19} {:>6} {:>12} {:>14} {:>11} {:>10} {:>9}  status\n",
        report.case,
        report.results.first().map_or(0, |r| r.particles),
        report.results.first().map_or(0, |r| r.steps),
        "code",
        "thr/rk",
        "p-steps/s",
        "p-steps/CPU-s",
        "engine/wall",
        "engine/CPU",
        "B/particle"
    );
    for r in &report.results {
        if let Some(p) = r.phases {
            phases.push(format!(
                "{:<11} {} threads, phases [s]: integrate {:.3}, neighbours {:.3}, pairs {:.3}, \
                 particles {:.3}, walls {:.3}, observe {:.3}",
                r.code,
                r.threads.unwrap_or(1),
                p.integrate,
                p.neighbors,
                p.pairs,
                p.particles,
                p.walls,
                p.observe
            ));
        }
        s.push_str(&format!(
            "{:<19} {:>6} {:>12} {:>14} {:>11} {:>10} {:>9}  {}{}\n",
            r.code,
            match (r.ranks, r.threads) {
                (Some(n), _) => format!("{n} rk"),
                (None, Some(t)) => t.to_string(),
                (None, None) => "-".into(),
            },
            number(r.particle_steps_per_second, &|v| format!("{v:.3e}")),
            number(r.particle_steps_per_cpu_second, &|v| format!("{v:.3e}")),
            number(r.engine_ratio_wall, &|v| format!("{v:.3}")),
            number(r.engine_ratio_cpu, &|v| format!("{v:.3}")),
            number(r.bytes_per_particle(), &|v| format!("{v:.0}")),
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
    if !report.thread_speedup.is_empty() {
        let list: Vec<String> = report
            .thread_speedup
            .iter()
            .map(|(t, x)| format!("{t} threads {x:.2}x"))
            .collect();
        s.push_str(&format!("engine speed-up (wall): {}\n", list.join(", ")));
    }
    if let Some(same) = report.identical_across_threads {
        s.push_str(&format!(
            "engine series on every thread count: {}\n",
            if same { "byte-identical" } else { "DIFFERENT" }
        ));
    }
    s
}

/// The scaling study as text: particle-steps per CPU-second and bytes per particle by size.
pub fn scaling_table(suite: &BenchSuite) -> String {
    if suite.scaling.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "scaling: {:>9} {:>6} {:<9} {:>12} {:>14} {:>10}\n",
        "particles", "steps", "code", "p-steps/s", "p-steps/CPU-s", "B/particle"
    );
    for report in &suite.scaling {
        for r in &report.results {
            s.push_str(&format!(
                "         {:>9} {:>6} {:<9} {:>12} {:>14} {:>10}  {}\n",
                r.particles,
                r.steps,
                r.code,
                number(r.particle_steps_per_second, &|v| format!("{v:.3e}")),
                number(r.particle_steps_per_cpu_second, &|v| format!("{v:.3e}")),
                number(r.bytes_per_particle(), &|v| format!("{v:.0}")),
                r.status.word()
            ));
        }
    }
    s
}

/// Whether any run failed, or an external code is missing in CI.
pub fn failed(suite: &BenchSuite) -> bool {
    suite
        .cases
        .iter()
        .chain(&suite.scaling)
        .flat_map(|c| &c.results)
        .any(|r| {
            r.status == CodeStatus::Failed
                || (r.status == CodeStatus::NotInstalled && crate::outcome::in_ci())
        })
        || suite
            .cases
            .iter()
            .any(|c| c.identical_across_threads == Some(false))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scaled settle deck keeps the lattice's proportions and its box around it.
    #[test]
    fn a_scaled_deck_keeps_its_box_around_the_lattice() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases/bench/settle-10k.toml");
        let case = case::load(&path).unwrap();
        for (n, count) in [
            (1_000, [9, 9, 12]),
            (100_000, [43, 43, 54]),
            (1_000_000, [93, 93, 116]),
        ] {
            let c = scaled(&case, n).unwrap();
            let lattice = &c.file.lattices[0];
            assert_eq!(lattice.count, count, "n = {n}");
            let built = build::build(&c).unwrap();
            assert_eq!(built.scene.particles.len(), count.iter().product::<usize>());
            // The high walls sit one spacing beyond the last row, as in the 10k deck.
            for wall in &c.file.walls {
                let p = wall.point.unwrap();
                for axis in 0..2 {
                    if wall.normal.unwrap()[axis] < 0.0 {
                        let expect = count[axis] as f64 * lattice.spacing;
                        assert!((p[axis] - expect).abs() < 1e-12, "{}: {p:?}", wall.name);
                    }
                }
            }
            assert_eq!(
                c.name(),
                format!("bench/settle-10k@{}", built.scene.particles.len())
            );
        }
    }
}
