//! Plans: a `verify`, a `sweep dt` or a `sweep stability` as its list of independent runs, so that a scheduler can
//! spread them over jobs (a Slurm job array, `xargs -P`, GNU parallel) and `merge` can gather
//! the shares into the result one process would have written.
//!
//! - `dembench verify --plan FILE` (or `sweep dt|stability CASE … --plan FILE`) writes the
//!   plan: the command and its arguments, and the label of each run in order (a case of a
//!   verify; a setting and Δt of a dt sweep; a value of a stability sweep). Nothing runs.
//! - `dembench run-plan FILE --shard i/N --out DIR` runs the runs whose index k has
//!   k mod N = i, as the command would run them, into DIR: their folders, `shard.json` (the plan,
//!   the share, and whether it finished) and the share's `verify.json` or `runs.json`.
//! - `dembench merge DIR… --out OUT` checks that the shares come from one plan, copies their run
//!   folders into OUT, and writes from all the runs, in the plan's order, the `verify.json` and
//!   report, or the `sweep.json` (`stability.json`), plots and page, that the unsplit command writes: the same
//!   verdicts and values (the timings are each run's own). A share that is missing, or that
//!   never finished, is named with its runs, and the rest is merged.

use crate::backend::Code;
use crate::case::schema::Parameter;
use crate::outcome::{
    case_dir, CaseVerdict, StabilityReport, StabilityRun, SweepReport, SweepRun, VerifyReport,
};
use crate::study::dt_sweep::{Setting, SweepPlan};
use crate::study::stability::StabilityPlan;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The layout of plan and shard files.
const FORMAT: u32 = 1;

/// A share's record in its folder.
pub const SHARD_FILE: &str = "shard.json";

/// A sweep share's runs: `[(plan index, the runs' rows)]`.
pub const RUNS_FILE: &str = "runs.json";

/// A command split into its runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    format: u32,
    pub job: Job,
    /// `--codes` as given; none: the command's default.
    pub codes: Option<Vec<String>>,
    /// The runs' labels, in order.
    pub runs: Vec<String>,
}

/// The command a plan splits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "kebab-case")]
pub enum Job {
    Verify {
        cases: Vec<PathBuf>,
    },
    SweepDt {
        case: PathBuf,
        divisions: Vec<f64>,
        settings: Vec<Setting>,
    },
    SweepStability {
        case: PathBuf,
        parameter: Parameter,
        values: Vec<f64>,
    },
}

impl Job {
    /// A sweep's runs, as `dembench sweep dt` would make them.
    fn sweep(&self) -> Result<SweepPlan, String> {
        match self {
            Job::SweepDt {
                case,
                divisions,
                settings,
            } => SweepPlan::new(case, divisions, settings),
            _ => Err("not a dt sweep's plan".into()),
        }
    }

    /// A stability sweep's runs, as `dembench sweep stability` would make them.
    fn stability(&self) -> Result<StabilityPlan, String> {
        match self {
            Job::SweepStability {
                case,
                parameter,
                values,
            } => StabilityPlan::new(case, *parameter, values),
            _ => Err("not a stability sweep's plan".into()),
        }
    }
}

/// One share of a plan, as its folder records it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardRecord {
    pub plan: Plan,
    pub shard: usize,
    pub shards: usize,
    /// The plan indices of its runs.
    pub runs: Vec<usize>,
    pub finished: bool,
}

/// `i/N` with i < N.
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if i < n => Ok((i, n)),
        _ => Err(format!(
            "--shard {text}: expected i/N with 0 ≤ i < N, e.g. 0/4"
        )),
    }
}

impl Plan {
    /// A verify of these case files.
    pub fn verify(cases: Vec<PathBuf>, codes: Option<Vec<String>>) -> Plan {
        let runs = cases.iter().map(|p| p.display().to_string()).collect();
        Plan {
            format: FORMAT,
            job: Job::Verify { cases },
            codes,
            runs,
        }
    }

    /// A dt sweep of a case.
    pub fn sweep_dt(
        case: PathBuf,
        divisions: Vec<f64>,
        settings: Vec<Setting>,
        codes: Option<Vec<String>>,
    ) -> Result<Plan, String> {
        let runs = SweepPlan::new(&case, &divisions, &settings)?.labels();
        Ok(Plan {
            format: FORMAT,
            job: Job::SweepDt {
                case,
                divisions,
                settings,
            },
            codes,
            runs,
        })
    }

