//! The composition of a contact law from its parts.
//!
//! A law is a normal part `N` and three friction parts, sliding `T`, rolling `R` and torsion
//! `O`, plus an option that forbids attractive normal forces. The parts are generic
//! parameters, so a run picks its whole law once ([`crate::contact::select::with_law`]) and the
//! compiler removes a part that is [`Off`]: no history, no code and no branch per contact.
//!
//! The force-clamping option mirrors LIGGGHTS `limitForce on` and LAMMPS `limit_damping`: the
//! total normal force is max(f_n, 0), so a damped contact ends when the force reaches zero
//! (Schwager & Pöschel 2007; physics.md §4.2), not when the overlap does. It is a flag read
//! once per contact: the branch always goes the same way in a run, and criterion measures it
//! at the cost of the const generic it replaced (README, "The contact model").

use super::context::ContactContext;
use super::friction::{FrictionInput, FrictionPart, Off};
use super::geometry::{ContactKinematics, PairProperties};
use super::normal::NormalForce;
use super::real::{cast3, Real};
use nalgebra::Vector3;

/// The result of one contact evaluation, in the laws' type S.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce<S: Real = f64> {
    /// The force on body a [N]; body b gets its negative.
    pub force_on_a: Vector3<S>,
    /// The torques on a and on b [N·m].
    pub torque_on_a: Vector3<S>,
    pub torque_on_b: Vector3<S>,
    /// The scalar normal force f_n [N], positive when repulsive.
    pub normal_force: S,
}

impl<S: Real> ContactForce<S> {
    /// The same result widened to f64.
    #[inline(always)]
    pub fn wide(&self) -> ContactForce<f64> {
        ContactForce {
            force_on_a: cast3(&self.force_on_a),
            torque_on_a: cast3(&self.torque_on_a),
            torque_on_b: cast3(&self.torque_on_b),
            normal_force: self.normal_force.wide(),
        }
    }
}

/// A complete contact law, as the time step sees it: in f64, whatever type the law computes in.
pub trait Law: Send + Sync {
    /// Per-contact history, created at first touch and dropped when the contact ends.
    type History: super::History;

    /// Evaluates the contact; only called while the bodies interact (δ > −range).
    fn evaluate(
        &self,
        kin: &ContactKinematics,
        pair: &PairProperties,
        context: &ContactContext<'_>,
        history: &mut Self::History,
    ) -> ContactForce;

    /// The gap [m] up to which the law acts before the bodies touch; 0 for a contact law.
    fn range(&self) -> f64;

    /// The history as seen with the pair's bodies swapped: the neighbour list orders a pair by
    /// its current indices, which change when particles are reordered.
    fn swap_bodies(history: &mut Self::History);

    /// The normal contact stiffness dF/dδ [N/m] at overlap δ, for time-step advice.
    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64;

    /// The elastic energy of the normal spring at overlap δ [J], for energy balances.
    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64;

    /// A contact's current (k1, k̂2, kc) [N/m] where they change in time (sintering).
    fn contact_stiffness(_history: &Self::History) -> Option<[f64; 3]> {
        None
    }
}

/// The history of a composed law: one field per part (zero-sized for parts that are off).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactHistory<HN, HT, HR, HO> {
    pub normal: HN,
    pub sliding: HT,
    pub rolling: HR,
    pub torsion: HO,
}

/// A law composed of a normal part, three friction parts and the attractive-force option.
#[derive(Clone, Debug)]
pub struct ContactLaw<N, T = Off, R = Off, O = Off> {
    pub normal: N,
    pub sliding: T,
    pub rolling: R,
    pub torsion: O,
    /// Clamp the total normal force at zero.
    pub non_negative: bool,
    /// Load the Coulomb limits with the compressive part of the normal load only, instead of
    /// its magnitude ([`crate::contact::select::FrictionLoad`]).
    pub compressive_load: bool,
}

impl<N> ContactLaw<N> {
    /// A law with only a normal part.
    pub fn normal_only(normal: N) -> Self {
        ContactLaw {
            normal,
            sliding: Off,
            rolling: Off,
            torsion: Off,
            non_negative: false,
            compressive_load: false,
        }
    }
}

