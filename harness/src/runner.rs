//! Running one case: in the engine, then in each external code asked for, each result checked
//! against the case's references and the external codes against the engine. `dembench run`,
//! `verify` and the studies all run cases through here.
//!
//! `verify` runs the engine's parts of its cases in turn and the external codes' runs beside
//! them, from a queue of their own (`verify_paths` in the verify module, which calls this one);
//! a case is judged once its runs are done. For that a case is split here into its parts:
//! [`clear`] its folder, the [`Pending::engine`] run, and [`Pending::finish`] with the external
//! codes' statuses.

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
    let mut pending = Pending::new(case, out_dir);
    if let Err(e) = clear(built, out_dir) {
        pending.verdict.message = Some(e);
        return pending.verdict;
    }
    let going_on = pending.engine(case, built, out_dir);
    // After a signal no further code starts.
    let statuses =
        if going_on && external(case, built, codes) && crate::interrupt::received().is_none() {
            Some(run_externals(case, built, out_dir, codes))
        } else {
            None
        };
    pending.finish(case, out_dir, codes, statuses)
}

/// Whether a case runs in external codes: bulk cases have no cross-code quantity (their
/// trajectories diverge); `dembench bench` runs them in every code, and so does a run asked
/// for particle frames, to compare them.
pub fn external(case: &Case, built: &BuiltCase, codes: &[&dyn Code]) -> bool {
    let bulk = case.file.case.kind == CaseKind::Bulk && built.particle_frames.is_none();
    !codes.is_empty() && !bulk
}

/// Empties the case's folder before any code runs in it: it holds this run only, and no
/// code's earlier results stay beside it (a resumed engine run keeps its own).
pub fn clear(built: &BuiltCase, out_dir: &Path) -> Result<(), String> {
    let keep = built.checkpoints.resume.then_some("engine");
    backend::clear_code_dirs(out_dir, keep)
}

/// A case between its runs: the verdict so far and the references it is checked against. The
/// engine's part ([`Pending::engine`]) and the external codes' runs are independent; the
/// external codes are judged once both are done ([`Pending::finish`]).
pub struct Pending {
    pub verdict: CaseVerdict,
    refs: Vec<Reference>,
}

impl Pending {
    /// The case's verdict before anything ran, with its references.
    pub fn new(case: &Case, out_dir: &Path) -> Pending {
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
        Pending { verdict, refs }
    }

    /// Runs the case in the engine (its folder cleared first, see [`clear`]) and checks the
    /// engine's result; false when the engine's result could not be measured, and no external
    /// code is judged.
    pub fn engine(&mut self, case: &Case, built: &BuiltCase, out_dir: &Path) -> bool {
        let verdict = &mut self.verdict;
        match backend::engine::Engine.run(case, built, out_dir) {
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
                    match Series::read_csv(&path).and_then(|s| {
                        reference::loops::loop_force_error(case, &s, Default::default())
                    }) {
                        Ok(e) => {
                            summary.measured.insert("loop_force_error".into(), e);
                        }
                        Err(e) => {
                            verdict.message = Some(e);
                            return false;
                        }
                    }
                }
                verdict.checks = compare::against_references(case, &self.refs, |q| summary.get(q));
                let all = verdict.checks.iter().all(|c| c.pass);
                verdict.status = if self.refs.is_empty() {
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
        true
    }

    /// The verdict, with the external codes' `statuses` (in the order of `codes`; none when
    /// they did not run) judged against the references and the engine.
    pub fn finish(
        self,
        case: &Case,
        out_dir: &Path,
        codes: &[&dyn Code],
        statuses: Option<Vec<RunStatus>>,
    ) -> CaseVerdict {
        let Pending { mut verdict, refs } = self;
        if let Some(statuses) = statuses {
            verdict.codes = judge_codes(
                case,
                out_dir,
                codes,
                statuses,
                &refs,
                verdict.summary.as_ref(),
            );
            if verdict.status == CaseStatus::Pass && verdict.codes.iter().any(|c| c.fails(in_ci()))
            {
                verdict.status = CaseStatus::Fail;
            }
        }
        verdict
    }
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
