//! Running one case: in the engine, then in each external code asked for, each result checked
//! against the case's references and the external codes against the engine. `dembench run`,
//! `verify` and the studies all run cases through here.
//!
//! `verify` runs a case's external codes beside the engine and beside each other
//! ([`run_case_beside`]): each external code is a process of its own, mostly on one core, so
//! on a machine of two cores the engine's threads and they share the cores, and a case takes
//! about as long as its slowest code rather than the sum of all. Nothing a run computes depends
//! on the other runs (every code starts from the built case in a folder of its own, and the
//! engine's sums are fixed-order). The one figure that counts the harness's own heap,
//! `heap_growth`, belongs to bulk cases, whose external codes verify does not run. Only the
//! speeds such a verdict records are not benchmarks: `dembench bench` and `dembench run` run
//! one code at a time.

use crate::backend::{self, Code, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::compare;
use crate::outcome::{in_ci, CaseStatus, CaseVerdict, CodeResult, Summary};
use crate::reference::{self, Reference};
use crate::series::Series;
use std::path::Path;

/// Runs a built case in the engine and in `codes` (external codes; the engine always runs),
/// writing under `out_dir`, and checks every result.
pub fn run_case(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn Code],
) -> CaseVerdict {
    run_case_with(case, built, out_dir, codes, false)
}

/// [`run_case`] with the external codes running beside the engine (see the module docs).
pub fn run_case_beside(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn Code],
) -> CaseVerdict {
    run_case_with(case, built, out_dir, codes, true)
}

fn run_case_with(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn Code],
    beside: bool,
) -> CaseVerdict {
    let mut verdict = CaseVerdict::error(case.name(), &case.path, out_dir, String::new());
    verdict.kind = Some(case.file.case.kind);
    verdict.message = None;
    let refs = match reference::of_case(case) {
        Ok(r) => r,
        Err(e) => {
            verdict.message = Some(format!("no reference: {e}"));
            Vec::new()
        }
    };
    // The case's folder holds this run only: no code's earlier results stay beside it.
    let keep = built.checkpoints.resume.then_some("engine");
    if let Err(e) = backend::clear_code_dirs(out_dir, keep) {
        verdict.message = Some(e);
        return verdict;
    }
    // Bulk cases have no cross-code quantity (their trajectories diverge); `dembench bench`
    // runs them in every code, and so does a run asked for particle frames, to compare them.
    let bulk = case.file.case.kind == CaseKind::Bulk && built.particle_frames.is_none();
    let external = !codes.is_empty() && !bulk;
    let (engine_status, statuses) = if beside && external {
        std::thread::scope(|s| {
            let others = s.spawn(|| run_externals_at_once(case, built, out_dir, codes));
            let engine = backend::engine::Engine.run(case, built, out_dir);
            let statuses = others
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (engine, Some(statuses))
        })
    } else {
        (backend::engine::Engine.run(case, built, out_dir), None)
    };
    match engine_status {
        RunStatus::Failed {
            failure,
            message,
            log,
        } => {
            verdict.failure = Some(failure);
            verdict.message = Some(format!("{message} (log: {})", log.display()));
        }
        RunStatus::Finished(mut summary) => {
            if case.file.case.kind == CaseKind::Loop {
                let path = out_dir.join("engine/series.csv");
                match Series::read_csv(&path)
                    .and_then(|s| reference::loops::loop_force_error(case, &s, Default::default()))
                {
                    Ok(e) => {
                        summary.measured.insert("loop_force_error".into(), e);
                    }
                    Err(e) => {
                        verdict.message = Some(e);
                        return verdict;
                    }
                }
            }
            verdict.checks = compare::against_references(case, &refs, |q| summary.get(q));
            let all = verdict.checks.iter().all(|c| c.pass);
            verdict.status = if refs.is_empty() {
                CaseStatus::Error
            } else if all {
                CaseStatus::Pass
            } else {
                CaseStatus::Fail
            };
            verdict.summary = Some(*summary);
        }
        other => verdict.message = Some(format!("engine: {}", other.status().word())),
    }
    // After a signal no further code starts.
    let interrupted = crate::interrupt::received().is_some();
    if external && (!interrupted || statuses.is_some()) {
        let statuses = statuses.unwrap_or_else(|| run_externals(case, built, out_dir, codes));
        verdict.codes = judge_codes(
            case,
            out_dir,
            codes,
            statuses,
            &refs,
            verdict.summary.as_ref(),
        );
        if verdict.status == CaseStatus::Pass && verdict.codes.iter().any(|c| c.fails(in_ci())) {
            verdict.status = CaseStatus::Fail;
        }
    }
    verdict
}

