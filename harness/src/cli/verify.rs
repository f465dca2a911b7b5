//! `dembench verify`: every case, every code, one report.

use super::{bad_input, case_paths, out_dir, select_codes};
use harness::report::text;
use harness::verify;
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(
    cases: Option<PathBuf>,
    out: Option<PathBuf>,
    codes: Option<Vec<String>>,
    junit: Option<PathBuf>,
) -> ExitCode {
    let codes = select_codes(codes);
    let paths = match case_paths(cases) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let out = out_dir(out, "");
    if let Err(e) = std::fs::create_dir_all(&out) {
        return bad_input(format!("{}: {e}", out.display()));
    }
    let mut verdicts = Vec::new();
    for path in &paths {
        let v = verify::verify_path(path, &out, &codes);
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
        verdicts.push(v);
    }
    print!("{}", text::table(&verdicts));
    let report = verify::report(verdicts, &codes);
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
            Ok(()) => println!("junit: {}", path.display()),
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                return ExitCode::from(3);
            }
        }
    }
    match harness::report::write(&out) {
        Ok(index) => println!("report: {}", index.display()),
        Err(e) => eprintln!("error: cannot write the report: {e}"),
    }
    println!(
        "{} passed, {} failed, {} errors; wrote {}",
        report.passed,
        report.failed,
        report.errors,
        json.display()
    );
    if report.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