    /// A stability sweep of a case.
    pub fn sweep_stability(
        case: PathBuf,
        parameter: Parameter,
        values: Vec<f64>,
        codes: Option<Vec<String>>,
    ) -> Result<Plan, String> {
        let runs = StabilityPlan::new(&case, parameter, &values)?.labels();
        Ok(Plan {
            format: FORMAT,
            job: Job::SweepStability {
                case,
                parameter,
                values,
            },
            codes,
            runs,
        })
    }

    pub fn write(&self, path: &Path) -> Result<(), String> {
        write_json(path, self)
    }

    pub fn read(path: &Path) -> Result<Plan, String> {
        let plan: Plan = read_json(path)?;
        if plan.format != FORMAT {
            return Err(format!(
                "{}: plan layout {}, expected {FORMAT}",
                path.display(),
                plan.format
            ));
        }
        Ok(plan)
    }

    /// The plan indices of share `shard` of `shards`: every `shards`-th run from `shard`.
    pub fn share(&self, shard: usize, shards: usize) -> Vec<usize> {
        (0..self.runs.len())
            .filter(|k| k % shards == shard)
            .collect()
    }
}

fn write_json(path: &Path, value: &impl Serialize) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// What a share ran.
pub enum ShareResult {
    Verify(VerifyReport),
    Sweep(Vec<(usize, Vec<SweepRun>)>),
    Stability(Vec<(usize, Vec<StabilityRun>)>),
}

/// Runs share `shard` of `shards` of the plan into `out`, with the `codes` the plan asks for.
pub fn run_share(
    plan: &Plan,
    (shard, shards): (usize, usize),
    codes: &[&dyn Code],
    out: &Path,
) -> Result<ShareResult, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut record = ShardRecord {
        plan: plan.clone(),
        shard,
        shards,
        runs: plan.share(shard, shards),
        finished: false,
    };
    let record_path = out.join(SHARD_FILE);
    write_json(&record_path, &record)?;
    let interrupted = || crate::interrupt::received().is_some();
    let result = match &plan.job {
        Job::Verify { cases } => {
            let paths: Vec<_> = record.runs.iter().map(|&k| cases[k].clone()).collect();
            let verdicts = crate::verify::verify_paths(&paths, out, codes, |v| {
                eprintln!("{:<5} {}", v.status.word(), v.name)
            });
            let report = crate::verify::report(verdicts, codes);
            write_json(&out.join("verify.json"), &report)?;
            ShareResult::Verify(report)
        }
        Job::SweepDt { .. } => {
            let sweep = plan.job.sweep()?;
            ShareResult::Sweep(run_each(&record.runs, out, |k| sweep.run(k, codes, out))?)
        }
        Job::SweepStability { .. } => {
            let sweep = plan.job.stability()?;
            ShareResult::Stability(run_each(&record.runs, out, |k| sweep.run(k, codes, out))?)
        }
    };
    record.finished = !interrupted();
    write_json(&record_path, &record)?;
    Ok(result)
}

/// Runs each of a sweep share's runs in turn until an interruption, writing what it has after
/// every run (a share cut short keeps what it finished): `[(plan index, the run's rows)]`.
fn run_each<R: Serialize>(
    runs: &[usize],
    out: &Path,
    mut run: impl FnMut(usize) -> Result<Vec<R>, String>,
) -> Result<Vec<(usize, Vec<R>)>, String> {
    let mut done = Vec::new();
    for &k in runs {
        if crate::interrupt::received().is_some() {
            break;
        }
        done.push((k, run(k)?));
        write_json(&out.join(RUNS_FILE), &done)?;
    }
    write_json(&out.join(RUNS_FILE), &done)?;
    Ok(done)
}

/// What a merge gathered.
pub struct Merged {
    /// A line for each share that is missing or did not finish, naming its runs.
    pub missing: Vec<String>,
    pub result: MergedResult,
}

pub enum MergedResult {
    Verify(VerifyReport),
    Sweep(SweepReport),
    Stability(StabilityReport),
}

