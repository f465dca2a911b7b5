//! Luding's law with time- and temperature-dependent stiffness: sintering.
//!
//! Each stiffness k_i of a contact (k1, k̂2 and kc of [`super::luding`]) relaxes towards its
//! target at the current temperature, K_i = k_i(T):
//!
//!   dk_i/dt = ±(K_i − k_i)²/(K_i·t0),  + while k_i < K_i (heating), − while k_i > K_i (cooling),
//!
//! i.e. d(k − K)/dt = −|k − K|·(k − K)/(K·t0). At constant T both signs integrate to
//!
//!   k(t) = K + (k0 − K)/(1 + |k0 − K|·t/(K·t0)),
//!
//! the project brief's k(T,t) = K·{1 − (1/(1 − k0/K) ± t/t0)^(−1)} for either sign (substitute
//! 1/(1 − k0/K) = K/(K − k0)). The approach is algebraic: the deviation halves at
//! t½ = K·t0/|k0 − K|. The source of the law is unconfirmed (physics.md §2.7, applications.md
//! §6.2: the brief's formula; no paper reached states it).
//!
//! - **Targets.** k_i(T) = s_i(T)·k_i, with k_i the `[contact.normal]` values and the factors
//!   s_i(T) piecewise linear in T between the rows of `stiffness = [[T, s1, s2, sc], …]`, held
//!   beyond the first and last rows.
//! - **Temperature.** One program T(t) per case, piecewise linear between the points of
//!   `temperature = [[t, T], …]`, held before the first and after the last; two points at the
//!   same time are a jump (T takes the later value just after it).
//! - **Adhesion.** An optional program a(t), `adhesion = [[t, a], …]` (piecewise linear like
//!   T(t)), multiplies every kc target: kc(T, t) = a(t)·s_c(T)·kc. Raising it is healing: the
//!   contacts' kc relaxes to the higher target by the same law and time scale t0 (Luding &
//!   Suiker, Phil. Mag. 88 (2008) 3445: the damaged sample is sintered again, so that the
//!   adhesion of its contacts grows). It acts on every contact, the existing ones and those that
//!   form later (which start at the target).
//! - **Time stepping.** Each evaluation advances k_i over its step Δt by the closed form with the
//!   target at the step's midpoint T(t − Δt/2): exact while T is constant, second order in Δt
//!   across a ramp.
//! - **Forming.** A contact forms with k_i = k_i(T) of the moment it forms ("a contact formed
//!   hot starts at k_i(T)"); a contact that separates forgets its stiffness and δ_max.
//! - **History and δ0.** δ_max is kept as the stiffnesses change, and δ0 = (1 − k1/k2)·δ_max
//!   follows them. So the un/re-loading line still meets the loading line at δ_max
//!   (k2·(δ_max − δ0) = k1·δ_max): the contact stays on the branch it was on, and its force
//!   changes continuously in time, as the stiffnesses do. Holding f_n fixed instead by shifting
//!   δ0 would move that meeting point and put a contact at δ = δ_max off its loading line.
//!   δ*_max = k̂2/(k̂2 − k1)·φ_f·a12 is evaluated with the current stiffnesses.
//! - **Shortening t0** to reach sintered states in simulated time is allowed: the law has one
//!   time scale, so results scale with t/t0 as long as t0 stays long against the contact time.

use super::luding::{LudingHistory, LudingHysteretic, LudingParams};
use super::{NormalForce, NormalParams};
use crate::contact::context::ContactContext;
use crate::contact::param::{self, ParamError};
use crate::contact::real::Real;
use crate::contact::PairProperties;
use serde::Deserialize;

pub use super::sintering_tables::{Program, Targets, MAX_ROWS};

/// `[contact.normal] model = "sintering"`: Luding's law ([`LudingParams`]'s fields) with the
/// sintering time scale, the stiffness factors and the temperature program.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SinteringParams {
    /// k1 [N/m], loading, at the factors' 1.
    pub k1: f64,
    /// k̂2 [N/m], at the factors' 1.
    pub k2_max: f64,
    /// kc [N/m], at the factors' 1.
    #[serde(default)]
    pub kc: f64,
    /// φ_f [-].
    pub phi_f: f64,
    /// γ0 [kg/s].
    #[serde(default)]
    pub damping: f64,
    #[serde(default)]
    pub constant_k2: bool,
    #[serde(default)]
    pub limit_force: bool,
    /// t0 [s], the sintering time scale.
    pub time_scale: f64,
    /// s_i(T): `[[T, s1, s2, sc], …]`.
    pub stiffness: Targets,
    /// T(t): `[[t, T], …]`.
    pub temperature: Program,
    /// a(t): `[[t, a], …]`, a factor on every kc target (healing raises it); 1 when absent.
    #[serde(default)]
    pub adhesion: Option<Program>,
}

