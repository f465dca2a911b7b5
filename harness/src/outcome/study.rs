//! What the studies write: the dt sweep (`sweep.json`) and the stability sweep
//! (`stability.json`).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One run of a dt sweep, for one code.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepRun {
    pub code: String,
    /// n in Δt = t_c/n.
    pub divisions: f64,
    pub dt: f64,
    pub steps: u64,
    pub cpu_seconds: f64,
    pub contact_steps: u64,
    /// Measured values and their errors, by quantity.
    pub values: BTreeMap<String, f64>,
    pub errors: BTreeMap<String, f64>,
}

/// A fitted convergence order.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Order {
    pub code: String,
    pub quantity: String,
    pub order: f64,
    pub points: usize,
}

/// The cheapest run that reaches an error level.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Cheapest {
    /// The largest relative error allowed over every quantity.
    pub error: f64,
    /// The setting: code (and integrator) and n of Δt = t_c/n, or None if no run reaches it.
    pub code: Option<String>,
    pub divisions: Option<f64>,
    pub cpu_seconds: Option<f64>,
}

/// A whole dt sweep, as written to `sweep.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepReport {
    pub case: String,
    /// "closed form" or "finest run".
    pub reference: String,
    pub contact_time: f64,
    pub runs: Vec<SweepRun>,
    pub orders: Vec<Order>,
    /// The cheapest setting (by CPU-seconds) that reaches 1 % and 0.1 % on every quantity.
    pub cheapest: Vec<Cheapest>,
}

/// How one run of a stability sweep ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StabilityClass {
    /// Finished, every check within tolerance.
    Stable,
    /// Finished, some check beyond tolerance.
    Inaccurate,
    /// Non-finite, an overlap beyond the limit, or energy created.
    Unstable,
    Unsupported,
    NotInstalled,
    /// The case could not be built or run for another reason.
    Error,
}

impl StabilityClass {
    pub fn word(self) -> &'static str {
        match self {
            StabilityClass::Stable => "stable",
            StabilityClass::Inaccurate => "inaccurate",
            StabilityClass::Unstable => "unstable",
            StabilityClass::Unsupported => "unsupported",
            StabilityClass::NotInstalled => "not-installed",
            StabilityClass::Error => "error",
        }
    }
}

/// One run of a stability sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityRun {
    pub code: String,
    pub value: f64,
    pub dt: f64,
    pub class: StabilityClass,
    pub message: Option<String>,
}

/// A whole stability sweep, as written to `stability.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityReport {
    pub case: String,
    pub parameter: crate::case::schema::Parameter,
    pub runs: Vec<StabilityRun>,
    /// Per code, the first value at which a stable run is followed by an unstable one.
    pub boundaries: Vec<(String, Option<f64>)>,
}

/// The engine setting of one run of a bulk sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BulkSetting {
    /// n in Δt = t_c/n (t_c of the stiffest pair).
    pub divisions: f64,
    pub integrator: crate::case::schema::Integrator,
    pub precision: crate::case::schema::PrecisionSpec,
    /// The Verlet skin as a multiple of the largest radius.
    pub skin: f64,
    pub threads: usize,
}

/// One run of a bulk sweep, for one code, with its errors against that code's reference.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BulkRun {
    pub code: String,
    /// The run's folder under the sweep's.
    pub label: String,
    /// "reference", "floor", "dt", "case", "integrator", "precision", "skin" or "threads".
    pub axis: String,
    pub setting: BulkSetting,
    /// The particle a floor run moved by 1e-12 m.
    pub nudged: Option<usize>,
    pub dt: f64,
    pub steps: u64,
    pub cpu_seconds: f64,
    pub wall_seconds: f64,
    pub values: BTreeMap<String, f64>,
    pub errors: BTreeMap<String, f64>,
    /// Every error at most its quantity's floor.
    pub within_floor: bool,
    /// No other run of the code is both cheaper and more accurate (largest error).
    pub pareto: bool,
}

/// The cheapest run of a code whose every error is within max(floor, level).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BulkCheapest {
    pub code: String,
    /// 0 for the floor alone, else 0.01 or 0.05.
    pub level: f64,
    pub label: Option<String>,
    pub cpu_seconds: Option<f64>,
}

/// A whole bulk sweep, as written to `sweep.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BulkSweepReport {
    pub case: String,
    /// π/ω of the stiffest pair [s].
    pub contact_time: f64,
    /// The quantities whose errors count, scalars then curves.
    pub quantities: Vec<String>,
    /// Per code, each quantity's noise floor: the largest error of the nudged runs.
    pub floors: BTreeMap<String, BTreeMap<String, f64>>,
    pub runs: Vec<BulkRun>,
    pub cheapest: Vec<BulkCheapest>,
}

/// One run of a bulk stability map: one code at one value of the parameter and one Δt·ω_max.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MapRun {
    pub code: String,
    pub value: f64,
    /// Δt·ω_max, ω_max of the stiffest pair of this value's scene.
    pub dt_omega: f64,
    pub dt: f64,
    /// The particle a floor run moved by 1e-12 m.
    pub nudged: Option<usize>,
    pub class: StabilityClass,
    /// Each macroscopic quantity's error against the value's finest run in the same code.
    pub errors: BTreeMap<String, f64>,
    /// The largest overlap over the smaller radius of its pair (engine only).
    pub largest_overlap: Option<f64>,
    pub cpu_seconds: f64,
    pub message: Option<String>,
}

/// Where one code's runs of one value stop being accurate and stop being stable.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MapBoundary {
    pub code: String,
    pub value: f64,
    /// The largest Δt·ω_max up to which every run is stable and accurate.
    pub accurate_up_to: Option<f64>,
    /// The largest Δt·ω_max up to which no run is unstable.
    pub stable_up_to: Option<f64>,
    /// The first unstable Δt·ω_max.
    pub unstable_from: Option<f64>,
    /// Each quantity's noise floor at this value.
    pub floor: BTreeMap<String, f64>,
}

/// A bulk stability map, as written to `map.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BulkMapReport {
    pub case: String,
    pub parameter: crate::case::schema::Parameter,
    /// A run is accurate when every error is within max(floor, limit).
    pub limit: f64,
    pub dt_omega: Vec<f64>,
    pub runs: Vec<MapRun>,
    pub boundaries: Vec<MapBoundary>,
}
