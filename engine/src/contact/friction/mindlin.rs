//! Hertz–Mindlin sliding friction: a tangential Coulomb spring whose stiffness follows the
//! contact radius, k_t = 8·G*·a with a = √(R*·δ).
//!
//! G* from the partners' E and ν, 1/G* = (2 − ν1)/G1 + (2 − ν2)/G2 with G = E/(2(1 + ν))
//! ([`crate::material`]; a rigid wall adds nothing). Mindlin's no-slip stiffness, with
//! Coulomb's limit for gross sliding: the simplification of Mindlin–Deresiewicz that the peer
//! codes use (Di Renzo & Di Maio, Chem. Eng. Sci. 59 (2004) 525; contact-mappings.md §4).
//!
//! k_t changes with δ while the contact lasts, so what the spring remembers matters. Two rules
//! ([`MindlinHistory`]), both with the spring kept in the current tangent plane by subtracting
//! its normal part every step, as for [`crate::contact::friction::sliding`]:
//!
//! - **displacement** (LIGGGHTS `model hertz tangential history`, LAMMPS `tangential mindlin`):
//!   the history is the tangential displacement ξ ← P(ξ) + v_t·Δt, and f_t⁰ = −k_t(δ)·ξ, so
//!   the force follows k_t when δ changes at a fixed ξ;
//! - **force** (LAMMPS `tangential mindlin/force`, structurally YADE's `Law2_ScGeom_MindlinPhys_Mindlin`):
//!   the history is the elastic force, incremented f_t⁰ ← P(f_t⁰) − k_t(δ)·v_t·Δt, so a change
//!   of δ alone changes nothing.
//!
//! Then Coulomb: f_t = f_t⁰ while |f_t⁰| ≤ μ·f, else μ_d·f along f_t⁰, with the history reset
//! to what that force needs (ξ = −f_t/k_t, or the force itself); μ is μ_s for a sticking
//! contact and μ_d for a sliding one, as in [`crate::contact::friction::coulomb_spring`]. No
//! tangential dashpot (LIGGGHTS `tangential_damping off`). Torques as for the linear spring:
//! (r_a − δ/2)·n × f_t on a and (r_b − δ/2)·n × f_t on b.

use super::{FrictionInput, FrictionPart};
use crate::contact::law::ContactForce;
use crate::contact::param::ParamError;
use crate::contact::real::Real;
use crate::material::{Elastic, ModulusTable};
use nalgebra::Vector3;
use serde::Deserialize;

/// What a Mindlin contact remembers.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MindlinHistory {
    /// The tangential displacement ξ; f_t = −k_t(δ)·ξ.
    #[default]
    Displacement,
    /// The elastic tangential force, incremented by −k_t(δ)·v_t·Δt.
    Force,
}

/// `[contact.tangential] model = "mindlin"`; E and ν come from the materials.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MindlinParams {
    /// μ_s [-].
    pub mu_static: f64,
    /// μ_d [-]; μ_s when absent.
    pub mu_dynamic: Option<f64>,
    /// The history rule; `displacement` by default.
    #[serde(default)]
    pub history: MindlinHistory,
}

impl MindlinParams {
    /// μ_d, defaulting to μ_s.
    pub fn mu_dynamic(&self) -> f64 {
        self.mu_dynamic.unwrap_or(self.mu_static)
    }

    /// 0 ≤ μ_d ≤ μ_s.
    pub fn validate(&self) -> Result<(), ParamError> {
        super::coulomb_spring::validate_coefficients(self.mu_static, self.mu_dynamic())
    }

    /// The part for contact partners with these elastic constants (materials, then walls).
    pub fn build<S: Real>(
        &self,
        elastic: &[Option<Elastic>],
    ) -> Result<MindlinFriction<S>, String> {
        let shear =
            crate::material::per_partner(elastic, "Mindlin friction", Elastic::shear_compliance)?;
        Ok(MindlinFriction {
            shear_moduli: ModulusTable::from_compliances(&shear),
            mu_static: S::of(self.mu_static),
            mu_dynamic: S::of(self.mu_dynamic()),
            incremental: self.history == MindlinHistory::Force,
        })
    }
}

