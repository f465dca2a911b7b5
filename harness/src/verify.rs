//! `dembench verify`: every case run through the [`crate::runner`], each case's fixed
//! `[sweep]` run as a regression, and the verdicts collected into a [`VerifyReport`].

use crate::backend::Code;
use crate::backend::RunStatus;
use crate::case::build;
use crate::case::schema::{Integrator, PrecisionSpec, SweepSpec};
use crate::case::{self, Case};
use crate::outcome::{
    case_dir, BulkSetting, CaseStatus, CaseVerdict, Check, VerifyReport, Version,
};
use crate::runner;
use crate::study;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Condvar, Mutex, OnceLock};
use std::time::Duration;

/// The fitted orders (to ±0.2) and the stability boundary (to 2 %) of a case's `[sweep]`.
fn sweep_checks(case: &Case, spec: &SweepSpec, out_dir: &Path) -> Result<Vec<Check>, String> {
    let mut checks = Vec::new();
    let bulk = study::bulk_sweep::macroscopic(case.file.case.kind).is_some();
    if bulk && !spec.divisions.is_empty() {
        checks.extend(bulk_sweep_checks(case, spec, out_dir)?);
    } else if !spec.divisions.is_empty() {
        // Every integrator in f64, the case's own first, and the case's integrator in f32: the
        // report's cheapest settings compare them; the predicted orders are those of the case's
        // own setting.
        let own = (case.file.time.integrator, case.file.time.precision);
        let mut settings = vec![own];
        for i in [
            Integrator::VelocityVerlet,
            Integrator::SymplecticEuler,
            Integrator::Gear,
        ] {
            if i != own.0 {
                settings.push((i, PrecisionSpec::F64));
            }
        }
        let other = match own.1 {
            PrecisionSpec::F64 => PrecisionSpec::F32,
            PrecisionSpec::F32 => PrecisionSpec::F64,
        };
        settings.push((own.0, other));
        let report = study::dt_sweep::dt_sweep(
            &case.path,
            &spec.divisions,
            &[],
            &settings,
            &out_dir.join("sweep-dt"),
        )?;
        let label = study::dt_sweep::setting_label(&own);
        for (q, expected) in &spec.orders {
            let fitted = report
                .orders
                .iter()
                .find(|o| o.code == label && &o.quantity == q)
                .map(|o| o.order)
                .ok_or(format!("no fitted order for `{q}`"))?;
            checks.push(Check::absolute(
                &format!("order[{q}]"),
                *expected,
                fitted,
                0.2,
                "dt sweep: fitted slope of log(error) against log(dt), ±0.2",
            ));
        }
    }
    if let (true, Some(parameter), Some(expected)) = (
        bulk && !spec.dt_omega.is_empty(),
        spec.parameter,
        spec.boundary,
    ) {
        checks.extend(study::bulk_map::checks(
            case, spec, parameter, expected, out_dir,
        )?);
    } else if let (Some(parameter), Some(expected)) = (&spec.parameter, spec.boundary) {
        let report = study::stability::sweep(
            &case.path,
            *parameter,
            &spec.values,
            &[],
            &out_dir.join("sweep-stability"),
        )?;
        let found = report
            .boundaries
            .iter()
            .find(|(c, _)| c == "engine")
            .and_then(|(_, b)| *b)
            .ok_or("no stability boundary in the range")?;
        checks.push(Check::new(
            &format!("stability_boundary[{}]", parameter.as_str()),
            expected,
            found,
            0.02,
            "stability sweep: the first unstable value after a stable one",
        ));
    }
    Ok(checks)
}

