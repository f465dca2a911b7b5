//! A verify run against an earlier one: `dembench verify --baseline DIR`.
//!
//! For every case both runs hold, and every code that finished in both, each measured quantity
//! (the summary's comparable quantities: those against the closed form and those compared
//! across codes) and each column of the series, as the largest difference on the baseline's
//! output times relative to the baseline's largest |value| ([`crate::compare::cross`]'s curve
//! difference). A quantity changes when its relative difference exceeds the tolerance (1e-9 by
//! default: every code here is deterministic, so a run repeats itself to the last digit unless
//! something changed). Cases or codes that only one run holds are listed, not judged.

use crate::compare::cross::curve_difference;
use crate::outcome::{case_dir, relative_error, CodeStatus, Summary, VerifyReport};
use crate::series::Series;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a verify run writes its comparison with the baseline, for the report.
pub const FILE: &str = "baseline.json";

/// The default relative tolerance of a baseline comparison.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// One quantity that moved.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Change {
    pub case: String,
    pub code: String,
    /// A summary quantity, or `curve:<column>` for a series column.
    pub quantity: String,
    pub baseline: f64,
    pub now: f64,
    /// |now − baseline|/|baseline| (the absolute difference for a zero baseline); for a curve,
    /// its largest difference relative to the baseline's largest |value|.
    pub relative: f64,
    /// For a curve, its RMS difference relative to the baseline's largest |value|.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms: Option<f64>,
}

/// What a run changed against its baseline.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Comparison {
    /// The baseline's directory (absolute).
    #[serde(default)]
    pub baseline_dir: PathBuf,
    pub tolerance: f64,
    /// Quantities and curves compared.
    pub compared: usize,
    pub changes: Vec<Change>,
    /// `case [code]` that one run holds and the other does not.
    pub only_in_baseline: Vec<String>,
    pub only_now: Vec<String>,
}

impl Comparison {
    /// The comparison a verify run wrote into its directory, if it had a baseline.
    pub fn read(run_dir: &Path) -> Option<Comparison> {
        let text = std::fs::read_to_string(run_dir.join(FILE)).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// The changes of one case.
    pub fn of_case<'a>(&'a self, case: &'a str) -> impl Iterator<Item = &'a Change> + 'a {
        self.changes.iter().filter(move |c| c.case == case)
    }

    /// Whether the baseline holds the case's run in `code` (or the run is new).
    pub fn holds(&self, case: &str, code: &str) -> bool {
        !self
            .only_now
            .iter()
            .any(|k| *k == format!("{case} [{code}]"))
    }

    pub fn ok(&self) -> bool {
        self.changes.is_empty()
    }

    /// One line per change, and a last line with the counts.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for c in &self.changes {
            let what = if c.quantity.starts_with("curve:") {
                format!(
                    "differs by {:.3e} of the baseline's largest value (RMS {:.3e})",
                    c.relative,
                    c.rms.unwrap_or(f64::NAN)
                )
            } else {
                format!(
                    "{:e} → {:e} (relative {:.3e})",
                    c.baseline, c.now, c.relative
                )
            };
            s += &format!(
                "changed against the baseline: {} [{}] {}: {what}, tolerance {:e}\n",
                c.case, c.code, c.quantity, self.tolerance
            );
        }
        for (what, list) in [
            ("in the baseline only", &self.only_in_baseline),
            ("not in the baseline", &self.only_now),
        ] {
            for k in list.iter().take(10) {
                s += &format!("{what}: {k}\n");
            }
            if list.len() > 10 {
                s += &format!(
                    "{what}: … and {} more (baseline.json lists them)\n",
                    list.len() - 10
                );
            }
        }
        s += &format!(
            "baseline: {} of {} quantities and curves changed\n",
            self.changes.len(),
            self.compared
        );
        s
    }
}

/// The relative change of a check's error, but zero for the same value (NaN included).
pub(crate) fn relative(now: f64, base: f64) -> f64 {
    if now == base || (now.is_nan() && base.is_nan()) {
        return 0.0;
    }
    relative_error(base, now)
}

/// The finished summaries of a report, by (case, code).
fn summaries(r: &VerifyReport) -> Vec<(String, String, &Summary)> {
    let mut out = Vec::new();
    for v in &r.cases {
        if let Some(s) = &v.summary {
            out.push((v.name.clone(), "engine".to_string(), s));
        }
        for c in &v.codes {
            if let (CodeStatus::Finished, Some(s)) = (c.status, &c.summary) {
                out.push((v.name.clone(), c.code.clone(), s));
            }
        }
    }
    out
}

