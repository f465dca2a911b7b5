//! Hertz normal force, elastic or with restitution-calibrated damping.
//!
//! f_n = (4/3)·E*·√(R*·δ)·δ + γ·δ̇
//!
//! - E* from the two partners' Young's moduli and Poisson ratios,
//!   1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 (a rigid wall adds nothing); R* = R1·R2/(R1 + R2).
//! - Elastic: γ = 0. Damped to a target restitution e (LIGGGHTS `model hertz`):
//!   γ = −2·√(5/6)·β·√(S_n·m*), with β = ln e / √(ln² e + π²) and S_n = 2·E*·√(R*·δ).
//!
//! The damping grows as δ^{1/4}, so the restitution does not depend on the impact speed; it is
//! the target e for a free contact. With `limit_force` the contact ends at f_n = 0 and the
//! factor that realises e is found numerically ([`super::calibrate`]: 0.46607 for e = 0.5,
//! where LIGGGHTS's formula realises 0.5503; `restitution_rule = "unclamped"` keeps it). Sources: Johnson, Contact Mechanics (1985) §4 for the
//! elastic law; LIGGGHTS `normal_model_hertz.h` and Tsuji et al. (1992) for the damping;
//! physics.md §1 and §4.3–4.4, liggghts-lammps.md §4.2.

use super::calibrate::{self, RestitutionRule};
use super::{NormalForce, NormalParams};
use crate::contact::context::ContactContext;
use crate::contact::param::{self, ParamError};
use crate::contact::real::Real;
use crate::contact::PairProperties;
use crate::dimension::Dimension;
use crate::material::{Elastic, ModulusTable};
use serde::Deserialize;

/// `[contact.normal] model = "hertz"`; E and ν come from the materials.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HertzParams {
    /// A target restitution e ∈ (0, 1]; elastic without one.
    pub restitution: Option<f64>,
    /// Clamp the normal force at zero.
    #[serde(default)]
    pub limit_force: bool,
    /// Whether `restitution` is the realised e (default) or LIGGGHTS's formula.
    #[serde(default)]
    pub restitution_rule: RestitutionRule,
}

impl HertzParams {
    /// c in γ = c·√(m*·S_n) for the target restitution, with the clamp and the rule
    /// ([`super::calibrate`]); 0 for the elastic law.
    pub fn damping_factor(&self) -> f64 {
        match self.restitution {
            Some(e) if e < 1.0 => {
                calibrate::hertz_damping_factor(e, self.limit_force, self.restitution_rule)
            }
            _ => 0.0,
        }
    }

    /// The restitution to give a code that applies LIGGGHTS's formula (LIGGGHTS, LAMMPS through
    /// its Tsuji translation) for this law's damping: the case's own, unless the clamp calls for
    /// a calibrated factor.
    pub fn liggghts_restitution(&self) -> Option<f64> {
        match self.restitution {
            Some(e)
                if e < 1.0
                    && self.limit_force
                    && self.restitution_rule == RestitutionRule::Realised =>
            {
                Some(calibrate::liggghts_restitution_of_factor(
                    self.damping_factor(),
                ))
            }
            other => other,
        }
    }
}

impl NormalParams for HertzParams {
    const NAME: &'static str = "hertz";
    type Law<S: Real> = Hertz<S>;

    fn validate(&self) -> Result<(), ParamError> {
        param::restitution("restitution", self.restitution)
    }

    fn limit_force(&self) -> bool {
        self.limit_force
    }

    fn needs_moduli(&self) -> bool {
        true
    }

    fn check_dimension(&self, dimension: Dimension) -> Result<(), String> {
        match dimension {
            Dimension::Three => Ok(()),
            Dimension::Two => {
                Err("the Hertz law is for spheres; in 2D use `linear` or `luding`".into())
            }
        }
    }

    fn build<S: Real>(&self, elastic: &[Option<Elastic>]) -> Result<Hertz<S>, String> {
        let known = crate::material::per_partner(elastic, "the Hertz law", Elastic::compliance)?;
        let moduli = ModulusTable::from_compliances(&known);
        Ok(Hertz {
            moduli,
            damping_factor: S::of(self.damping_factor()),
        })
    }
}

