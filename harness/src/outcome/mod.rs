//! What runs produce: checks, statuses, verdicts, summaries, study and bench reports, and where
//! they are written. Every type here is written to JSON by the run that makes it and read back
//! by the report, through the same struct.
//!
//! This module is a leaf: it knows the case kinds and nothing of how a case is run, compared or
//! reported.
//!
//! - [`summary`]: what one code measured in one case (`summary.json`).
//! - [`study`]: dt sweeps and stability sweeps (`sweep.json`, `stability.json`).
//! - [`bench`]: what `dembench bench` writes (`bench.json`).

pub mod bench;
pub mod study;
pub mod summary;

pub use bench::{BenchReport, BenchResult, BenchSuite};
pub use study::{
    BulkCheapest, BulkMapReport, BulkRun, BulkSetting, BulkSweepReport, Cheapest, MapBoundary,
    MapRun, Order, StabilityClass, StabilityReport, StabilityRun, SweepReport, SweepRun,
};
pub use summary::{BulkSummary, CollisionSummary, Phases, Summary};

use crate::case::CaseKind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One measured quantity against its reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    pub quantity: String,
    #[serde(deserialize_with = "nan::or_null")]
    pub reference: f64,
    #[serde(deserialize_with = "nan::or_null")]
    pub measured: f64,
    /// |measured − reference| / |reference|, or the absolute difference for a zero reference.
    #[serde(deserialize_with = "nan::or_null")]
    pub error: f64,
    pub tolerance: f64,
    pub pass: bool,
    pub source: String,
}

/// |measured − reference|/|reference|, or |measured| for a zero reference.
pub fn relative_error(reference: f64, measured: f64) -> f64 {
    if reference == 0.0 {
        measured.abs()
    } else {
        (measured - reference).abs() / reference.abs()
    }
}

impl Check {
    /// The check of `measured` against `reference` to a relative `tolerance` (absolute for a
    /// zero reference).
    pub fn new(
        quantity: &str,
        reference: f64,
        measured: f64,
        tolerance: f64,
        source: &str,
    ) -> Self {
        let error = relative_error(reference, measured);
        Self::with_error(quantity, (reference, measured, error), tolerance, source)
    }

    /// The check of `measured` against `reference` to an absolute `tolerance`.
    pub fn absolute(
        quantity: &str,
        reference: f64,
        measured: f64,
        tolerance: f64,
        source: &str,
    ) -> Self {
        let error = (measured - reference).abs();
        Self::with_error(quantity, (reference, measured, error), tolerance, source)
    }

    /// (reference, measured, error) against the tolerance.
    fn with_error(quantity: &str, values: (f64, f64, f64), tolerance: f64, source: &str) -> Self {
        let (reference, measured, error) = values;
        Check {
            quantity: quantity.into(),
            reference,
            measured,
            error,
            tolerance,
            pass: error <= tolerance,
            source: source.into(),
        }
    }
}

/// The verdict of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CaseStatus {
    Pass,
    Fail,
    Error,
}

impl CaseStatus {
    pub fn word(self) -> &'static str {
        match self {
            CaseStatus::Pass => "pass",
            CaseStatus::Fail => "fail",
            CaseStatus::Error => "error",
        }
    }
}

/// What became of one code's run of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CodeStatus {
    Finished,
    Failed,
    Unsupported,
    NotInstalled,
}

impl CodeStatus {
    pub fn word(self) -> &'static str {
        match self {
            CodeStatus::Finished => "finished",
            CodeStatus::Failed => "failed",
            CodeStatus::Unsupported => "unsupported",
            CodeStatus::NotInstalled => "not-installed",
        }
    }
}

/// Why a run failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Failure {
    /// The run went unstable (the engine's diagnostic, or an external code's non-finite state).
    Unstable,
    /// The code exited with an error.
    Crashed,
    /// The code ran past its time limit.
    TimedOut,
    /// The output could not be read back or measured.
    Unreadable,
    /// Inputs or outputs could not be written.
    Io,
    /// Stopped by SIGINT or SIGTERM before the end.
    Interrupted,
}

/// One code's result for one case.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CodeResult {
    pub code: String,
    pub status: CodeStatus,
    #[serde(default)]
    pub failure: Option<Failure>,
    pub message: Option<String>,
    pub log: Option<PathBuf>,
    /// Against the closed form.
    #[serde(default)]
    pub checks: Vec<Check>,
    /// Against the engine.
    #[serde(default)]
    pub cross: Vec<Check>,
    pub summary: Option<Summary>,
}

