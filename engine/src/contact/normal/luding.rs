//! Luding's adhesive elasto-plastic hysteretic normal force.
//!
//! f_n = f_hys + γ0·δ̇, with three branches (Luding, Granular Matter 10 (2008) 235, eq. 6):
//!
//! | branch | f_hys | when |
//! |---|---|---|
//! | virgin loading | k1·δ | k2·(δ − δ0) ≥ k1·δ |
//! | un-/re-loading | k2·(δ − δ0) | k1·δ > k2·(δ − δ0) > −kc·δ |
//! | tension (adhesive) | −kc·δ | k2·(δ − δ0) ≤ −kc·δ |
//!
//! - δ_max is the largest overlap of the contact; the force-free overlap is δ0 = (1 − k1/k2)·δ_max.
//! - The un/re-loading stiffness grows with δ_max (eq. 8):
//!   k2(δ_max) = k1 + (k̂2 − k1)·δ_max/δ*_max, capped at k̂2 = `k2_max`, with the plastic-flow
//!   limit δ*_max = k̂2/(k̂2 − k1)·φ_f·a12 (eq. 7) and a12 = 2·R* = 2·a1·a2/(a1 + a2) (2r against
//!   a wall), as in Yade's `LudingPM` and MercuryDPM. With `constant_k2`, k2 = k̂2 always.
//! - δ_max is capped at δ*_max (Luding 2008; Yade's `LudingPM`, MercuryDPM): beyond it the
//!   force follows the reversible limit branch k̂2·(δ − δ0) with δ0 = (1 − k1/k̂2)·δ*_max =
//!   φ_f·a12, which meets the loading line k1·δ at δ*_max. A collision loaded past δ*_max loses
//!   only the energy of its loading up to δ*_max: e² = 1 − (1 − k1/k̂2)/χ² with χ = V/(ω1·δ*_max)
//!   (kc = 0, no viscosity). With `constant_k2` there is no plastic-flow limit and δ_max grows
//!   with the overlap.
//! - On the tensile branch δ_max is reset to (k2 + kc)/(k2 − k1)·δ, so that the branches meet
//!   where the contact now is (Singh, Magnanimo & Luding 2013, eq. 9; MercuryDPM does the same).
//! - The normal load of the Coulomb limits is measured from the adhesive branch, f_n + kc·δ
//!   (WooDEM's Luding law, physics.md §2.3): an adhesive contact resists sliding even at zero
//!   net normal force.
//!
//! - With `wall_contacts = "elastic"` a particle–wall contact is elastic, f = k̂2·δ + γ0·δ̇,
//!   with neither plasticity nor adhesion: YADE's Luding law against a wall ([`WallContacts`]).
//!
//! Requires k1 < k̂2. physics.md §2.1.

use super::{NormalForce, NormalParams};
use crate::contact::context::ContactContext;
use crate::contact::param::{self, ParamError};
use crate::contact::real::Real;
use crate::contact::PairProperties;
use serde::Deserialize;

/// `[contact.normal] model = "luding"`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LudingParams {
    /// k1 [N/m], loading.
    pub k1: f64,
    /// k̂2 [N/m], the largest un/re-loading stiffness; above k1.
    pub k2_max: f64,
    /// kc [N/m], adhesion.
    #[serde(default)]
    pub kc: f64,
    /// φ_f [-], the plastic-flow overlap fraction, in (0, 1].
    pub phi_f: f64,
    /// γ0 [kg/s], normal viscous damping.
    #[serde(default)]
    pub damping: f64,
    /// Keep k2 = k̂2 instead of growing it with δ_max.
    #[serde(default)]
    pub constant_k2: bool,
    /// Clamp the normal force at zero.
    #[serde(default)]
    pub limit_force: bool,
    /// How contacts with walls behave: by this law (default), or elastic.
    #[serde(default)]
    pub wall_contacts: WallContacts,
}

/// `wall_contacts`: what a particle–wall contact of Luding's law does.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallContacts {
    /// The law itself, with a12 = 2R*.
    #[default]
    Luding,
    /// Elastic: f = k̂2·δ + γ0·δ̇, no plasticity and no adhesion. This is what YADE's
    /// `Law2_ScGeom_LudingPhys_Basic` does against a wall: its `Ip2` takes the radii from the
    /// bodies' `Sphere` shapes, so a wall gets a12 = 0, δ*_max = δ0,max = 0, and the contact
    /// sits on the limit branch k̂2·(δ − 0) from its first touch.
    Elastic,
}