/// The Hertz law, in the floating-point type S.
#[derive(Clone, Debug)]
pub struct Hertz<S: Real = f64> {
    /// E* for each pair of partners (materials, then walls).
    pub moduli: ModulusTable,
    /// c in γ = c·√(S_n·m*): −2·√(5/6)·β(e), or 0 for the elastic law.
    pub damping_factor: S,
}

impl<S: Real> Hertz<S> {
    /// The elastic Hertz law.
    pub fn elastic(moduli: ModulusTable) -> Self {
        Hertz {
            moduli,
            damping_factor: S::of(0.0),
        }
    }

    /// The Hertz law damped to the restitution e ∈ (0, 1] of a free contact (LIGGGHTS's factor).
    pub fn with_restitution(moduli: ModulusTable, restitution: f64) -> Self {
        Hertz {
            moduli,
            damping_factor: S::of(calibrate::hertz_liggghts_factor(restitution)),
        }
    }
}

impl<S: Real> NormalForce for Hertz<S> {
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
        let e_star = S::of(self.moduli.get(pair.partner_a, pair.partner_b));
        let root = (pair.reduced_radius * overlap).sqrt();
        let elastic = S::of(4.0 / 3.0) * e_star * root * overlap;
        let tangent_stiffness = S::of(2.0) * e_star * root;
        let damping = self.damping_factor * (tangent_stiffness * pair.reduced_mass).sqrt();
        elastic + damping * approach_speed
    }

    fn swap_bodies(_: &mut ()) {}

    /// (8/15)·E*·√R*·δ^{5/2} = (2/5)·f_el·δ.
    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64 {
        let e_star = self.moduli.get(pair.partner_a, pair.partner_b);
        8.0 / 15.0 * e_star * pair.reduced_radius.sqrt() * overlap * overlap * overlap.sqrt()
    }

    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64 {
        2.0 * self.moduli.get(pair.partner_a, pair.partner_b)
            * (pair.reduced_radius * overlap).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_force_and_tangent_stiffness() {
        let moduli = ModulusTable::from_compliances(&[0.91 / 5.0e7, 0.91 / 5.0e7]);
        let law = Hertz::<f64>::elastic(moduli);
        let pair = PairProperties {
            reduced_mass: 5.2e-7,
            reduced_radius: 2.5e-4,
            partner_a: 0,
            partner_b: 1,
            frictionless: false,
            wall: false,
        };
        let d: f64 = 1.0e-5;
        let e_star = 5.0e7 / 1.82;
        let expect = 4.0 / 3.0 * e_star * (2.5e-4f64).sqrt() * d.powf(1.5);
        let step = crate::contact::context::StepContext::at(0.0, 1e-7);
        let ctx = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        assert!((law.force(&pair, d, 3.0, &ctx, &mut ()) / expect - 1.0).abs() < 1e-12);
        // dF/dδ = (3/2)·F/δ for F ∝ δ^{3/2}.
        assert!((law.stiffness(&pair, d) / (1.5 * expect / d) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn damping_factor_matches_the_liggghts_form() {
        let law = Hertz::<f64>::with_restitution(ModulusTable::from_compliances(&[1.0]), 0.5);
        let l = 0.5f64.ln();
        let beta = l / (l * l + std::f64::consts::PI.powi(2)).sqrt();
        assert!((law.damping_factor + 2.0 * (5.0f64 / 6.0).sqrt() * beta).abs() < 1e-15);
        assert!(law.damping_factor > 0.0);
        let el = Hertz::<f64>::with_restitution(ModulusTable::from_compliances(&[1.0]), 1.0);
        assert_eq!(el.damping_factor, 0.0);
    }

    #[test]
    fn the_law_needs_every_partners_modulus_and_three_dimensions() {
        let p = HertzParams {
            restitution: None,
            limit_force: false,
            restitution_rule: crate::contact::normal::calibrate::RestitutionRule::Realised,
        };
        let glass = Elastic {
            youngs_modulus: 5.0e7,
            poisson_ratio: 0.3,
        };
        assert!(p.build::<f64>(&[Some(glass), Some(Elastic::RIGID)]).is_ok());
        let e = p.build::<f64>(&[Some(glass), None]).err().unwrap();
        assert!(e.contains("partner 1"), "{e}");
        assert!(p.check_dimension(Dimension::Two).is_err());
        assert!(p.check_dimension(Dimension::Three).is_ok());
    }
}