impl SinteringParams {
    /// Luding's parameters at factors (s1, s2, sc).
    pub fn luding_at(&self, factors: [f64; 3]) -> LudingParams {
        LudingParams {
            k1: factors[0] * self.k1,
            k2_max: factors[1] * self.k2_max,
            kc: factors[2] * self.kc,
            phi_f: self.phi_f,
            damping: self.damping,
            constant_k2: self.constant_k2,
            limit_force: self.limit_force,
            wall_contacts: Default::default(),
        }
    }

    /// The targets (k1, k̂2, kc)(T) [N/m].
    pub fn targets(&self, temperature: f64) -> [f64; 3] {
        let s = self.stiffness.at(temperature);
        [s[0] * self.k1, s[1] * self.k2_max, s[2] * self.kc]
    }

    /// The targets (k1, k̂2, a(t)·kc(T)) at time t [N/m].
    #[inline(always)]
    pub fn targets_at(&self, t: f64) -> [f64; 3] {
        let mut k = self.targets(self.temperature.at(t));
        if let Some(a) = &self.adhesion {
            k[2] *= a.at(t);
        }
        k
    }
}

/// One step of the relaxation: k after Δt at constant target K, by the closed form.
#[inline(always)]
pub fn relax(k: f64, target: f64, dt: f64, time_scale: f64) -> f64 {
    let d = k - target;
    target + d / (1.0 + d.abs() * dt / (target * time_scale))
}

impl NormalParams for SinteringParams {
    const NAME: &'static str = "sintering";
    type Law<S: Real> = SinteringLuding<S>;

    fn validate(&self) -> Result<(), ParamError> {
        self.luding_at([1.0; 3]).validate()?;
        param::positive("time_scale", self.time_scale, "sintering time t0 in s")?;
        self.temperature.validate()?;
        if let Some(a) = &self.adhesion {
            a.validate_as("adhesion", "a kc factor of 0 or more", |v| v >= 0.0)?;
        }
        self.stiffness.validate()?;
        // k1 < k̂2 at every row makes it so between rows, where both are linear in T.
        for row in self.stiffness.rows() {
            let p = self.luding_at([row[1], row[2], row[3]]);
            if !(p.k2_max > p.k1) {
                return Err(ParamError::new(
                    "stiffness",
                    format!(
                        "at T = {} K: expected k2_max above k1, got k1 = {} and k2_max = {} N/m",
                        row[0], p.k1, p.k2_max
                    ),
                ));
            }
        }
        Ok(())
    }

    fn limit_force(&self) -> bool {
        self.limit_force
    }

    fn build<S: Real>(
        &self,
        _: &[Option<crate::material::Elastic>],
    ) -> Result<SinteringLuding<S>, String> {
        Ok(SinteringLuding::new(*self))
    }
}

/// The sintering law, in the floating-point type S (the relaxation runs in f64).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinteringLuding<S: Real = f64> {
    pub params: SinteringParams,
    phantom: std::marker::PhantomData<S>,
}

/// The state of one sintering contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
// Real is serialisable: no further bound.
#[serde(bound = "")]
pub struct SinteringHistory<S: Real = f64> {
    /// δ_max [m].
    pub max_overlap: S,
    /// The current (k1, k̂2, kc) [N/m]; k1 = 0 until the contact forms (every k1 target is
    /// positive).
    pub stiffness: [f64; 3],
}

impl<S: Real> SinteringLuding<S> {
    /// The law of these parameters (taken as valid, [`SinteringParams`]'s `validate`).
    pub fn new(params: SinteringParams) -> Self {
        SinteringLuding {
            params,
            phantom: std::marker::PhantomData,
        }
    }

    /// The stiffnesses after this evaluation's step: the targets at T(t − Δt/2), a new contact
    /// starting at them.
    #[inline(always)]
    fn advance(&self, context: &ContactContext<'_>, h: &mut SinteringHistory<S>) {
        let dt = context.dt();
        let p = &self.params;
        let target = p.targets_at(context.time() - 0.5 * dt);
        if h.stiffness[0] == 0.0 {
            h.stiffness = target;
            return;
        }
        for (k, t) in h.stiffness.iter_mut().zip(target) {
            *k = if t > 0.0 {
                relax(*k, t, dt, p.time_scale)
            } else {
                0.0
            };
        }
    }

    fn law(&self, stiffness: [f64; 3]) -> LudingHysteretic<S> {
        let p = &self.params;
        LudingHysteretic::with_stiffness(
            S::of(stiffness[0]),
            S::of(stiffness[1]),
            S::of(stiffness[2]),
            S::of(p.phi_f),
            S::of(p.damping),
            p.constant_k2,
        )
    }
}