impl NormalParams for LudingParams {
    const NAME: &'static str = "luding";
    type Law<S: Real> = LudingHysteretic<S>;

    fn validate(&self) -> Result<(), ParamError> {
        let (k1, k2_max) = (self.k1, self.k2_max);
        param::positive("k1", k1, "stiffness in N/m")?;
        if !(k2_max > k1) || !k2_max.is_finite() {
            return Err(ParamError::new(
                "k2_max",
                format!("expected a stiffness above k1 = {k1} N/m, got {k2_max}"),
            ));
        }
        param::non_negative("kc", self.kc, "stiffness in N/m")?;
        if !(self.phi_f > 0.0 && self.phi_f <= 1.0) {
            return Err(ParamError::new(
                "phi_f",
                format!(
                    "expected a plastic-flow fraction in (0, 1], got {}",
                    self.phi_f
                ),
            ));
        }
        param::non_negative("damping", self.damping, "damping in kg/s")
    }

    fn limit_force(&self) -> bool {
        self.limit_force
    }

    fn build<S: Real>(
        &self,
        _: &[Option<crate::material::Elastic>],
    ) -> Result<LudingHysteretic<S>, String> {
        Ok(LudingHysteretic::new(self))
    }
}

/// The adhesive elasto-plastic law, in the floating-point type S.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LudingHysteretic<S: Real = f64> {
    /// k1 [N/m], loading.
    pub k1: S,
    /// k̂2 [N/m], the largest un/re-loading stiffness.
    pub k2_max: S,
    /// kc [N/m], adhesion.
    pub kc: S,
    /// γ0 [kg/s], normal viscous damping.
    pub damping: S,
    /// k̂2/(k̂2 − k1)·φ_f, so that δ*_max = this·a12; zero keeps k2 = k̂2.
    plastic_limit_factor: S,
    /// Wall contacts are elastic ([`WallContacts::Elastic`]).
    elastic_walls: bool,
}

/// The state of one Luding contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
// Real is serialisable: no further bound.
#[serde(bound = "")]
pub struct LudingHistory<S: Real = f64> {
    /// δ_max [m].
    pub max_overlap: S,
}

impl<S: Real> LudingHysteretic<S> {
    /// A law with k2 growing with δ_max (φ_f > 0), or constant k2 = k̂2 when `constant_k2`;
    /// the parameters are taken as valid ([`LudingParams::validate`]).
    pub fn new(p: &LudingParams) -> Self {
        LudingHysteretic {
            k1: S::of(p.k1),
            k2_max: S::of(p.k2_max),
            kc: S::of(p.kc),
            damping: S::of(p.damping),
            plastic_limit_factor: S::of(if p.constant_k2 {
                0.0
            } else {
                p.k2_max / (p.k2_max - p.k1) * p.phi_f
            }),
            elastic_walls: p.wall_contacts == WallContacts::Elastic,
        }
    }

    /// The law with stiffnesses k1 < k̂2 and kc in S (the sintering law's current ones), φ_f and
    /// γ0 as given.
    #[inline(always)]
    pub fn with_stiffness(
        k1: S,
        k2_max: S,
        kc: S,
        phi_f: S,
        damping: S,
        constant_k2: bool,
    ) -> Self {
        LudingHysteretic {
            k1,
            k2_max,
            kc,
            damping,
            plastic_limit_factor: if constant_k2 {
                S::of(0.0)
            } else {
                k2_max / (k2_max - k1) * phi_f
            },
            elastic_walls: false,
        }
    }

    /// δ*_max for a contact with a12 = 2R*; zero with `constant_k2` (no limit).
    #[inline(always)]
    pub fn plastic_limit(&self, a12: S) -> S {
        self.plastic_limit_factor * a12
    }

    /// k2(δ_max) for a contact with a12 = 2R*.
    #[inline(always)]
    pub fn unloading_stiffness(&self, max_overlap: S, a12: S) -> S {
        self.stiffness_below(max_overlap, self.plastic_limit(a12))
    }

