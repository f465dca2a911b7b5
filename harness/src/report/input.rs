//! What a report reads back from a verify run directory: `verify.json`, the series of each case
//! and code, and `bench.json` when the directory has one.

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub use crate::verify::Check;

/// The parts of a summary a report shows.
#[derive(Clone, Debug, Deserialize)]
pub struct Summary {
    pub dt: f64,
    pub steps: u64,
    pub wall_seconds: f64,
}

/// One external code's result.
#[derive(Clone, Debug, Deserialize)]
pub struct CodeResult {
    pub code: String,
    pub status: String,
    pub message: Option<String>,
    #[serde(default)]
    pub checks: Vec<Check>,
    #[serde(default)]
    pub cross: Vec<Check>,
    pub summary: Option<Summary>,
}

/// One case.
#[derive(Clone, Debug, Deserialize)]
pub struct Case {
    pub name: String,
    pub path: PathBuf,
    pub kind: Option<String>,
    pub status: String,
    pub message: Option<String>,
    #[serde(default)]
    pub checks: Vec<Check>,
    pub out_dir: PathBuf,
    pub summary: Option<Summary>,
    #[serde(default)]
    pub codes: Vec<CodeResult>,
}

/// A code's name and version.
#[derive(Clone, Debug, Deserialize)]
pub struct Version {
    pub code: String,
    pub version: String,
}

/// The bench table.
#[derive(Clone, Debug, Deserialize)]
pub struct BenchRow {
    pub code: String,
    pub status: String,
    pub particle_steps_per_second: Option<f64>,
    pub particle_steps_per_cpu_second: Option<f64>,
    pub engine_ratio_wall: Option<f64>,
    pub engine_ratio_cpu: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Bench {
    pub case: String,
    pub results: Vec<BenchRow>,
}

/// A whole run.
#[derive(Clone, Debug, Deserialize)]
pub struct Run {
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    pub cases: Vec<Case>,
    #[serde(default)]
    pub versions: Vec<Version>,
    #[serde(default)]
    pub machine: BTreeMap<String, String>,
    #[serde(skip)]
    pub bench: Option<Bench>,
}

/// Reads a run directory.
pub fn read(dir: &Path) -> Result<Run, String> {
    let path = dir.join("verify.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut run: Run =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    // Case directories are relative to where verify ran; re-anchor them on the run directory.
    for case in &mut run.cases {
        case.out_dir = crate::verify::case_dir(dir, &case.name);
    }
    let bench = dir.join("bench.json");
    if let Ok(text) = std::fs::read_to_string(&bench) {
        run.bench = serde_json::from_str(&text).ok();
    }
    Ok(run)
}

/// The cheapest settings of a case's regression dt sweep (`sweep-dt/sweep.json`), when verify
/// ran one.
#[derive(Clone, Debug, Deserialize)]
pub struct Cheapest {
    pub error: f64,
    pub code: Option<String>,
    pub divisions: Option<f64>,
    pub cpu_seconds: Option<f64>,
}

#[derive(Deserialize)]
struct SweepFile {
    cheapest: Vec<Cheapest>,
}

/// The cheapest settings of a case, from its sweep.
pub fn cheapest(case: &Case) -> Option<Vec<Cheapest>> {
    let text = std::fs::read_to_string(case.out_dir.join("sweep-dt/sweep.json")).ok()?;
    serde_json::from_str::<SweepFile>(&text)
        .ok()
        .map(|f| f.cheapest)
}

/// The series of one code for one case, when it was written.
pub fn series(case: &Case, code: &str) -> Option<crate::series::Series> {
    crate::series::Series::read_csv(&case.out_dir.join(code).join("series.csv")).ok()
}