/// A bulk case's `[sweep]`: the dt sweep against its finest run and noise floor, with the
/// fitted order of each quantity in `orders` (±0.2, over the runs whose error is above
/// round-off), the largest error of each quantity in `limits` over the dt runs within
/// max(its floor, the limit), and each of `threads` and `skins` at the coarsest Δt with every
/// value the run's of the same setting on one thread with the case's skin, to the bit.
fn bulk_sweep_checks(case: &Case, spec: &SweepSpec, out: &Path) -> Result<Vec<Check>, String> {
    let axes = study::bulk_sweep::Axes {
        divisions: spec.divisions.clone(),
        threads: spec.threads.clone(),
        skins: spec.skins.clone(),
        reference: spec.reference,
        nudges: spec.nudges.unwrap_or(1),
        ..Default::default()
    };
    let report = study::bulk_sweep::sweep(&case.path, &axes, &[], &out.join("sweep-bulk"))?;
    let engine = || report.runs.iter().filter(|r| r.code == "engine");
    let mut checks = Vec::new();
    for (q, expected) in &spec.orders {
        let points: Vec<(f64, f64)> = engine()
            .filter(|r| r.axis == "dt")
            .filter_map(|r| r.errors.get(q).map(|e| (r.dt, *e)))
            .collect();
        let fitted = study::dt_sweep::fitted_order(&points).ok_or(format!(
            "no fitted order for `{q}` (fewer than 3 errors above round-off)"
        ))?;
        checks.push(Check::absolute(
            &format!("order[{q}]"),
            *expected,
            fitted,
            0.2,
            "bulk dt sweep: fitted slope of log(error against the finest run) against log(dt), ±0.2",
        ));
    }
    let floor = report.floors.get("engine").cloned().unwrap_or_default();
    for (q, limit) in &spec.limits {
        let worst = engine()
            .filter(|r| r.axis == "dt")
            .filter_map(|r| r.errors.get(q))
            // NaN (a failing check) only when no dt run measured q.
            .fold(f64::NAN, |a, b| b.max(a));
        let allowed = floor.get(q).copied().unwrap_or(0.0).max(*limit);
        checks.push(Check::absolute(
            &format!("largest_error[{q}]"),
            0.0,
            worst,
            allowed,
            "bulk dt sweep: the largest error of the dt runs against the finest, within \
             max(floor, limit)",
        ));
    }
    for r in engine().filter(|r| matches!(r.axis.as_str(), "threads" | "skin")) {
        // Its twin: the same setting on one thread with the case's skin.
        let s = &r.setting;
        let twin = |t: &BulkSetting| {
            (t.divisions, t.integrator, t.precision, t.threads)
                == (s.divisions, s.integrator, s.precision, 1)
        };
        let one = engine()
            .filter(|o| o.nudged.is_none() && !matches!(o.axis.as_str(), "threads" | "skin"))
            .find(|o| twin(&o.setting))
            .ok_or("no one-thread run beside the thread counts and skins")?;
        // Every value and every error against the same setting on one thread.
        let change = |a: &BTreeMap<String, f64>, b: &BTreeMap<String, f64>| {
            a.iter()
                .map(|(q, v)| b.get(q).map_or(f64::INFINITY, |w| (v - w).abs()))
                .fold(0.0, f64::max)
        };
        let moved = change(&r.values, &one.values).max(change(&r.errors, &one.errors));
        checks.push(Check::absolute(
            &match r.axis.as_str() {
                "threads" => format!("threads[{}]", r.setting.threads),
                _ => format!("skin[{}]", r.setting.skin),
            },
            0.0,
            moved,
            0.0,
            "bulk sweep: the largest change of any value against one thread (bitwise the same)",
        ));
    }
    Ok(checks)
}

/// A case of a verify, loaded and built, with its folder.
struct Ready {
    case: Case,
    built: build::BuiltCase,
    dir: PathBuf,
    /// Whether its external codes run (see [`runner::external`]).
    external: bool,
    /// Whether it counts the harness's heap (`heap_growth`): then nothing runs beside its
    /// engine run.
    quiet: bool,
    /// Its folder cleared by whichever of its runs starts first.
    cleared: OnceLock<Result<(), String>>,
}

impl Ready {
    fn clear(&self) -> &Result<(), String> {
        self.cleared
            .get_or_init(|| runner::clear(&self.built, &self.dir))
    }
}

/// Loads, builds and validates a case file, or says why not.
fn load(path: &Path, out: &Path, codes: &[&dyn Code]) -> Result<Ready, Box<CaseVerdict>> {
    let fail =
        |name: String, message: String| Box::new(CaseVerdict::error(&name, path, out, message));
    let case = case::load(path).map_err(|e| fail(path.display().to_string(), e.to_string()))?;
    let built = build::build(&case).map_err(|e| fail(case.name().to_string(), e.to_string()))?;
    if let Err(e) = crate::compare::cross::validate(&case, &crate::backend::all_code_names()) {
        return Err(fail(
            case.name().to_string(),
            format!("{}: {e}", path.display()),
        ));
    }
    Ok(Ready {
        dir: case_dir(out, case.name()),
        external: runner::external(&case, &built, codes),
        quiet: case.file.verify.contains_key("heap_growth"),
        cleared: OnceLock::new(),
        case,
        built,
    })
}