    /// k2(δ_max) for a contact whose plastic-flow limit is `limit` = δ*_max.
    #[inline(always)]
    fn stiffness_below(&self, max_overlap: S, limit: S) -> S {
        if max_overlap >= limit {
            self.k2_max
        } else {
            self.k1 + (self.k2_max - self.k1) * max_overlap / limit
        }
    }
}

impl<S: Real> NormalForce for LudingHysteretic<S> {
    type Real = S;
    type History = LudingHistory<S>;

    #[inline(always)]
    fn force(
        &self,
        pair: &PairProperties<S>,
        overlap: S,
        approach_speed: S,
        _: &ContactContext<'_>,
        h: &mut LudingHistory<S>,
    ) -> S {
        if self.elastic_walls && pair.wall {
            return self.k2_max * overlap + self.damping * approach_speed;
        }
        let a12 = S::of(2.0) * pair.reduced_radius;
        let limit = self.plastic_limit(a12);
        let limited = limit > S::of(0.0);
        if overlap > h.max_overlap {
            h.max_overlap = if limited && overlap > limit {
                limit
            } else {
                overlap
            };
        }
        let k2 = self.stiffness_below(h.max_overlap, limit);
        let delta0 = (S::of(1.0) - self.k1 / k2) * h.max_overlap;
        let mut f = k2 * (overlap - delta0);
        let loading = self.k1 * overlap;
        let tension = -self.kc * overlap;
        if limited && overlap >= limit {
            // The limit branch k̂2·(δ − φ_f·a12), above the loading line.
        } else if f >= loading {
            f = loading;
        } else if f <= tension {
            f = tension;
            h.max_overlap = (k2 + self.kc) / (k2 - self.k1) * overlap;
        }
        f + self.damping * approach_speed
    }

    /// δ_max is a scalar: the same seen from either body.
    fn swap_bodies(_: &mut LudingHistory<S>) {}

    #[inline(always)]
    fn friction_base(&self, normal_force: S, overlap: S, _: &LudingHistory<S>) -> S {
        normal_force + self.kc * overlap
    }

    fn stiffness(&self, _: &PairProperties, _: f64) -> f64 {
        self.k2_max.wide().max(self.k1.wide()).max(self.kc.wide())
    }

