//! `dembench run-plan FILE --shard i/N` and `dembench merge DIR…`: a verify or a sweep spread
//! over jobs ([`harness::plan`]).

use super::{bad_input, emit_json, engine_unless, select_codes};
use harness::plan::{self, Job, MergedResult, Plan, ShareResult};
use harness::report::text;
use harness::study::{dt_sweep, stability};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Writes a plan and says how to run it.
pub fn write(plan: &Plan, file: &Path) -> ExitCode {
    if let Err(e) = plan.write(file) {
        return bad_input(e);
    }
    sayln!(
        "wrote {}: {} runs; run share i of N with: dembench run-plan {} --shard i/N --out DIR, \
         then: dembench merge DIR… --out OUT",
        file.display(),
        plan.runs.len(),
        file.display()
    );
    ExitCode::SUCCESS
}

pub fn run_plan(file: &Path, shard: &str, out: &Path) -> ExitCode {
    let plan = match Plan::read(file) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let share = match plan::parse_shard(shard) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let codes = match plan.job {
        Job::Verify { .. } => select_codes(plan.codes.clone()),
        Job::SweepDt { .. } | Job::SweepStability { .. } => engine_unless(plan.codes.clone()),
    };
    let result = match plan::run_share(&plan, share, &codes, out) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(3);
        }
    };
    let ran = plan.share(share.0, share.1).len();
    sayln!(
        "share {}/{}: {ran} of {} runs; wrote {}",
        share.0,
        share.1,
        plan.runs.len(),
        out.display()
    );
    if let Some(signal) = harness::interrupt::received() {
        eprintln!("interrupted by {}", harness::interrupt::name(signal));
        return ExitCode::from(harness::interrupt::exit_code(signal));
    }
    match result {
        ShareResult::Verify(report) if report.failed + report.errors > 0 => ExitCode::from(1),
        _ => ExitCode::SUCCESS,
    }
}

pub fn merge(dirs: &[PathBuf], out: &Path) -> ExitCode {
    let merged = match plan::merge(dirs, out) {
        Ok(m) => m,
        Err(e) => return bad_input(e),
    };
    for line in &merged.missing {
        eprintln!("missing: {line}");
    }
    let failed = match &merged.result {
        MergedResult::Verify(report) => {
            say!("{}", text::table(&report.cases));
            emit_json(report);
            super::verify::write_report(report, out);
            report.failed + report.errors > 0
        }
        MergedResult::Sweep(report) => {
            say!("{}", dt_sweep::table(report));
            sayln!("wrote {}", out.join("sweep.json").display());
            emit_json(report);
            false
        }
        MergedResult::Stability(report) => {
            say!("{}", stability::table(report));
            sayln!("wrote {}", out.join("stability.json").display());
            emit_json(report);
            false
        }
    };
    if failed || !merged.missing.is_empty() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