impl<N, T, R, O> Law for ContactLaw<N, T, R, O>
where
    N: NormalForce,
    T: FrictionPart<N::Real>,
    R: FrictionPart<N::Real>,
    O: FrictionPart<N::Real>,
{
    type History = ContactHistory<N::History, T::History, R::History, O::History>;

    #[inline(always)]
    fn evaluate(
        &self,
        kin: &ContactKinematics,
        pair: &PairProperties,
        context: &ContactContext<'_>,
        history: &mut Self::History,
    ) -> ContactForce {
        // In f64 the casts are the identity; in f32 the law runs on rounded kinematics.
        let kin = N::Real::kinematics(kin);
        let pair = N::Real::pair(pair);
        let zero = N::Real::of(0.0);
        let mut f_n = self.normal.force(
            &pair,
            kin.overlap,
            kin.approach_speed,
            context,
            &mut history.normal,
        );
        if self.non_negative && f_n < zero {
            f_n = zero;
        }
        let mut out = ContactForce {
            force_on_a: kin.normal * (-f_n),
            torque_on_a: Vector3::zeros(),
            torque_on_b: Vector3::zeros(),
            normal_force: f_n,
        };
        if pair.frictionless {
            return N::Real::widen(out);
        }
        let input = FrictionInput {
            kin: &kin,
            pair: &pair,
            load: {
                let base = self.normal.friction_base(f_n, kin.overlap, &history.normal);
                if !self.compressive_load {
                    nalgebra::ComplexField::abs(base)
                } else if base > zero {
                    base
                } else {
                    zero
                }
            },
            dt: N::Real::of(context.dt()),
            context,
        };
        let h = history;
        self.sliding.apply(&input, &mut h.sliding, &mut out);
        self.rolling.apply(&input, &mut h.rolling, &mut out);
        self.torsion.apply(&input, &mut h.torsion, &mut out);
        N::Real::widen(out)
    }

    fn range(&self) -> f64 {
        self.normal.range()
    }

    fn swap_bodies(h: &mut Self::History) {
        N::swap_bodies(&mut h.normal);
        T::swap_bodies(&mut h.sliding);
        R::swap_bodies(&mut h.rolling);
        O::swap_bodies(&mut h.torsion);
    }

    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64 {
        self.normal.stiffness(pair, overlap)
    }

    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64 {
        self.normal.elastic_energy(pair, overlap)
    }

    fn contact_stiffness(h: &Self::History) -> Option<[f64; 3]> {
        N::contact_stiffness(&h.normal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::context::StepContext;
    use crate::contact::friction::TorsionResistance;
    use crate::contact::friction::{CoulombParams, RollingResistance, SlidingFriction};
    use crate::contact::geometry::{sphere_sphere, BodyState};
    use crate::contact::normal::LinearSpringDashpot;
    use crate::Vec3;

    fn pair() -> PairProperties {
        PairProperties {
            reduced_mass: 1.0,
            reduced_radius: 1.0,
            partner_a: 0,
            partner_b: 0,
            frictionless: false,
            wall: false,
        }
    }

    #[test]
    fn clamping_removes_only_attractive_forces() {
        let normal = LinearSpringDashpot::<f64>::with_damping(1000.0, 1.0);
        let kin = ContactKinematics::normal_only(Vec3::new(1.0, 0.0, 0.0), 1.0e-5, -1.0);
        let step = StepContext::at(0.0, 1e-6);
        let ctx = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        let mut h = ContactHistory::default();
        let free = ContactLaw::normal_only(normal).evaluate(&kin, &pair(), &ctx, &mut h);
        let clamped = ContactLaw {
            non_negative: true,
            compressive_load: false,
            ..ContactLaw::normal_only(normal)
        };
        let c = clamped.evaluate(&kin, &pair(), &ctx, &mut h);
        assert!((free.normal_force - (0.01 - 1.0)).abs() < 1e-15);
        // Attractive force acts on a towards b, i.e. along +n.
        assert!(free.force_on_a.x > 0.0);
        assert_eq!(c.normal_force, 0.0);
        assert_eq!(c.force_on_a, Vec3::zeros());
        let pushing = ContactKinematics::normal_only(Vec3::new(1.0, 0.0, 0.0), 1.0e-5, 0.0);
        let r = clamped.evaluate(&pushing, &pair(), &ctx, &mut h);
        assert_eq!(r.normal_force, 0.01);
        assert_eq!(r.force_on_a, Vec3::new(-0.01, 0.0, 0.0));
    }

    /// While an unclamped dashpot pulls (f_n < 0), the magnitude load keeps friction on and
    /// the compressive load switches it off.
    #[test]
    fn a_pulling_contact_has_friction_only_under_the_magnitude_load() {
        let law = |compressive_load| ContactLaw {
            normal: LinearSpringDashpot::<f64>::with_damping(1000.0, 1.0),
            sliding: SlidingFriction {
                spring: CoulombParams {
                    stiffness: 100.0,
                    damping: 0.0,
                    mu_static: 0.5,
                    mu_dynamic: None,
                }
                .spring(),
            },
            rolling: Off,
            torsion: Off,
            non_negative: false,
            compressive_load,
        };
        let z = Vec3::zeros();
        let (xa, xb) = (z, Vec3::new(9.9e-4, 0.0, 0.0));
        let (va, vb) = (Vec3::new(-1.0, 0.1, 0.0), z);
        let kin = sphere_sphere(
            BodyState::new(&xa, &va, &z, 5.0e-4),
            BodyState::new(&xb, &vb, &z, 5.0e-4),
            0.0,
        )
        .unwrap();
        let step = StepContext::at(0.0, 1e-3);
        let ctx = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        let tangential = |f: ContactForce| (f.force_on_a - kin.normal * -f.normal_force).norm();
        let magnitude = law(false).evaluate(&kin, &pair(), &ctx, &mut ContactHistory::default());
        let compressive = law(true).evaluate(&kin, &pair(), &ctx, &mut ContactHistory::default());
        assert!(magnitude.normal_force < 0.0);
        // Sticking under μ·|f_n| = 0.495 N: the spring's k·v_t·Δt = 0.01 N.
        assert!((tangential(magnitude) - 0.01).abs() < 1e-12);
        assert_eq!(tangential(compressive), 0.0);
        assert_eq!(compressive.normal_force, magnitude.normal_force);
    }

    /// Evaluating a pair as (b, a) with the history swapped gives the force on a negated and
    /// the torques exchanged, bit for bit, step after step: what lets the neighbour list order a
    /// pair either way.
    #[test]
    fn a_swapped_pair_with_swapped_history_is_the_mirror_image() {
        let spring = |k: f64, mu: f64| {
            CoulombParams {
                stiffness: k,
                damping: 1.0e-4,
                mu_static: mu,
                mu_dynamic: Some(0.8 * mu),
            }
            .spring()
        };
        let law = ContactLaw {
            normal: LinearSpringDashpot::<f64>::with_damping(1000.0, 1e-3),
            sliding: SlidingFriction {
                spring: spring(285.7, 0.5),
            },
            rolling: RollingResistance {
                spring: spring(100.0, 0.1),
            },
            torsion: TorsionResistance {
                spring: spring(100.0, 0.1),
            },
            non_negative: false,
            compressive_load: false,
        };
        let step = StepContext::at(0.0, 1e-5);
        let ab = ContactContext {
            step: &step,
            a: 0,
            b: Some(1),
        };
        let ba = ContactContext {
            step: &step,
            a: 1,
            b: Some(0),
        };
        let (mut h, mut g) = (ContactHistory::default(), ContactHistory::default());
        for k in 0..50 {
            let s = k as f64;
            let xa = Vec3::new(0.0, 1e-6 * s, 0.0);
            let xb = Vec3::new(9.99e-4, 2e-5, 1e-5 * s.sin());
            let va = Vec3::new(0.1, 0.3 * s.cos(), -0.2);
            let vb = Vec3::new(-0.1, 0.05, 0.1 * s.sin());
            let wa = Vec3::new(300.0, -200.0 * s.cos(), 50.0);
            let wb = Vec3::new(-100.0, 40.0, 500.0 * s.sin());
            let (ra, rb) = (5.0e-4, 5.1e-4);
            let kab = sphere_sphere(
                BodyState::new(&xa, &va, &wa, ra),
                BodyState::new(&xb, &vb, &wb, rb),
                0.0,
            )
            .unwrap();
            let kba = sphere_sphere(
                BodyState::new(&xb, &vb, &wb, rb),
                BodyState::new(&xa, &va, &wa, ra),
                0.0,
            )
            .unwrap();
            let f = law.evaluate(&kab, &pair(), &ab, &mut h);
            let m = law.evaluate(&kba, &pair(), &ba, &mut g);
            assert_eq!(m.force_on_a, -f.force_on_a, "step {k}");
            assert_eq!(m.torque_on_a, f.torque_on_b, "step {k}");
            assert_eq!(m.torque_on_b, f.torque_on_a, "step {k}");
            let mut swapped = h;
            swap(&law, &mut swapped);
            assert_eq!(swapped, g, "step {k}");
        }
        assert!(h.sliding.sliding || h.rolling.sliding, "the test must slip");
    }

    fn swap<L: Law>(_: &L, h: &mut L::History) {
        L::swap_bodies(h);
    }
}