    /// ½·k1·δ², the loading branch (the energy recoverable on unloading is less).
    fn elastic_energy(&self, _: &PairProperties, overlap: f64) -> f64 {
        0.5 * self.k1.wide() * overlap * overlap
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair() -> PairProperties {
        PairProperties {
            reduced_mass: 1.0,
            reduced_radius: 0.5,
            partner_a: 0,
            partner_b: 0,
            frictionless: false,
            wall: false,
        }
    }

    fn params(k1: f64, k2_max: f64, kc: f64, phi_f: f64, constant_k2: bool) -> LudingParams {
        LudingParams {
            k1,
            k2_max,
            kc,
            phi_f,
            damping: 0.0,
            constant_k2,
            limit_force: false,
            wall_contacts: Default::default(),
        }
    }

    /// Load to 1, unload into tension, reload beyond: the textbook loop with constant k2.
    #[test]
    fn branches_with_constant_k2() {
        let law = LudingHysteretic::<f64>::new(&params(1.0, 2.0, 0.5, 0.05, true));
        let mut h = LudingHistory::default();
        let step = crate::contact::context::StepContext::at(0.0, 1e-6);
        let ctx = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        let f = |d: f64, h: &mut LudingHistory| law.force(&pair(), d, 0.0, &ctx, h);
        assert_eq!(f(0.5, &mut h), 0.5);
        assert_eq!(f(1.0, &mut h), 1.0);
        // Unloading on k2 = 2 from δ0 = 0.5.
        assert_eq!(f(0.75, &mut h), 0.5);
        assert_eq!(f(0.5, &mut h), 0.0);
        // k2(δ − δ0) = −kc·δ at δ_min = (k2 − k1)/(k2 + kc)·δ_max = 0.4.
        assert!((f(0.4, &mut h) + 0.2).abs() < 1e-15);
        // Below δ_min: the tensile branch −kc·δ, and δ_max follows.
        assert!((f(0.2, &mut h) + 0.1).abs() < 1e-15);
        assert!((h.max_overlap - 2.5 / 1.0 * 0.2).abs() < 1e-15);
        // Reload on k2 from the new δ0 = 0.25, up to the loading line, then along it.
        assert!((f(0.4, &mut h) - 0.3).abs() < 1e-15);
        assert!((f(1.2, &mut h) - 1.2).abs() < 1e-15);
        assert_eq!(h.max_overlap, 1.2);
    }

    #[test]
    fn k2_grows_with_the_largest_overlap_up_to_k2_max() {
        let law = LudingHysteretic::<f64>::new(&params(1.0, 3.0, 0.0, 0.1, false));
        let a12 = 1.0;
        // δ*_max = 3/2 · 0.1 · 1 = 0.15.
        assert_eq!(law.unloading_stiffness(0.0, a12), 1.0);
        assert!((law.unloading_stiffness(0.075, a12) - 2.0).abs() < 1e-15);
        assert!((law.unloading_stiffness(0.15, a12) - 3.0).abs() < 1e-15);
        assert_eq!(law.unloading_stiffness(1.0, a12), 3.0);
    }

    /// Past δ*_max the force leaves the loading line for the limit branch k̂2·(δ − φ_f·a12),
    /// and unloads along it: δ_max, and with it δ0, stop at δ*_max.
    #[test]
    fn beyond_the_plastic_flow_limit_the_force_follows_the_limit_branch() {
        // a12 = 1, δ*_max = 3/2 · 0.1 = 0.15, φ_f·a12 = 0.1.
        let law = LudingHysteretic::<f64>::new(&params(1.0, 3.0, 0.5, 0.1, false));
        let mut h = LudingHistory::default();
        let step = crate::contact::context::StepContext::at(0.0, 1e-6);
        let ctx = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        let f = |d: f64, h: &mut LudingHistory| law.force(&pair(), d, 0.0, &ctx, h);
        assert!((f(0.1, &mut h) - 0.1).abs() < 1e-15);
        assert!((f(0.15, &mut h) - 0.15).abs() < 1e-15);
        // k̂2·(0.3 − 0.1) = 0.6, where the loading line would give 0.3.
        assert!((f(0.3, &mut h) - 0.6).abs() < 1e-15);
        assert!((h.max_overlap - 0.15).abs() < 1e-15);
        // Back down the same line, through δ*_max, to zero force at φ_f·a12.
        assert!((f(0.2, &mut h) - 0.3).abs() < 1e-15);
        assert!((f(0.12, &mut h) - 0.06).abs() < 1e-15);
        assert!(f(0.1, &mut h).abs() < 1e-15);
        // Reloading from tension rejoins the same branch.
        assert!((f(0.05, &mut h) + 0.025).abs() < 1e-15);
        assert!((f(0.4, &mut h) - 0.9).abs() < 1e-15);
        // Without the plastic-flow limit (constant k2) δ_max follows the overlap.
        let constant = LudingHysteretic::<f64>::new(&params(1.0, 3.0, 0.5, 0.1, true));
        let mut h = LudingHistory::default();
        assert!((constant.force(&pair(), 0.3, 0.0, &ctx, &mut h) - 0.3).abs() < 1e-15);
        assert_eq!(h.max_overlap, 0.3);
    }

    #[test]
    fn friction_load_is_measured_from_the_adhesive_branch() {
        let law = LudingHysteretic::<f64>::new(&params(1.0, 2.0, 0.5, 0.05, true));
        let h = LudingHistory::default();
        assert_eq!(law.friction_base(-0.1, 0.2, &h), 0.0);
        assert_eq!(law.friction_base(0.3, 0.2, &h), 0.4);
    }

    #[test]
    fn parameters_are_checked_field_by_field() {
        assert!(params(1.0, 2.0, 0.5, 0.05, false).validate().is_ok());
        let field = |p: LudingParams| p.validate().unwrap_err().field;
        assert_eq!(field(params(1.0, 1.0, 0.0, 0.05, false)), "k2_max");
        assert_eq!(field(params(-1.0, 2.0, 0.0, 0.05, false)), "k1");
        assert_eq!(field(params(1.0, 2.0, -0.1, 0.05, false)), "kc");
        assert_eq!(field(params(1.0, 2.0, 0.0, 0.0, false)), "phi_f");
    }
}
