//! Linear spring-dashpot normal force.
//!
//! f_n = k·δ + γ·δ̇
//!
//! - k [N/m]: the normal stiffness.
//! - γ [kg/s]: the normal viscous damping, either given directly or calibrated per pair to a
//!   target restitution e ∈ (0, 1] from the pair's reduced mass m*:
//!   γ = −2·ln e·√(m*·k) / √(π² + ln² e).
//!
//! With η = γ/(2m*), ω0² = k/m* and ω = √(ω0² − η²) the contact lasts t_c = π/ω and the
//! restitution is e = exp(−η·t_c), as long as the contact is taken to end at δ = 0 (attractive
//! forces allowed). With `limit_force` the contact ends at f_n = 0, and the damping that
//! realises e is larger ([`super::calibrate`]; `restitution_rule = "unclamped"` keeps the
//! formula above, LIGGGHTS's convention). Source: Luding, EJECE 12 (2008) 785, §2; MercuryDPM
//! `LinearViscoelasticNormalSpecies`; physics.md §2.2 and §4.1.

use super::calibrate::{self, RestitutionRule};
use super::{NormalForce, NormalParams};
use crate::contact::context::ContactContext;
use crate::contact::param::{self, ParamError};
use crate::contact::real::Real;
use crate::contact::PairProperties;
use serde::Deserialize;

/// `[contact.normal] model = "linear"`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinearParams {
    /// k [N/m].
    pub stiffness: f64,
    /// γ [kg/s] for every pair; give this or `restitution`, not both.
    pub damping: Option<f64>,
    /// A target restitution e ∈ (0, 1]; γ is calibrated per pair from m*.
    pub restitution: Option<f64>,
    /// Clamp the normal force at zero.
    #[serde(default)]
    pub limit_force: bool,
    /// Whether `restitution` is the realised e (default) or the free contact's formula.
    #[serde(default)]
    pub restitution_rule: RestitutionRule,
}

/// How the linear law's dashpot is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearDamping {
    /// No dashpot.
    None,
    /// γ [kg/s] for every pair.
    Absolute(f64),
    /// γ = c·√(m*·k) per pair, with this c: calibrated to the case's restitution (with its
    /// clamp and rule, [`LinearParams::restitution_factor`]).
    Calibrated(f64),
}

impl LinearParams {
    /// c in γ = c·√(m*·k) for the target restitution, with the clamp and the rule
    /// ([`super::calibrate`]); 0 without a target.
    pub fn restitution_factor(&self) -> f64 {
        self.restitution.map_or(0.0, |e| {
            calibrate::linear_factor(e, self.limit_force, self.restitution_rule)
        })
    }

    /// The dashpot as given.
    pub fn damping_kind(&self) -> LinearDamping {
        match (self.damping, self.restitution) {
            (Some(g), _) => LinearDamping::Absolute(g),
            (None, Some(_)) => LinearDamping::Calibrated(self.restitution_factor()),
            (None, None) => LinearDamping::None,
        }
    }
}

impl NormalParams for LinearParams {
    const NAME: &'static str = "linear";
    type Law<S: Real> = LinearSpringDashpot<S>;

    fn validate(&self) -> Result<(), ParamError> {
        param::positive("stiffness", self.stiffness, "stiffness in N/m")?;
        param::restitution("restitution", self.restitution)?;
        match (self.damping, self.restitution) {
            (Some(_), Some(_)) => Err(ParamError::new(
                "damping",
                "expected either `damping` or `restitution`, not both",
            )),
            (Some(g), None) => param::non_negative("damping", g, "damping in kg/s"),
            _ => Ok(()),
        }
    }

    fn limit_force(&self) -> bool {
        self.limit_force
    }

    fn build<S: Real>(
        &self,
        _: &[Option<crate::material::Elastic>],
    ) -> Result<LinearSpringDashpot<S>, String> {
        Ok(match self.damping_kind() {
            LinearDamping::None => LinearSpringDashpot::with_damping(self.stiffness, 0.0),
            LinearDamping::Absolute(g) => LinearSpringDashpot::with_damping(self.stiffness, g),
            LinearDamping::Calibrated(c) => LinearSpringDashpot::with_factor(self.stiffness, c),
        })
    }
}

/// The linear spring-dashpot law, in the floating-point type S.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSpringDashpot<S: Real = f64> {
    /// k [N/m].
    pub stiffness: S,
    /// A damping γ [kg/s] applied to every pair as given.
    pub absolute_damping: S,
    /// c in γ = c·√(m*·k), from a target restitution (0 when none is given).
    pub restitution_factor: S,
}

impl<S: Real> LinearSpringDashpot<S> {
    /// A law with a fixed damping γ [kg/s] for every pair.
    pub fn with_damping(stiffness: f64, damping: f64) -> Self {
        LinearSpringDashpot {
            stiffness: S::of(stiffness),
            absolute_damping: S::of(damping),
            restitution_factor: S::of(0.0),
        }
    }