/// How much slower than LIGGGHTS a code runs a case, for the order of the queue only: YADE took
/// 3.3–5.1× LIGGGHTS's time on the dense and the cooling cases of verify (CI of f08965c).
fn relative_cost(code: &str) -> f64 {
    if code == "yade" {
        4.0
    } else {
        1.0
    }
}

/// The external runs of a verify and what came of them.
#[derive(Default)]
struct Queue {
    /// (case, code) runs not started, the most expensive last.
    jobs: Vec<(usize, usize)>,
    /// Runs under way.
    running: usize,
    /// A case that counts the heap runs in the engine: no run starts.
    quiet: bool,
    /// Each case's statuses in the order of the codes; `None` until done, or when a signal
    /// came first.
    statuses: Vec<Vec<Option<RunStatus>>>,
    /// Each case's runs not yet done (or given up).
    left: Vec<usize>,
}

/// Takes runs off the queue until it is empty; after a signal it gives up the rest.
fn work(
    queue: &(Mutex<Queue>, Condvar),
    cases: &[Result<Ready, Box<CaseVerdict>>],
    codes: &[&dyn Code],
) {
    let (lock, changed) = queue;
    loop {
        let (c, k) = {
            let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
            loop {
                if crate::interrupt::received().is_some() {
                    for (c, _) in std::mem::take(&mut q.jobs) {
                        q.left[c] -= 1;
                    }
                    changed.notify_all();
                    return;
                }
                if !q.quiet {
                    match q.jobs.pop() {
                        Some(job) => {
                            q.running += 1;
                            break job;
                        }
                        None => return,
                    }
                }
                q = changed
                    .wait_timeout(q, Duration::from_millis(100))
                    .unwrap_or_else(|p| p.into_inner())
                    .0;
            }
        };
        let Ok(ready) = &cases[c] else {
            unreachable!("only built cases are queued")
        };
        let status = match ready.clear() {
            // A panic in a run is a bug, but it must not leave the other threads waiting for a
            // status that never comes: it becomes the code's failure.
            Ok(()) => std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                codes[k].run(&ready.case, &ready.built, &ready.dir)
            }))
            .unwrap_or_else(|panic| RunStatus::Failed {
                failure: crate::outcome::Failure::Crashed,
                message: format!(
                    "the harness panicked running {} (a bug in dembench): {}",
                    codes[k].name(),
                    panic
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| panic.downcast_ref::<String>().cloned())
                        .unwrap_or_default()
                ),
                log: ready.dir.clone(),
            }),
            Err(e) => RunStatus::Failed {
                failure: crate::outcome::Failure::Io,
                message: e.clone(),
                log: ready.dir.clone(),
            },
        };
        let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
        q.statuses[c][k] = Some(status);
        q.running -= 1;
        q.left[c] -= 1;
        changed.notify_all();
    }
}

/// A case's fixed sweep, a verify regression (not part of `dembench run`), applied to its
/// verdict.
fn with_sweep(case: &Case, dir: &Path, mut verdict: CaseVerdict) -> CaseVerdict {
    if let (Some(spec), Some(_)) = (&case.file.sweep, &verdict.summary) {
        match sweep_checks(case, spec, dir) {
            Ok(checks) => {
                if checks.iter().any(|c| !c.pass) && verdict.status == CaseStatus::Pass {
                    verdict.status = CaseStatus::Fail;
                }
                verdict.checks.extend(checks);
            }
            Err(e) => {
                verdict.status = CaseStatus::Error;
                verdict.message = Some(format!("sweep: {e}"));
            }
        }
    }
    verdict
}

/// A case whose engine part is done (or that could not be built), its index, and whether its
/// external codes are judged.
type Waiting = (usize, Result<runner::Pending, CaseVerdict>, bool);

