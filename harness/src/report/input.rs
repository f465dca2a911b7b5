//! What a report reads back from a verify run directory: `verify.json`, the series of each case
//! and code, each case's regression sweep, and `bench.json` when the directory has one, all
//! through the types that wrote them ([`crate::outcome`]).

use crate::outcome::{
    case_dir, BenchSuite, BulkMapReport, BulkSweepReport, CaseVerdict, Cheapest, SweepReport,
    VerifyReport,
};
use std::path::Path;

/// A whole run.
#[derive(Clone, Debug)]
pub struct Run {
    pub verify: VerifyReport,
    pub bench: Option<BenchSuite>,
    /// The comparison with the baseline (`verify --baseline`), when the run had one.
    pub baseline: Option<crate::baseline::Comparison>,
}

/// Reads a run directory.
pub fn read(dir: &Path) -> Result<Run, String> {
    let path = dir.join("verify.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut verify: VerifyReport =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    // Case directories are relative to where verify ran; re-anchor them on the run directory.
    for case in &mut verify.cases {
        case.out_dir = case_dir(dir, &case.name);
    }
    let bench = std::fs::read_to_string(dir.join("bench.json"))
        .ok()
        .and_then(|text| BenchSuite::from_json(&text).ok());
    Ok(Run {
        verify,
        bench,
        baseline: crate::baseline::Comparison::read(dir),
    })
}

/// The cheapest settings of a case's regression dt sweep (`sweep-dt/sweep.json`), when verify
/// ran one.
pub fn cheapest(case: &CaseVerdict) -> Option<Vec<Cheapest>> {
    let text = std::fs::read_to_string(case.out_dir.join("sweep-dt/sweep.json")).ok()?;
    serde_json::from_str::<SweepReport>(&text)
        .ok()
        .map(|f| f.cheapest)
}

/// A bulk case's regression sweep (`sweep-bulk/sweep.json`), when verify ran one.
pub fn bulk_sweep(case: &CaseVerdict) -> Option<BulkSweepReport> {
    let text = std::fs::read_to_string(case.out_dir.join("sweep-bulk/sweep.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// A bulk case's regression stability map (`sweep-map/map.json`), when verify ran one.
pub fn bulk_map(case: &CaseVerdict) -> Option<BulkMapReport> {
    let text = std::fs::read_to_string(case.out_dir.join("sweep-map/map.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// Every `*.json` file of a folder, in name order, each read as a `T`: the engine's snapshots.
/// A folder that does not exist holds none.
pub fn json_files<T: serde::de::DeserializeOwned>(
    dir: &Path,
) -> Result<Vec<(std::path::PathBuf, T)>, String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let text =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let value =
                serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((path, value))
        })
        .collect()
}

/// The series of one code for one case, when it was written.
pub fn series(case: &CaseVerdict, code: &str) -> Option<crate::series::Series> {
    crate::series::Series::read_csv(&case.out_dir.join(code).join("series.csv")).ok()
}