/// Compares the run in `now_dir` (report `now`) with the one in `base_dir`.
pub fn compare(
    now: &VerifyReport,
    now_dir: &Path,
    base: &VerifyReport,
    base_dir: &Path,
    tolerance: f64,
) -> Comparison {
    let mut out = Comparison {
        // Absolute, so that the report finds the baseline's series from any directory.
        baseline_dir: std::fs::canonicalize(base_dir).unwrap_or_else(|_| base_dir.to_path_buf()),
        tolerance,
        ..Default::default()
    };
    let (now_runs, base_runs) = (summaries(now), summaries(base));
    let key = |case: &str, code: &str| format!("{case} [{code}]");
    for (case, code, b) in &base_runs {
        let Some((_, _, n)) = now_runs.iter().find(|(c, k, _)| c == case && k == code) else {
            out.only_in_baseline.push(key(case, code));
            continue;
        };
        let now_values = n.comparable();
        for (q, bv) in b.comparable() {
            let Some((_, nv)) = now_values.iter().find(|(k, _)| *k == q) else {
                continue;
            };
            out.compared += 1;
            let r = relative(*nv, bv);
            if r > tolerance || r.is_nan() {
                out.changes.push(Change {
                    case: case.clone(),
                    code: code.clone(),
                    quantity: q,
                    baseline: bv,
                    now: *nv,
                    relative: r,
                    rms: None,
                });
            }
        }
        let series =
            |dir: &Path| Series::read_csv(&case_dir(dir, case).join(code).join("series.csv"));
        if let (Ok(bs), Ok(ns)) = (series(base_dir), series(now_dir)) {
            for column in bs.columns.iter().filter(|c| *c != "t") {
                let Some((max, rms)) = curve_difference(&bs, &ns, column) else {
                    continue;
                };
                out.compared += 1;
                if max > tolerance || max.is_nan() {
                    out.changes.push(Change {
                        case: case.clone(),
                        code: code.clone(),
                        quantity: format!("curve:{column}"),
                        baseline: 0.0,
                        now: max,
                        relative: max,
                        rms: Some(rms),
                    });
                }
            }
        }
    }
    for (case, code, _) in &now_runs {
        if !base_runs.iter().any(|(c, k, _)| c == case && k == code) {
            out.only_now.push(key(case, code));
        }
    }
    out
}

/// What [`save`] wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Saved {
    pub series: usize,
    pub bytes: u64,
}

/// Every `rows`-th row of a series and its last, so that at most about `rows` remain.
pub fn downsample(s: &Series, rows: usize) -> Series {
    let n = s.rows.len();
    let step = n.div_ceil(rows.max(1)).max(1);
    let mut out = Series {
        columns: s.columns.clone(),
        rows: s.rows.iter().step_by(step).cloned().collect(),
    };
    if n > 0 && !(n - 1).is_multiple_of(step) {
        out.rows.push(s.rows[n - 1].clone());
    }
    out
}

/// A compact baseline of the verify run in `run`, meant to be committed: its `verify.json` and
/// every case's and code's series, downsampled to about `rows` rows (the rows kept are rows of
/// the run, so a comparison with a later full run interpolates nothing). No dumps, logs or plots.
pub fn save(run: &Path, out: &Path, rows: usize) -> Result<Saved, String> {
    let json = run.join("verify.json");
    let text = std::fs::read_to_string(&json).map_err(|e| format!("{}: {e}", json.display()))?;
    let report: VerifyReport =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", json.display()))?;
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let target = out.join("verify.json");
    std::fs::write(&target, &text).map_err(|e| io(&target, e))?;
    let mut saved = Saved {
        series: 0,
        bytes: text.len() as u64,
    };
    for (case, code, _) in summaries(&report) {
        let from = case_dir(run, &case).join(&code).join("series.csv");
        let Ok(series) = Series::read_csv(&from) else {
            continue;
        };
        let dir = case_dir(out, &case).join(&code);
        std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
        let to = dir.join("series.csv");
        downsample(&series, rows)
            .write_csv(&to)
            .map_err(|e| io(&to, e))?;
        saved.series += 1;
        saved.bytes += std::fs::metadata(&to).map_or(0, |m| m.len());
    }
    Ok(saved)
}

#[cfg(test)]
mod tests {
    use super::{downsample, relative};
    use crate::series::Series;

    #[test]
    fn downsampling_keeps_rows_of_the_run_and_the_last() {
        let mut s = Series::new(&["t", "x"]);
        for k in 0..10 {
            s.rows.push(vec![k as f64, 2.0 * k as f64]);
        }
        let d = downsample(&s, 4);
        let t: Vec<f64> = d.rows.iter().map(|r| r[0]).collect();
        assert_eq!(t, vec![0.0, 3.0, 6.0, 9.0]);
        let d = downsample(&s, 3);
        let t: Vec<f64> = d.rows.iter().map(|r| r[0]).collect();
        assert_eq!(t, vec![0.0, 4.0, 8.0, 9.0]);
        assert_eq!(downsample(&s, 100).rows.len(), 10);
    }

    #[test]
    fn relative_change_is_zero_only_for_the_same_value() {
        assert_eq!(relative(1.0, 1.0), 0.0);
        assert_eq!(relative(f64::NAN, f64::NAN), 0.0);
        assert!((relative(1.1, 1.0) - 0.1).abs() < 1e-15);
        assert_eq!(relative(1e-3, 0.0), 1e-3);
        assert!(relative(1.0, f64::NAN).is_nan());
    }
}