impl<S: Real> NormalForce for SinteringLuding<S> {
    type Real = S;
    type History = SinteringHistory<S>;

    #[inline(always)]
    fn force(
        &self,
        pair: &PairProperties<S>,
        overlap: S,
        approach_speed: S,
        context: &ContactContext<'_>,
        h: &mut SinteringHistory<S>,
    ) -> S {
        self.advance(context, h);
        let mut luding = LudingHistory {
            max_overlap: h.max_overlap,
        };
        let f = self
            .law(h.stiffness)
            .force(pair, overlap, approach_speed, context, &mut luding);
        h.max_overlap = luding.max_overlap;
        f
    }

    /// δ_max and the stiffnesses are scalars: the same seen from either body.
    fn swap_bodies(_: &mut SinteringHistory<S>) {}

    /// f_n + kc(t)·δ, as Luding's law, with the contact's current kc.
    #[inline(always)]
    fn friction_base(&self, normal_force: S, overlap: S, h: &SinteringHistory<S>) -> S {
        normal_force + S::of(h.stiffness[2]) * overlap
    }

    /// The contact's (k1, k̂2, kc) once it has formed.
    fn contact_stiffness(h: &SinteringHistory<S>) -> Option<[f64; 3]> {
        (h.stiffness[0] > 0.0).then_some(h.stiffness)
    }

    /// The stiffest target over the table and the reference, kc with the largest adhesion
    /// factor.
    fn stiffness(&self, _: &PairProperties, _: f64) -> f64 {
        let p = &self.params;
        let adhesion = p
            .adhesion
            .map_or(1.0, |a| a.points().iter().map(|q| q[1]).fold(1.0, f64::max));
        p.stiffness
            .rows()
            .iter()
            .map(|r| {
                let [k1, k2, kc] = p.targets(r[0]);
                k1.max(k2).max(adhesion * kc)
            })
            .fold(p.k1.max(p.k2_max).max(adhesion * p.kc), f64::max)
    }