/// The Mindlin part, in the laws' type S.
#[derive(Clone, Debug)]
pub struct MindlinFriction<S: Real = f64> {
    /// G* for each pair of partners.
    pub shear_moduli: ModulusTable,
    pub mu_static: S,
    pub mu_dynamic: S,
    /// The force rule instead of the displacement rule.
    pub incremental: bool,
}

/// The state of one Mindlin contact.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
// Real is serialisable: no further bound.
#[serde(bound = "")]
pub struct MindlinState<S: Real = f64> {
    /// ξ [m] under the displacement rule, the elastic force [N] under the force rule.
    pub spring: Vector3<S>,
    /// Whether the contact slid at the last step.
    pub sliding: bool,
}

impl<S: Real> Default for MindlinState<S> {
    fn default() -> Self {
        MindlinState {
            spring: Vector3::zeros(),
            sliding: false,
        }
    }
}

impl<S: Real> MindlinFriction<S> {
    /// k_t = 8·G*·√(R*·δ) [N/m] (zero at δ ≤ 0).
    #[inline(always)]
    pub fn stiffness(&self, g_star: S, reduced_radius: S, overlap: S) -> S {
        let zero = S::of(0.0);
        let a = if overlap > zero {
            (reduced_radius * overlap).sqrt()
        } else {
            zero
        };
        S::of(8.0) * g_star * a
    }
}

impl<S: Real> FrictionPart<S> for MindlinFriction<S> {
    type History = MindlinState<S>;

    #[inline(always)]
    fn apply(
        &self,
        input: &FrictionInput<'_, S>,
        h: &mut MindlinState<S>,
        out: &mut ContactForce<S>,
    ) {
        let (kin, pair, load, dt) = (input.kin, input.pair, input.load, input.dt);
        let n = kin.normal;
        let g_star = S::of(self.shear_moduli.get(pair.partner_a, pair.partner_b));
        let kt = self.stiffness(g_star, pair.reduced_radius, kin.overlap);
        let v = kin.tangential_velocity();
        let projected = h.spring - n * h.spring.dot(&n);
        let (spring, trial) = if self.incremental {
            let f = projected - v * (kt * dt);
            (f, f)
        } else {
            let xi = projected + v * dt;
            (xi, xi * (-kt))
        };
        let mu = if h.sliding {
            self.mu_dynamic
        } else {
            self.mu_static
        };
        let limit = mu * load;
        let t2 = trial.norm_squared();
        let f = if t2 <= limit * limit {
            h.spring = spring;
            h.sliding = false;
            trial
        } else {
            let f = trial * (self.mu_dynamic * load / t2.sqrt());
            h.spring = if self.incremental { f } else { f / (-kt) };
            h.sliding = true;
            f
        };
        let arm_cross = n.cross(&f);
        out.force_on_a += f;
        out.torque_on_a += arm_cross * kin.arm_a;
        out.torque_on_b += arm_cross * kin.arm_b;
    }

