//! `summary.md`: the verdicts as Markdown tables, for a pull request or a lab notebook.

use super::input::Run;
use crate::outcome::{Check, CodeStatus};
use std::fmt::Write;

fn row(out: &mut String, who: &str, c: &Check) {
    let _ = writeln!(
        out,
        "| {who} | {} | {:.6e} | {:.6e} | {:.2e} | {:e} | {} |",
        c.quantity,
        c.reference,
        c.measured,
        c.error,
        c.tolerance,
        if c.pass { "pass" } else { "**FAIL**" }
    );
}

/// The Markdown summary of a run.
pub fn summary(run: &Run) -> String {
    let run = &run.verify;
    let mut out = String::from("# dembench verification\n\n");
    let _ = writeln!(
        out,
        "{} passed, {} failed, {} errors, {} cases.\n",
        run.passed,
        run.failed,
        run.errors,
        run.cases.len()
    );
    out.push_str("| case | status | codes |\n|---|---|---|\n");
    for c in &run.cases {
        let codes: Vec<String> = c
            .codes
            .iter()
            .map(|r| format!("{} {}", r.code, r.status.word()))
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} |",
            c.name,
            c.status.word(),
            codes.join(", ")
        );
    }
    for c in &run.cases {
        let _ = writeln!(out, "\n## {}\n", c.name);
        if let Some(m) = &c.message {
            let _ = writeln!(out, "{m}\n");
        }
        out.push_str(
            "| code | quantity | reference | measured | rel. error | tolerance | result |\n",
        );
        out.push_str("|---|---|---|---|---|---|---|\n");
        for k in &c.checks {
            row(&mut out, "engine", k);
        }
        for r in &c.codes {
            for k in &r.checks {
                row(&mut out, &r.code, k);
            }
            for k in &r.cross {
                row(&mut out, &format!("{} vs engine", r.code), k);
            }
            if r.status != CodeStatus::Finished {
                let _ = writeln!(
                    out,
                    "| {} | – | – | – | – | – | {}: {} |",
                    r.code,
                    r.status.word(),
                    r.message.as_deref().unwrap_or("")
                );
            }
        }
    }
    out
}
