//! `dembench codes`: the installed codes and their versions, what each runs by kind of case,
//! and which shipped case each can represent (and why not).

use super::{bad_input, case_paths};
use harness::backend;
use harness::case::{self, build, CaseKind};
use std::path::PathBuf;
use std::process::ExitCode;

const KINDS: [CaseKind; 10] = [
    CaseKind::Collision,
    CaseKind::Bulk,
    CaseKind::Loop,
    CaseKind::Motion,
    CaseKind::Biaxial,
    CaseKind::Cyclic,
    CaseKind::Staged,
    CaseKind::Cooling,
    CaseKind::Agglomeration,
    CaseKind::Silo,
];

pub fn run(cases: Option<PathBuf>) -> ExitCode {
    let paths = match case_paths(cases) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let codes = backend::codes();
    // Columns as wide as the longest code name (at least 10), and the case column as the
    // longest case name (at least 34).
    let name_w = codes.iter().map(|c| c.name().len()).max().unwrap_or(9);
    let col = |c: &&dyn backend::Code| c.name().len().max(10);
    let first_w = paths
        .iter()
        .filter_map(|p| case::load(p).ok())
        .map(|c| c.name().len())
        .max()
        .unwrap_or(0)
        .max(34);
    println!("{:<name_w$} {:<10} version", "code", "installed");
    for c in &codes {
        let (installed, version) = match c.installed() {
            Ok(()) => ("yes", c.version().unwrap_or_else(|| "?".into())),
            Err(install) => ("NO", format!("(install: {install})")),
        };
        println!("{:<name_w$} {:<10} {}", c.name(), installed, version);
    }
    println!();
    let header = |first: &str| {
        let mut h = format!("{first:<first_w$}");
        for c in &codes {
            h.push_str(&format!(" {:<w$}", c.name(), w = col(c)));
        }
        h
    };
    println!("{}", header("kind"));
    let mut reasons = Vec::new();
    for kind in KINDS {
        let mut line = format!("{:<first_w$}", kind.as_str());
        for c in &codes {
            match c.runs_kind(kind) {
                Ok(()) => line.push_str(&format!(" {:<w$}", "yes", w = col(c))),
                Err(r) => {
                    line.push_str(&format!(" {:<w$}", "-", w = col(c)));
                    reasons.push(format!("{} cases / {}: {r}", kind.as_str(), c.name()));
                }
            }
        }
        println!("{line}");
    }
    println!();
    println!("{}", header("case"));
    for path in paths {
        let Ok(case) = case::load(&path) else {
            continue;
        };
        let Ok(built) = build::build(&case) else {
            continue;
        };
        let mut line = format!("{:<first_w$}", case.name());
        for c in &codes {
            match c.supports(&case, &built) {
                Ok(()) => line.push_str(&format!(" {:<w$}", "yes", w = col(c))),
                Err(r) => {
                    line.push_str(&format!(" {:<w$}", "-", w = col(c)));
                    if c.runs_kind(case.file.case.kind).is_ok() {
                        reasons.push(format!("{} / {}: unsupported: {r}", case.name(), c.name()));
                    }
                }
            }
        }
        println!("{line}");
    }
    println!();
    for r in reasons {
        println!("{r}");
    }
    ExitCode::SUCCESS
}
