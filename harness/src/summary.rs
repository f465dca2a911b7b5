//! `summary.json`: what one code measured in one case.

use crate::case::CaseKind;
use crate::measure::collision::CollisionSummary;
use serde::Serialize;
use std::collections::BTreeMap;

/// The summary of a bulk run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BulkSummary {
    pub final_kinetic_energy: f64,
    pub max_contacts: usize,
    /// |ΔP − J| / J_gross: the change of total momentum against the impulse J of gravity and
    /// walls, relative to the gross impulse ∫(|M·g| + |F_walls|) dt,
    /// integrated with the same trapezoidal weights velocity Verlet applies. Pair forces cancel
    /// in this balance only if they are equal and opposite. Engine only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub momentum_balance: Option<f64>,
    /// The largest gain of kinetic plus gravitational energy, relative to the initial kinetic
    /// energy plus M·|g|·r_max (gravity along z).
    pub energy_gain: f64,
    /// (E_end − E_0)/|E_0| of kinetic + elastic + gravitational energy, per step and per second.
    pub energy_drift_per_step: f64,
    pub energy_drift_per_second: f64,
}

/// The summary of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub case: String,
    pub code: String,
    pub kind: CaseKind,
    pub model: String,
    pub limit_force: bool,
    pub dt: f64,
    pub steps: u64,
    pub particles: usize,
    pub wall_seconds: f64,
    pub cpu_seconds: f64,
    pub particle_steps_per_second: f64,
    pub particle_steps_per_cpu_second: f64,
    pub threads: usize,
    pub neighbor_rebuilds: u64,
    pub contact_steps: u64,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub collision: Option<CollisionSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub bulk: Option<BulkSummary>,
    /// Further named measurements (loop and motion cases).
    #[serde(flatten)]
    pub measured: BTreeMap<String, f64>,
}