/// Merges the shares in `dirs` into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Merged, String> {
    let mut shares: Vec<(PathBuf, ShardRecord)> = Vec::new();
    let mut missing = Vec::new();
    for dir in dirs {
        let path = dir.join(SHARD_FILE);
        if !path.exists() {
            missing.push(format!(
                "{}: no {SHARD_FILE}: the share never started, or this is not a share's folder",
                dir.display()
            ));
            continue;
        }
        shares.push((dir.clone(), read_json(&path)?));
    }
    let Some((first_dir, first)) = shares.first() else {
        return Err("no share to merge: none of the folders has a shard.json".into());
    };
    let plan = first.plan.clone();
    for (dir, s) in &shares {
        if s.plan != plan || s.shards != first.shards {
            return Err(format!(
                "{}: a share of another plan than {}'s",
                dir.display(),
                first_dir.display()
            ));
        }
    }
    let shards = first.shards;
    for i in 0..shards {
        let runs = |i| {
            plan.share(i, shards)
                .iter()
                .map(|&k| plan.runs[k].clone())
                .collect::<Vec<_>>()
                .join(", ")
        };
        match shares.iter().find(|(_, s)| s.shard == i) {
            None => missing.push(format!(
                "share {i}/{shards} never reported: its runs {} are missing",
                runs(i)
            )),
            Some((dir, s)) if !s.finished => missing.push(format!(
                "share {i}/{shards} ({}) did not finish: what it finished of {} is merged",
                dir.display(),
                runs(i)
            )),
            _ => {}
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let result = match &plan.job {
        Job::Verify { .. } => {
            let mut indexed: Vec<(usize, CaseVerdict)> = Vec::new();
            let mut versions_machine = None;
            for (dir, s) in &shares {
                let Ok(report) = read_json::<VerifyReport>(&dir.join("verify.json")) else {
                    continue;
                };
                for (k, mut v) in s.runs.iter().copied().zip(report.cases) {
                    copy_tree(&case_dir(dir, &v.name), &case_dir(out, &v.name))?;
                    v.out_dir = case_dir(out, &v.name);
                    indexed.push((k, v));
                }
                versions_machine.get_or_insert((report.versions, report.machine));
            }
            indexed.sort_by_key(|(k, _)| *k);
            let (versions, machine) = versions_machine.unwrap_or_default();
            let report = VerifyReport::new(
                indexed.into_iter().map(|(_, v)| v).collect(),
                versions,
                machine,
            );
            write_json(&out.join("verify.json"), &report)?;
            MergedResult::Verify(report)
        }
        Job::SweepDt { .. } => {
            let runs = gather::<SweepRun>(&plan, &shares, out)?;
            MergedResult::Sweep(plan.job.sweep()?.report(runs, out)?)
        }
        Job::SweepStability { .. } => {
            let runs = gather::<StabilityRun>(&plan, &shares, out)?;
            MergedResult::Stability(plan.job.stability()?.report(runs, out)?)
        }
    };
    Ok(Merged { missing, result })
}

/// A sweep's rows from every share, in plan order, with each run's folder copied into `out`.
fn gather<R: serde::de::DeserializeOwned>(
    plan: &Plan,
    shares: &[(PathBuf, ShardRecord)],
    out: &Path,
) -> Result<Vec<R>, String> {
    let mut indexed: Vec<(usize, Vec<R>)> = Vec::new();
    for (dir, _) in shares {
        let Ok(runs) = read_json::<Vec<(usize, Vec<R>)>>(&dir.join(RUNS_FILE)) else {
            continue;
        };
        for (k, rows) in runs {
            copy_tree(&dir.join(&plan.runs[k]), &out.join(&plan.runs[k]))?;
            indexed.push((k, rows));
        }
    }
    indexed.sort_by_key(|(k, _)| *k);
    Ok(indexed.into_iter().flat_map(|(_, r)| r).collect())
}

/// Copies a folder and everything in it (a run's output) to `to`.
fn copy_tree(from: &Path, to: &Path) -> Result<(), String> {
    if !from.exists() {
        return Ok(());
    }
    std::fs::create_dir_all(to).map_err(|e| format!("{}: {e}", to.display()))?;
    for entry in std::fs::read_dir(from).map_err(|e| format!("{}: {e}", from.display()))? {
        let entry = entry.map_err(|e| format!("{}: {e}", from.display()))?;
        let target = to.join(entry.file_name());
        if entry.file_type().map_err(|e| e.to_string())?.is_dir() {
            copy_tree(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)
                .map_err(|e| format!("{}: {e}", entry.path().display()))?;
        }
    }
    Ok(())
}