/// Judges the waiting cases whose external runs are all done, each given to `done`; with `all`,
/// waits for every one.
fn judge_done(
    queue: &(Mutex<Queue>, Condvar),
    cases: &[Result<Ready, Box<CaseVerdict>>],
    codes: &[&dyn Code],
    waiting: &mut Vec<Waiting>,
    all: bool,
    done: &mut dyn FnMut(usize, CaseVerdict),
) {
    let (lock, changed) = queue;
    loop {
        let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
        let Some(at) = waiting.iter().position(|(c, _, _)| q.left[*c] == 0) else {
            if !all || waiting.is_empty() {
                return;
            }
            drop(
                changed
                    .wait_timeout(q, Duration::from_millis(100))
                    .unwrap_or_else(|p| p.into_inner()),
            );
            continue;
        };
        let (c, pending, going_on) = waiting.remove(at);
        let statuses: Vec<RunStatus> = std::mem::take(&mut q.statuses[c])
            .into_iter()
            .map_while(|s| s)
            .collect();
        drop(q);
        let verdict = match (pending, &cases[c]) {
            (Ok(pending), Ok(r)) => {
                let ran = going_on && r.external && !statuses.is_empty();
                let v = pending.finish(&r.case, &r.dir, codes, ran.then_some(statuses));
                with_sweep(&r.case, &r.dir, v)
            }
            (Err(v), _) => v,
            (Ok(pending), Err(_)) => pending.verdict,
        };
        done(c, verdict);
    }
}

/// Loads, builds, runs and checks each case file, and calls `done` with each verdict as it
/// comes; the verdicts in the order of `paths` (those a signal stopped left out).
///
/// The engine runs the cases in turn, each with its sweep, on the calling thread (on one rayon
/// thread while external runs are queued or under way). The external
/// codes' runs of every case are queued at the start, the most expensive first (particle-steps
/// times [`relative_cost`]), and as many of them run at once as the machine has cores, beside
/// the engine; each is a process of its own, mostly on one core. A case is judged once its
/// engine run and its external runs are done. Nothing a run computes depends on the others:
/// each code starts from the built case in a folder of its own, and the engine's sums are
/// fixed-order. A case that counts the harness's heap (`heap_growth`) runs in the engine with
/// nothing beside it, before everything else (the verdicts keep the paths' order). The speeds a verdict records are therefore not benchmarks: `dembench
/// bench` and `dembench run` run one code at a time.
pub fn verify_paths(
    paths: &[PathBuf],
    out: &Path,
    codes: &[&dyn Code],
    mut done: impl FnMut(&CaseVerdict),
) -> Vec<CaseVerdict> {
    let cases: Vec<_> = paths.iter().map(|p| load(p, out, codes)).collect();
    let mut queue = Queue {
        quiet: cases.iter().any(|r| r.as_ref().is_ok_and(|r| r.quiet)),
        statuses: cases
            .iter()
            .map(|_| codes.iter().map(|_| None).collect())
            .collect(),
        ..Queue::default()
    };
    let mut costed = Vec::new();
    for (c, ready) in cases.iter().enumerate() {
        if let Some(r) = ready.as_ref().ok().filter(|r| r.external) {
            let steps = r.built.scene.particles.len() as f64 * r.built.scene.steps as f64;
            for (k, code) in codes.iter().enumerate() {
                costed.push((steps * relative_cost(code.name()), c, k));
            }
        }
    }
    costed.sort_by(|a, b| a.0.total_cmp(&b.0));
    queue.jobs = costed.iter().map(|&(_, c, k)| (c, k)).collect();
    queue.left = (0..cases.len())
        .map(|c| queue.jobs.iter().filter(|j| j.0 == c).count())
        .collect();
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(queue.jobs.len());
    let queue = (Mutex::new(queue), Condvar::new());
    let mut verdicts: Vec<Option<CaseVerdict>> = cases.iter().map(|_| None).collect();
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| work(&queue, &cases, codes));
        }
        let (lock, changed) = &queue;
        // The cases whose engine part is done, waiting for their external runs.
        let mut waiting: Vec<Waiting> = Vec::new();
        let mut judge = |waiting: &mut Vec<Waiting>, verdicts: &mut [Option<CaseVerdict>], all| {
            judge_done(&queue, &cases, codes, waiting, all, &mut |c, v| {
                done(&v);
                verdicts[c] = Some(v);
            })
        };
        // A case that counts the heap goes first, before any external run starts (the queue
        // starts quiet): at the end it would wait for the runs under way to drain, with cores
        // idle, and then hold the queued ones back.
        let quiet = |c: &usize| cases[*c].as_ref().is_ok_and(|r| r.quiet);
        let order = (0..cases.len())
            .filter(quiet)
            .chain((0..cases.len()).filter(|c| !quiet(c)));
        for c in order {
            let ready = &cases[c];
            if crate::interrupt::received().is_some() {
                break;
            }
            let r = match ready {
                Ok(r) => r,
                Err(v) => {
                    waiting.push((c, Err((**v).clone()), false));
                    judge(&mut waiting, &mut verdicts, false);
                    continue;
                }
            };
            if r.quiet {
                let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
                q.quiet = true;
                while q.running > 0 {
                    q = changed.wait(q).unwrap_or_else(|p| p.into_inner());
                }
            }
            let mut pending = runner::Pending::new(&r.case, &r.dir);
            // Beside external runs (one per core) the engine takes one thread: a second one
            // only adds rayon's joins to a machine that is already full (on 2 cores a dense
            // case cost 50 CPU-s on 2 threads against 42 on 1). Its sums are fixed-order, so
            // the results are the same.
            let busy = {
                let q = lock.lock().unwrap_or_else(|p| p.into_inner());
                q.running > 0 || !q.jobs.is_empty()
            };
            let one_thread = (busy && !r.quiet)
                .then(|| rayon::ThreadPoolBuilder::new().num_threads(1).build().ok())
                .flatten();
            let going_on = match r.clear() {
                Ok(()) => match &one_thread {
                    Some(pool) => pool.install(|| pending.engine(&r.case, &r.built, &r.dir)),
                    None => pending.engine(&r.case, &r.built, &r.dir),
                },
                Err(e) => {
                    pending.verdict.message = Some(e.clone());
                    false
                }
            };
            if r.quiet {
                lock.lock().unwrap_or_else(|p| p.into_inner()).quiet = false;
                changed.notify_all();
            }
            waiting.push((c, Ok(pending), going_on));
            judge(&mut waiting, &mut verdicts, false);
        }
        judge(&mut waiting, &mut verdicts, true);
    });
    verdicts.into_iter().flatten().collect()
}