    /// ½·k1·δ² with the reference k1 (an estimate: the contact's k1 moves with T).
    fn elastic_energy(&self, _: &PairProperties, overlap: f64) -> f64 {
        0.5 * self.params.k1 * overlap * overlap
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::context::StepContext;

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

    fn params(temperature: &[[f64; 2]]) -> SinteringParams {
        SinteringParams {
            k1: 1.0,
            k2_max: 2.0,
            kc: 0.5,
            phi_f: 0.05,
            damping: 0.0,
            constant_k2: false,
            limit_force: false,
            time_scale: 1.0,
            stiffness: Targets::new(&[[300.0, 1.0, 1.0, 1.0], [900.0, 2.0, 2.0, 4.0]]).unwrap(),
            temperature: Program::new(temperature).unwrap(),
            adhesion: None,
        }
    }

    #[test]
    fn tables_interpolate_hold_and_jump() {
        let p = Program::new(&[[0.0, 300.0], [1.0, 900.0], [1.0, 600.0], [2.0, 600.0]]).unwrap();
        assert_eq!(p.at(-1.0), 300.0);
        assert_eq!(p.at(0.5), 600.0);
        assert_eq!(p.at(1.0), 900.0);
        assert_eq!(p.after(1.0), 600.0);
        assert_eq!(p.after(0.5), 600.0);
        assert_eq!(p.at(1.0 + 1e-12), 600.0);
        assert_eq!(p.at(5.0), 600.0);
        let s = params(&[[0.0, 300.0]]).stiffness;
        assert_eq!(s.at(600.0), [1.5, 1.5, 2.5]);
        assert_eq!(s.at(2000.0), [2.0, 2.0, 4.0]);
    }

    /// Stepping by the closed form is the closed form: heating (k0 = K/2) and cooling (k0 = 2K)
    /// over 10 t0 in 10 000 steps, against k(t) = K + (k0 − K)/(1 + |k0 − K|·t/(K·t0)).
    #[test]
    fn relaxation_steps_compose_to_the_closed_form_for_both_signs() {
        for (k0, target) in [(0.5, 1.0), (2.0, 1.0), (1.0, 3.0), (3.0, 1.0)] {
            let (t0, n) = (1.0, 10_000);
            let dt = 10.0 * t0 / n as f64;
            let mut k: f64 = k0;
            for step in 1..=n {
                k = relax(k, target, dt, t0);
                let t = step as f64 * dt;
                let exact =
                    target + (k0 - target) / (1.0 + (k0 - target).abs() * t / (target * t0));
                assert!(
                    (k / exact - 1.0).abs() < 1e-12,
                    "{k0} → {target} at {t}: {k} {exact}"
                );
            }
            // The brief's form, K·{1 − (1/(1 − k0/K) ± t/t0)^(−1)}, + heating, − cooling.
            let sign = if k0 < target { 1.0 } else { -1.0 };
            let brief = target * (1.0 - 1.0 / (1.0 / (1.0 - k0 / target) + sign * 10.0));
            assert!((k / brief - 1.0).abs() < 1e-12, "{k} {brief}");
        }
    }

    /// A contact held at δ on its loading line while T jumps up: f = k1(t)·δ, k1 relaxing from
    /// k1(T0) to k1(T1) (a contact formed cold starts at k1(T0)).
    #[test]
    fn a_held_contact_follows_its_stiffness() {
        let p = params(&[[0.0, 300.0], [0.0, 900.0]]);
        let law = SinteringLuding::<f64>::new(p);
        let pair = pair();
        let mut h = SinteringHistory::default();
        let (dt, delta) = (1e-3, 0.01);
        for n in 0..=2000 {
            let step = StepContext::at(n as f64 * dt, dt);
            let ctx = ContactContext {
                step: &step,
                a: 0,
                b: Some(1),
            };
            let f = law.force(&pair, delta, 0.0, &ctx, &mut h);
            let t = n as f64 * dt;
            let k1 = 2.0 + (1.0 - 2.0) / (1.0 + t / 2.0);
            assert!(
                (f / (k1 * delta) - 1.0).abs() < 1e-12,
                "{t}: {f} {}",
                k1 * delta
            );
        }
    }

    /// Healing: the adhesion factor jumps from 1 to 3 at t = 1 while T holds; the contact's kc
    /// relaxes from kc to 3·kc by the closed form, k1 and k̂2 stay.
    #[test]
    fn raised_adhesion_relaxes_kc_alone() {
        let mut p = params(&[[0.0, 300.0]]);
        p.adhesion = Some(Program::new(&[[0.0, 1.0], [1.0, 1.0], [1.0, 3.0]]).unwrap());
        let law = SinteringLuding::<f64>::new(p);
        let pair = pair();
        let mut h = SinteringHistory::default();
        let dt = 1e-3;
        for n in 0..=4000 {
            let step = StepContext::at(n as f64 * dt, dt);
            let ctx = ContactContext {
                step: &step,
                a: 0,
                b: Some(1),
            };
            law.force(&pair, 0.01, 0.0, &ctx, &mut h);
            // The step ending at t has its midpoint after the jump from n = 1001 on.
            let t = n as f64 * dt - 1.0;
            let kc = if n <= 1000 {
                0.5
            } else {
                let (k0, target) = (0.5, 1.5);
                target + (k0 - target) / (1.0 + (target - k0) * t / (target * 1.0))
            };
            assert_eq!(h.stiffness[..2], [1.0, 2.0], "n = {n}");
            assert!(
                (h.stiffness[2] / kc - 1.0).abs() < 1e-12,
                "n = {n}: {:?} {kc}",
                h.stiffness
            );
        }
        // The time-step estimate sees the raised kc: 3 × kc × 4 (the 900 K row's factor).
        assert_eq!(law.stiffness(&pair, 0.0), 6.0);
        let mut strong = p;
        strong.adhesion = Some(Program::new(&[[0.0, 10.0]]).unwrap());
        assert_eq!(
            SinteringLuding::<f64>::new(strong).stiffness(&pair, 0.0),
            20.0
        );
    }

    #[test]
    fn bad_tables_name_the_field() {
        let field = |p: SinteringParams| p.validate().unwrap_err().field;
        let mut p = params(&[[0.0, 300.0]]);
        p.time_scale = -1.0;
        assert_eq!(field(p), "time_scale");
        let p = params(&[[1.0, 300.0], [0.5, 400.0]]);
        assert_eq!(field(p), "temperature");
        let mut p = params(&[[0.0, 300.0]]);
        p.stiffness = Targets::new(&[[900.0, 1.0, 1.0, 1.0], [300.0, 1.0, 1.0, 1.0]]).unwrap();
        assert_eq!(field(p), "stiffness");
        p.stiffness = Targets::new(&[[300.0, 0.0, 1.0, 1.0]]).unwrap();
        assert_eq!(field(p), "stiffness");
        // k1 above k̂2 at a row.
        p.stiffness = Targets::new(&[[300.0, 3.0, 1.0, 1.0]]).unwrap();
        assert_eq!(field(p), "stiffness");
        let mut p = params(&[[0.0, 300.0]]);
        p.adhesion = Some(Program::new(&[[0.0, 1.0], [1.0, -1.0]]).unwrap());
        assert_eq!(field(p), "adhesion");
        assert!(Program::new(&[]).is_err());
        assert!(params(&[[0.0, 300.0]]).validate().is_ok());
    }
}
