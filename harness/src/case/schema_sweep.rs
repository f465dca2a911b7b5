//! `[sweep]`: the fixed sweep a case runs in `verify`, and the parameters a stability sweep
//! can vary.

use serde::Deserialize;
use std::collections::BTreeMap;

/// `[sweep]`: a fixed dt sweep (`divisions` + expected `orders`; a bulk case's also
/// `reference`, `nudges` and `threads`) or stability sweep (`parameter` + `values` + expected
/// `boundary`), checked by `verify`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// n of Δt = t_c/n, for a dt sweep.
    #[serde(default)]
    pub divisions: Vec<f64>,
    /// The predicted convergence order of each quantity; checked to ±0.2.
    #[serde(default)]
    pub orders: BTreeMap<String, f64>,
    /// The parameter of a stability sweep, its values, and the value the boundary should be at.
    pub parameter: Option<Parameter>,
    #[serde(default)]
    pub values: Vec<f64>,
    pub boundary: Option<f64>,
    /// A bulk case's dt sweep: the n of its reference run (the largest of `divisions` when
    /// absent) and the number of nudged runs that measure its noise floor (1 when absent).
    pub reference: Option<f64>,
    pub nudges: Option<usize>,
    /// A bulk case's largest error allowed of each quantity over its dt runs, beyond its noise
    /// floor: every run's error of q within max(floor of q, limit).
    #[serde(default)]
    pub limits: BTreeMap<String, f64>,
    /// A bulk case's thread counts and Verlet skins (× the largest radius), each run at the
    /// case's own Δt: cost axes, so every value must be the one-thread run's to the bit (the
    /// engine's sums are fixed-order).
    #[serde(default)]
    pub threads: Vec<usize>,
    #[serde(default)]
    pub skins: Vec<f64>,
}

/// The parameters a stability sweep can vary (`[sweep] parameter`, `--parameter`).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum Parameter {
    /// Δt = value/ω of the stiffest contact (velocity Verlet is stable below 2).
    DtOmega,
    /// Every stiffness (linear k, Hertz E, Luding k1, k̂2, kc) × value, Δt fixed.
    Stiffness,
    /// Every velocity × value.
    Speed,
    /// e = value (linear and Hertz).
    Restitution,
    /// μ_s = μ_d = value.
    Friction,
    /// The second particle's radius = the first's / value, same gap.
    SizeRatio,
    /// Luding k1 = value × k̂2.
    K1Ratio,
    /// Luding kc = value × k1.
    Adhesion,
}

impl Parameter {
    /// The name, as a case file and the command line spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            Parameter::DtOmega => "dt_omega",
            Parameter::Stiffness => "stiffness",
            Parameter::Speed => "speed",
            Parameter::Restitution => "restitution",
            Parameter::Friction => "friction",
            Parameter::SizeRatio => "size_ratio",
            Parameter::K1Ratio => "k1_ratio",
            Parameter::Adhesion => "adhesion",
        }
    }
}