/// Loads, builds, runs and checks one case file (see [`verify_paths`]).
pub fn verify_path(path: &Path, out: &Path, codes: &[&dyn Code]) -> CaseVerdict {
    let mut v = verify_paths(&[path.to_path_buf()], out, codes, |_| {});
    v.pop().unwrap_or_else(|| {
        CaseVerdict::error(
            &path.display().to_string(),
            path,
            out,
            "interrupted before it ran".into(),
        )
    })
}

/// The report of a run: the verdicts, the engine's and each code's version, and the machine.
pub fn report(verdicts: Vec<CaseVerdict>, codes: &[&dyn Code]) -> VerifyReport {
    let versions = std::iter::once(&crate::backend::engine::Engine as &dyn Code)
        .chain(codes.iter().copied())
        .map(|c| Version {
            code: c.name().into(),
            version: match c.installed() {
                Ok(()) => c.version().unwrap_or_else(|| "unknown version".into()),
                Err(install) => format!("not installed ({install})"),
            },
        })
        .collect();
    VerifyReport::new(verdicts, versions, machine())
}

/// What this machine is: CPU model, cores, memory, OS.
pub fn machine() -> std::collections::BTreeMap<String, String> {
    let mut m = std::collections::BTreeMap::new();
    let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
    let cpu = read("/proc/cpuinfo");
    if let Some(model) = cpu.lines().find_map(|l| l.strip_prefix("model name")) {
        m.insert(
            "cpu".into(),
            model.trim_start_matches([' ', '\t', ':']).to_string(),
        );
    }
    m.insert(
        "cores".into(),
        std::thread::available_parallelism().map_or("?".into(), |n| n.to_string()),
    );
    if let Some(mem) = read("/proc/meminfo")
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))
    {
        m.insert("memory".into(), mem.trim().to_string());
    }
    if let Some(os) = read("/etc/os-release")
        .lines()
        .find_map(|l| l.strip_prefix("PRETTY_NAME="))
    {
        m.insert("os".into(), os.trim_matches('"').to_string());
    }
    m.insert(
        "engine threads".into(),
        rayon::current_num_threads().to_string(),
    );
    m
}
