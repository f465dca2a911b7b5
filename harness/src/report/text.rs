//! The verdicts as a text table, for the terminal.

use crate::outcome::{CaseVerdict, Check, CodeStatus};

/// The check table as text: case, quantity, reference, measured, relative error, tolerance,
/// result.
pub fn table(verdicts: &[CaseVerdict]) -> String {
    let mut rows = vec![[
        "case".to_string(),
        "quantity".into(),
        "reference".into(),
        "measured".into(),
        "rel.error".into(),
        "tolerance".into(),
        "result".into(),
    ]];
    for v in verdicts {
        if v.checks.is_empty() {
            rows.push([
                v.name.clone(),
                "-".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                format!(
                    "{}: {}",
                    v.status.word().to_uppercase(),
                    v.message.clone().unwrap_or_default()
                ),
            ]);
        }
        let mut all: Vec<(String, &Check)> =
            v.checks.iter().map(|c| ("engine".to_string(), c)).collect();
        for r in &v.codes {
            if r.status != CodeStatus::Finished {
                rows.push([
                    v.name.clone(),
                    format!("[{}]", r.code),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    format!(
                        "{}: {}",
                        r.status.word(),
                        r.message.clone().unwrap_or_default()
                    ),
                ]);
            }
            all.extend(r.checks.iter().map(|c| (r.code.clone(), c)));
            all.extend(r.cross.iter().map(|c| (format!("{} vs engine", r.code), c)));
        }
        for (who, c) in all {
            rows.push([
                v.name.clone(),
                if who == "engine" {
                    c.quantity.clone()
                } else {
                    format!("[{who}] {}", c.quantity)
                },
                format!("{:.6e}", c.reference),
                format!("{:.6e}", c.measured),
                format!("{:.2e}", c.error),
                format!("{:e}", c.tolerance),
                if c.pass { "pass" } else { "FAIL" }.into(),
            ]);
        }
    }
    let widths: Vec<usize> = (0..7)
        .map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for r in &rows {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(k, (cell, w))| {
                if k == 6 {
                    cell.clone()
                } else {
                    format!("{cell:<w$}")
                }
            })
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    out
}
