//! `[sweep]`: the fixed sweep a case runs in `verify`, the parameters a stability sweep can
//! vary, and the quantities a bulk sweep measures of each kind of case ([`macroscopic`]).

use super::CaseKind;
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
    /// coarsest of `divisions`: cost axes, so every value must be that Δt's run's (one thread,
    /// the case's skin) to the bit (the engine's sums are fixed-order).
    #[serde(default)]
    pub threads: Vec<usize>,
    #[serde(default)]
    pub skins: Vec<f64>,
    /// A bulk case's stability map: `parameter` at each of `values`, each run at these
    /// Δt·ω_max (ω_max of each value's stiffest pair); `boundary` is then the first unstable
    /// Δt·ω_max expected at every value, and every run below it must be stable.
    #[serde(default)]
    pub dt_omega: Vec<f64>,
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

/// What a bulk sweep measures of a kind of case: the summary's scalars, and the response curves
/// as (abscissa, column) of the series, compared relative to the reference's largest |value|,
/// or point by point when `relative`.
pub struct Macroscopic {
    pub scalars: &'static [&'static str],
    pub x: &'static str,
    pub curves: &'static [&'static str],
    pub relative: bool,
}

/// The quantities a user reads from each kind of bulk case.
pub fn macroscopic(kind: CaseKind) -> Option<Macroscopic> {
    Some(match kind {
        // φ_peak, the large-strain friction angle, E, ν, ψ, and the q(ε_a), ε_v(ε_a) curves.
        CaseKind::Biaxial => Macroscopic {
            scalars: &[
                "peak_friction_angle",
                "residual_friction_angle",
                "initial_modulus",
                "poisson_ratio",
                "dilatancy_angle",
            ],
            x: "axial_strain",
            curves: &["deviatoric_stress", "volumetric_strain"],
            relative: false,
        },
        CaseKind::Cyclic => Macroscopic {
            scalars: &[
                "unloading_modulus_last",
                "reloading_modulus_last",
                "poisson_ratio_last",
                "loop_area_last",
                "accumulated_volumetric_strain_last",
            ],
            x: "t",
            curves: &["deviatoric_stress", "volumetric_strain"],
            relative: false,
        },
        // Haff's τ and T(t).
        CaseKind::Cooling => Macroscopic {
            scalars: &["cooling_time"],
            x: "t",
            curves: &["temperature"],
            relative: true,
        },
        // The final coordination and cluster fraction, the time N_c halves, and T(t).
        CaseKind::Agglomeration => Macroscopic {
            scalars: &["coordination", "cluster_fraction", "halving_time"],
            x: "t",
            curves: &["temperature"],
            relative: true,
        },
        // Beverloo's W and M(t).
        CaseKind::Silo => Macroscopic {
            scalars: &["flow_rate"],
            x: "t",
            curves: &["discharged_mass"],
            relative: false,
        },
        _ => return None,
    })
}

impl Macroscopic {
    /// The name of a curve's error: `deviatoric_curve_rms` for `deviatoric_stress`.
    pub fn curve_quantity(column: &str) -> String {
        format!("{}_curve_rms", column.split('_').next().unwrap_or(column))
    }

    /// Every quantity a bulk sweep measures, scalars then curves: those a bulk `[sweep]` may
    /// name in `orders` and `limits`.
    pub fn quantities(&self) -> Vec<String> {
        let curves = self.curves.iter().map(|c| Self::curve_quantity(c));
        self.scalars
            .iter()
            .map(|s| s.to_string())
            .chain(curves)
            .collect()
    }
}
