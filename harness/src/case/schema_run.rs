//! How a case runs: `[time]` (Δt, duration, integrator, precision) and `[run]` (the external
//! codes' ranks).

use serde::Deserialize;
use std::num::NonZeroUsize;

/// `[run]`
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// The ranks of LIGGGHTS and LAMMPS (under `mpirun -np`), the threads of YADE (`-j`); one
    /// when absent. `--ranks` on the command line overrides it. The engine's threads are its
    /// own (`--threads`, `RAYON_NUM_THREADS`).
    pub ranks: Option<NonZeroUsize>,
}

/// `[time]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Δt [s].
    pub dt: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// What to do when Δt exceeds the stability limit 2/ω: "error" (default) or "allow", for
    /// cases that probe instability on purpose.
    #[serde(default)]
    pub unstable_dt: UnstableDt,
    /// The time integrator: "velocity_verlet" (default), "symplectic_euler" or "gear".
    #[serde(default)]
    pub integrator: Integrator,
    /// The floating-point type of the contact laws: "f64" (default) or "f32".
    #[serde(default)]
    pub precision: PrecisionSpec,
}

/// The precisions a case can select for its contact laws.
#[derive(
    Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, serde::Serialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum PrecisionSpec {
    #[default]
    F64,
    F32,
}

/// The integrators a case can select.
#[derive(
    Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, serde::Serialize, clap::ValueEnum,
)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum Integrator {
    /// Velocity Verlet, as LIGGGHTS and LAMMPS: second order, the dashpot on v(n+½).
    #[default]
    VelocityVerlet,
    /// Semi-implicit Euler: one pass per step, first order.
    SymplecticEuler,
    /// Gear's fifth-value predictor–corrector.
    Gear,
}

impl Integrator {
    /// The name, as a case file and the command line spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            Integrator::VelocityVerlet => "velocity_verlet",
            Integrator::SymplecticEuler => "symplectic_euler",
            Integrator::Gear => "gear",
        }
    }
}

impl From<PrecisionSpec> for engine::contact::real::Precision {
    fn from(p: PrecisionSpec) -> Self {
        match p {
            PrecisionSpec::F64 => Self::F64,
            PrecisionSpec::F32 => Self::F32,
        }
    }
}

impl From<Integrator> for engine::integrate::IntegratorKind {
    fn from(i: Integrator) -> Self {
        match i {
            Integrator::VelocityVerlet => Self::VelocityVerlet,
            Integrator::SymplecticEuler => Self::SymplecticEuler,
            Integrator::Gear => Self::Gear,
        }
    }
}

/// The policy for a Δt above the stability limit.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum UnstableDt {
    #[default]
    Error,
    Allow,
}