/// Runs a case in each external code and compares it with the closed form and the engine.
pub fn run_codes(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn Code],
    refs: &[Reference],
    engine: Option<&Summary>,
) -> Vec<CodeResult> {
    let statuses = run_externals(case, built, out_dir, codes);
    judge_codes(case, out_dir, codes, statuses, refs, engine)
}

/// Runs the case in each code in turn; after a signal no further code starts.
fn run_externals(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn Code],
) -> Vec<RunStatus> {
    codes
        .iter()
        .take_while(|_| crate::interrupt::received().is_none())
        .map(|code| code.run(case, built, out_dir))
        .collect()
}

/// Runs the case in every code at once, one thread each (each code is its own process); the
/// statuses in the order of `codes`.
fn run_externals_at_once(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn Code],
) -> Vec<RunStatus> {
    std::thread::scope(|s| {
        let runs: Vec<_> = codes
            .iter()
            .map(|code| s.spawn(move || code.run(case, built, out_dir)))
            .collect();
        runs.into_iter()
            .map(|r| {
                r.join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
            .collect()
    })
}

/// Each code's result checked against the closed form and the engine.
fn judge_codes(
    case: &Case,
    out_dir: &Path,
    codes: &[&dyn Code],
    statuses: Vec<RunStatus>,
    refs: &[Reference],
    engine: Option<&Summary>,
) -> Vec<CodeResult> {
    let engine_series = Series::read_csv(&out_dir.join("engine/series.csv")).ok();
    codes
        .iter()
        .zip(statuses)
        .map(|(code, status)| {
            let mut r = CodeResult {
                code: code.name().into(),
                status: status.status(),
                failure: None,
                message: None,
                log: None,
                checks: Vec::new(),
                cross: Vec::new(),
                summary: None,
            };
            match status {
                RunStatus::Finished(mut summary) => {
                    if case.file.case.kind == CaseKind::Loop {
                        let path = out_dir.join(code.name()).join("series.csv");
                        if let Ok(e) = Series::read_csv(&path).and_then(|s| {
                            reference::loops::loop_force_error(case, &s, code.adhesive_update())
                        }) {
                            summary.measured.insert("loop_force_error".into(), e);
                        }
                    }
                    r.checks = compare::against_references(case, refs, |q| summary.get(q));
                    if let Some(e) = engine {
                        let other = summary.comparable();
                        let get = |q: &str| other.iter().find(|(k, _)| k == q).map(|(_, v)| *v);
                        let series =
                            Series::read_csv(&out_dir.join(code.name()).join("series.csv")).ok();
                        let curves = match (&engine_series, &series) {
                            (Some(a), Some(b)) if case.file.case.kind != CaseKind::Bulk => {
                                Some((a, b))
                            }
                            _ => None,
                        };
                        r.cross =
                            compare::cross::checks(case, code.name(), &e.comparable(), get, curves);
                    }
                    r.summary = Some(*summary);
                }
                RunStatus::Failed {
                    failure,
                    message,
                    log,
                } => {
                    r.failure = Some(failure);
                    r.message = Some(message);
                    r.log = Some(log);
                }
                // The reports print the status word before the message.
                RunStatus::Unsupported(reason) => r.message = Some(reason),
                RunStatus::NotInstalled { install } => {
                    r.message = Some(format!("install: {install}"))
                }
            }
            r
        })
        .collect()
}