    /// A law whose damping is calibrated per pair to the restitution e ∈ (0, 1] of a free
    /// contact (one that ends at δ = 0).
    pub fn with_restitution(stiffness: f64, restitution: f64) -> Self {
        Self::with_factor(stiffness, restitution_damping_factor(restitution))
    }

    /// A law with γ = c·√(m*·k) per pair.
    pub fn with_factor(stiffness: f64, factor: f64) -> Self {
        LinearSpringDashpot {
            stiffness: S::of(stiffness),
            absolute_damping: S::of(0.0),
            restitution_factor: S::of(factor),
        }
    }

    /// The damping γ [kg/s] this law applies to a pair of reduced mass m*.
    #[inline(always)]
    pub fn damping(&self, reduced_mass: S) -> S {
        self.absolute_damping + self.restitution_factor * (reduced_mass * self.stiffness).sqrt()
    }
}

/// c(e) = −2·ln e / √(π² + ln² e), so that γ = c·√(m*·k) gives the restitution e.
pub fn restitution_damping_factor(restitution: f64) -> f64 {
    let l = restitution.ln();
    -2.0 * l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

impl<S: Real> NormalForce for LinearSpringDashpot<S> {
    type Real = S;
    type History = ();

    #[inline(always)]
    fn force(
        &self,
        pair: &PairProperties<S>,
        overlap: S,
        approach_speed: S,
        _: &ContactContext<'_>,
        _: &mut (),
    ) -> S {
        self.stiffness * overlap + self.damping(pair.reduced_mass) * approach_speed
    }

    fn swap_bodies(_: &mut ()) {}

    fn stiffness(&self, _: &PairProperties, _: f64) -> f64 {
        self.stiffness.wide()
    }

    /// ½·k·δ².
    fn elastic_energy(&self, _: &PairProperties, overlap: f64) -> f64 {
        0.5 * self.stiffness.wide() * overlap * overlap
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::context::StepContext;

    fn pair(m: f64) -> PairProperties {
        PairProperties {
            reduced_mass: m,
            reduced_radius: 2.5e-4,
            partner_a: 0,
            partner_b: 0,
            frictionless: false,
            wall: false,
        }
    }

    #[test]
    fn restitution_maps_to_the_damping_of_the_reference_decks() {
        // liggghts-lammps.md §4.1: k = 1000 N/m, m* = m/2 of a 1 mm glass bead:
        // e = 0.5 → γ = 9.86015e-3 kg/s, e = 0.9 → γ = 1.53396e-3 kg/s.
        let m = 1.0471975511965976e-6 / 2.0;
        let g05 = LinearSpringDashpot::<f64>::with_restitution(1000.0, 0.5).damping(m);
        let g09 = LinearSpringDashpot::<f64>::with_restitution(1000.0, 0.9).damping(m);
        assert!((g05 / 9.86015e-3 - 1.0).abs() < 1e-6, "{g05}");
        assert!((g09 / 1.53396e-3 - 1.0).abs() < 1e-5, "{g09}");
        assert_eq!(
            LinearSpringDashpot::<f64>::with_restitution(1000.0, 1.0).damping(m),
            0.0
        );
    }

    #[test]
    fn force_is_spring_plus_dashpot() {
        let law = LinearSpringDashpot::<f64>::with_damping(1000.0, 0.01);
        let step = StepContext::at(0.0, 1e-6);
        let ctx = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        assert_eq!(law.force(&pair(1.0), 1.0e-5, 0.0, &ctx, &mut ()), 1.0e-2);
        let f = law.force(&pair(1.0), 1.0e-5, -2.0, &ctx, &mut ());
        assert!((f - (1.0e-2 - 0.02)).abs() < 1e-15);
    }

    #[test]
    fn parameters_are_checked_field_by_field() {
        let ok = LinearParams {
            stiffness: 1000.0,
            damping: None,
            restitution: Some(0.5),
            limit_force: false,
            restitution_rule: crate::contact::normal::calibrate::RestitutionRule::Realised,
        };
        assert!(ok.validate().is_ok());
        assert_eq!(
            ok.damping_kind(),
            LinearDamping::Calibrated(restitution_damping_factor(0.5))
        );
        let both = LinearParams {
            damping: Some(0.1),
            ..ok
        };
        assert_eq!(both.validate().unwrap_err().field, "damping");
        let soft = LinearParams {
            stiffness: 0.0,
            ..ok
        };
        assert_eq!(soft.validate().unwrap_err().field, "stiffness");
        let e = LinearParams {
            restitution: Some(1.5),
            ..ok
        };
        assert_eq!(e.validate().unwrap_err().field, "restitution");
    }
}
