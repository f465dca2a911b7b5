//! `dembench verify`: every case, every code, one report.

use super::{bad_input, case_paths, emit_json, out_dir, select_codes};
use harness::outcome::VerifyReport;
use harness::report::text;
use harness::verify;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What `verify` writes or checks besides its run: a JUnit file, a baseline to compare with.
pub struct Extras {
    pub junit: Option<PathBuf>,
    /// An earlier run's directory and the relative tolerance.
    pub baseline: Option<(PathBuf, f64)>,
}

/// The earlier run's report, read before anything runs so that a bad directory costs nothing.
fn read_baseline(dir: &Path) -> Result<VerifyReport, String> {
    let path = dir.join("verify.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

pub fn run(
    cases: Option<PathBuf>,
    out: Option<PathBuf>,
    codes: Option<Vec<String>>,
    extras: Extras,
) -> ExitCode {
    let junit = extras.junit;
    let baseline = match &extras.baseline {
        Some((dir, tolerance)) => match read_baseline(dir) {
            Ok(r) => Some((dir.clone(), *tolerance, r)),
            Err(e) => return bad_input(format!("--baseline: {e}")),
        },
        None => None,
    };
    let codes = select_codes(codes);
    let paths = match case_paths(cases) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let out = out_dir(out, "");
    if let Err(e) = std::fs::create_dir_all(&out) {
        return bad_input(format!("{}: {e}", out.display()));
    }
    let verdicts = verify::verify_paths(&paths, &out, &codes, |v| {
        let codes_line: Vec<String> = v
            .codes
            .iter()
            .map(|c| format!("{} {}", c.code, c.status.word()))
            .collect();
        eprintln!(
            "{:<5} {}  {}",
            v.status.word(),
            v.name,
            codes_line.join(", ")
        );
        // An error's reason on the console too, not only in verify.json.
        if v.status == harness::outcome::CaseStatus::Error {
            if let Some(m) = &v.message {
                eprintln!("      {m}");
            }
        }
    });
    say!("{}", text::table(&verdicts));
    let ran = verdicts.len();
    let mut report = verify::report(verdicts, &codes);
    let signal = harness::interrupt::received();
    if let Some(s) = signal {
        report.interrupted = Some(format!(
            "{} after {ran} of {} cases (the last may be cut short)",
            harness::interrupt::name(s),
            paths.len()
        ));
    }
    let json = out.join("verify.json");
    match serde_json::to_string_pretty(&report) {
        Ok(text) => {
            if let Err(e) = std::fs::write(&json, text + "\n") {
                eprintln!("error: {}: {e}", json.display());
                return ExitCode::from(3);
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(3);
        }
    }
    if let Some(path) = &junit {
        let written = harness::report::junit::xml(&report, harness::outcome::in_ci())
            .and_then(|text| std::fs::write(path, text).map_err(|e| e.to_string()));
        match written {
            Ok(()) => sayln!("junit: {}", path.display()),
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                return ExitCode::from(3);
            }
        }
    }
    // The comparison first: the report shows it (a column, a section, grey curves).
    let mut unchanged = true;
    let mut compared = None;
    let path = out.join(harness::baseline::FILE);
    // A baseline.json of an earlier run into this folder is not this run's.
    let _ = std::fs::remove_file(&path);
    if let (None, Some((dir, tolerance, base))) = (signal, &baseline) {
        let comparison = harness::baseline::compare(&report, &out, base, dir, *tolerance);
        say!("{}", comparison.text());
        if let Ok(text) = serde_json::to_string_pretty(&comparison) {
            if let Err(e) = std::fs::write(&path, text + "\n") {
                eprintln!("error: {}: {e}", path.display());
            }
        }
        unchanged = comparison.ok();
        compared = Some(comparison);
    }
    write_report(&report, &out);
    if let (Some(s), Some(what)) = (signal, &report.interrupted) {
        eprintln!(
            "interrupted by {what}; {} holds what finished",
            json.display()
        );
        return ExitCode::from(harness::interrupt::exit_code(s));
    }
    emit_json(&serde_json::json!({ "verify": &report, "baseline": compared }));
    if report.ok() && unchanged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Writes the HTML report of a verify directory and prints the tally.
pub fn write_report(report: &VerifyReport, out: &Path) {
    match harness::report::write(out) {
        Ok(index) => sayln!("report: {}", index.display()),
        Err(e) => eprintln!("error: cannot write the report: {e}"),
    }
    sayln!(
        "{} passed, {} failed, {} errors; wrote {}",
        report.passed,
        report.failed,
        report.errors,
        out.join("verify.json").display()
    );
}