impl CodeResult {
    /// Whether this result fails the case: a failed run, a failed check, or (in CI) a missing
    /// code.
    pub fn fails(&self, ci: bool) -> bool {
        match self.status {
            CodeStatus::Failed => true,
            CodeStatus::NotInstalled => ci,
            CodeStatus::Finished => self.checks.iter().chain(&self.cross).any(|c| !c.pass),
            CodeStatus::Unsupported => false,
        }
    }
}

/// The verdict of one case: the engine's checks, and each external code's result.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseVerdict {
    pub name: String,
    pub path: PathBuf,
    pub kind: Option<CaseKind>,
    pub status: CaseStatus,
    #[serde(default)]
    pub failure: Option<Failure>,
    pub message: Option<String>,
    #[serde(default)]
    pub checks: Vec<Check>,
    pub out_dir: PathBuf,
    pub summary: Option<Summary>,
    /// The external codes' results.
    #[serde(default)]
    pub codes: Vec<CodeResult>,
}

impl CaseVerdict {
    /// The verdict of a case that could not run.
    pub fn error(name: &str, path: &Path, out_dir: &Path, message: String) -> Self {
        CaseVerdict {
            name: name.into(),
            path: path.to_path_buf(),
            kind: None,
            status: CaseStatus::Error,
            failure: None,
            message: Some(message),
            checks: Vec::new(),
            out_dir: out_dir.to_path_buf(),
            summary: None,
            codes: Vec::new(),
        }
    }
}

/// A code and its detected version.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Version {
    pub code: String,
    pub version: String,
}

/// A whole verify run, as written to `verify.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct VerifyReport {
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    pub cases: Vec<CaseVerdict>,
    /// The engine and every code asked for, with their versions.
    #[serde(default)]
    pub versions: Vec<Version>,
    /// The machine the run ran on.
    #[serde(default)]
    pub machine: BTreeMap<String, String>,
    /// Set when a signal stopped the run: what stopped it and how many cases were left
    /// unrun; `cases` holds the ones that ran (the last possibly cut short).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interrupted: Option<String>,
}

impl VerifyReport {
    pub fn new(
        cases: Vec<CaseVerdict>,
        versions: Vec<Version>,
        machine: BTreeMap<String, String>,
    ) -> Self {
        let count = |s: CaseStatus| cases.iter().filter(|c| c.status == s).count();
        VerifyReport {
            passed: count(CaseStatus::Pass),
            failed: count(CaseStatus::Fail),
            errors: count(CaseStatus::Error),
            cases,
            versions,
            machine,
            interrupted: None,
        }
    }

    pub fn ok(&self) -> bool {
        self.failed == 0 && self.errors == 0
    }
}

/// Whether this process runs in CI (`CI=true`), where a missing external code is a failure.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Where a case's outputs go under a run directory: its name as a relative path.
pub fn case_dir(out: &Path, name: &str) -> PathBuf {
    let safe: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_./".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    out.join(safe.trim_matches('/').replace("..", "_"))
}

/// JSON has no NaN: serde_json writes it as `null`; these read `null` back as NaN.
pub mod nan {
    use serde::{Deserialize, Deserializer};
    use std::collections::BTreeMap;

    /// NaN, for a field older summaries do not have.
    pub fn missing() -> f64 {
        f64::NAN
    }

    pub fn or_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    pub fn map_or_null<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<String, f64>, D::Error> {
        let m = BTreeMap::<String, Option<f64>>::deserialize(d)?;
        Ok(m.into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A verdict written to JSON reads back as the same verdict, NaN included.
    #[test]
    fn a_verdict_round_trips_through_json() {
        let mut v = CaseVerdict::error("c", Path::new("c.toml"), Path::new("out"), "x".into());
        v.status = CaseStatus::Fail;
        v.checks.push(Check::new("q", 1.0, f64::NAN, 1e-3, "src"));
        v.codes.push(CodeResult {
            code: "lammps".into(),
            status: CodeStatus::NotInstalled,
            failure: Some(Failure::TimedOut),
            message: None,
            log: None,
            checks: Vec::new(),
            cross: Vec::new(),
            summary: None,
        });
        let text = serde_json::to_string(&v).unwrap();
        assert!(
            text.contains("\"not-installed\"") && text.contains("\"timed-out\""),
            "{text}"
        );
        let back: CaseVerdict = serde_json::from_str(&text).unwrap();
        assert_eq!(back.status, CaseStatus::Fail);
        assert!(back.checks[0].measured.is_nan() && !back.checks[0].pass);
        assert_eq!(back.codes[0].status, CodeStatus::NotInstalled);
    }
}