    /// The displacement and the force are odd under the swap, as v_t is.
    fn swap_bodies(h: &mut MindlinState<S>) {
        h.spring = -h.spring;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::context::{ContactContext, StepContext};
    use crate::contact::geometry::{ContactKinematics, PairProperties};
    use crate::Vec3;

    fn part(history: MindlinHistory) -> MindlinFriction<f64> {
        let glass = Elastic {
            youngs_modulus: 5.0e7,
            poisson_ratio: 0.3,
        };
        MindlinParams {
            mu_static: 0.5,
            mu_dynamic: None,
            history,
        }
        .build(&[Some(glass), Some(Elastic::RIGID)])
        .unwrap()
    }

    /// A sphere on a rigid wall, sheared at 1 mm/s: k_t = 8·G*·√(R*·δ).
    fn step(
        p: &MindlinFriction,
        h: &mut MindlinState,
        overlap: f64,
        shear: f64,
        load: f64,
    ) -> Vec3 {
        let kin = ContactKinematics {
            normal: -Vec3::z(),
            overlap,
            approach_speed: 0.0,
            velocity_a: Vec3::new(shear, 0.0, 0.0),
            velocity_b: Vec3::zeros(),
            spin_a: Vec3::zeros(),
            spin_b: Vec3::zeros(),
            arm_a: 1.0e-3 - 0.5 * overlap,
            arm_b: 0.0,
        };
        let pair = PairProperties {
            reduced_mass: 1.0,
            reduced_radius: 1.0e-3,
            partner_a: 0,
            partner_b: 1,
            frictionless: false,
            wall: false,
        };
        let s = StepContext::at(0.0, 1.0e-3);
        let context = ContactContext {
            step: &s,
            a: 0,
            b: None,
        };
        let input = FrictionInput {
            kin: &kin,
            pair: &pair,
            load,
            dt: 1.0e-3,
            context: &context,
        };
        let mut out = ContactForce::default();
        p.apply(&input, h, &mut out);
        out.force_on_a
    }

    #[test]
    fn the_two_history_rules_agree_at_constant_overlap_and_differ_when_it_changes() {
        // G* = G/(2 − ν) against a rigid wall, G = E/(2(1 + ν)).
        let g = 5.0e7 / 2.6 / 1.7;
        let kt = |d: f64| 8.0 * g * (1.0e-3 * d).sqrt();
        let (mut hd, mut hf) = (MindlinState::default(), MindlinState::default());
        let (pd, pf) = (
            part(MindlinHistory::Displacement),
            part(MindlinHistory::Force),
        );
        for k in 1..=3 {
            let fd = step(&pd, &mut hd, 1.0e-5, 1.0e-3, 100.0);
            let ff = step(&pf, &mut hf, 1.0e-5, 1.0e-3, 100.0);
            let expect = -kt(1.0e-5) * 1.0e-6 * k as f64;
            assert!((fd.x - expect).abs() < 1e-12 * kt(1.0e-5), "{fd}");
            assert!((ff.x - expect).abs() < 1e-12 * kt(1.0e-5), "{ff}");
        }
        // Unloading to δ/4 with no more sliding: the displacement rule halves the force with
        // k_t, the force rule keeps it.
        let fd = step(&pd, &mut hd, 2.5e-6, 0.0, 100.0);
        let ff = step(&pf, &mut hf, 2.5e-6, 0.0, 100.0);
        let before = -kt(1.0e-5) * 3.0e-6;
        assert!((fd.x - 0.5 * before).abs() < 1e-12 * kt(1.0e-5), "{fd}");
        assert!((ff.x - before).abs() < 1e-12 * kt(1.0e-5), "{ff}");
    }

    #[test]
    fn the_coulomb_limit_holds_and_the_history_follows_it() {
        let p = part(MindlinHistory::Displacement);
        let mut h = MindlinState::default();
        let load = 1.0e-3;
        for _ in 0..200 {
            step(&p, &mut h, 1.0e-5, 1.0e-3, load);
        }
        assert!(h.sliding);
        let f = step(&p, &mut h, 1.0e-5, 1.0e-3, load);
        assert!((f.norm() - 0.5 * load).abs() < 1e-15, "{f}");
        // −k_t·ξ reproduces the force just applied.
        let g = 5.0e7 / 2.6 / 1.7;
        let kt = 8.0 * g * (1.0e-3 * 1.0e-5f64).sqrt();
        assert!((h.spring * -kt - f).norm() < 1e-15);
    }

    #[test]
    fn parameters_are_checked_and_need_moduli() {
        let p = MindlinParams {
            mu_static: 0.3,
            mu_dynamic: Some(0.4),
            history: MindlinHistory::Displacement,
        };
        assert_eq!(p.validate().unwrap_err().field, "mu_dynamic");
        let e = MindlinParams {
            mu_dynamic: None,
            ..p
        }
        .build::<f64>(&[None])
        .unwrap_err();
        assert!(e.contains("partner 0"), "{e}");
    }
}
