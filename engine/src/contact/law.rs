//! The composition of a contact law from its parts.
//!
//! A law is a normal part `N` and three friction parts, sliding `T`, rolling `R` and torsion
//! `O`, each either a real part or [`Off`], plus an option that forbids attractive normal
//! forces. The parts are generic parameters and the option is a const generic, so a run picks
//! its whole law once (see [`crate::simulation::with_law`]) and the compiler removes what is
//! off: a part that is off has no history, no code and no branch per contact.
//!
//! The force-clamping option mirrors LIGGGHTS `limitForce on` and LAMMPS `limit_damping`: the
//! total normal force is max(f_n, 0), so a damped contact ends when the force reaches zero
//! (Schwager & Pöschel 2007; physics.md §4.2), not when the overlap does.

use super::geometry::{ContactKinematics, PairProperties};
use super::normal::NormalForce;
use super::tangential::{FrictionPart, Off};
use crate::real::{cast3, Real};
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
    type History: Copy + Default + Send + Sync + std::fmt::Debug + 'static;

    /// Evaluates the contact; only called while the bodies overlap.
    fn evaluate(
        &self,
        kin: &ContactKinematics,
        pair: &PairProperties,
        history: &mut Self::History,
    ) -> ContactForce;

    /// The normal contact stiffness dF/dδ [N/m] at overlap δ, for time-step advice.
    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64;

    /// The elastic energy of the normal spring at overlap δ [J], for energy balances.
    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64;
}

/// The history of a composed law: one field per part (zero-sized for parts that are off).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactHistory<HN, HT, HR, HO> {
    pub normal: HN,
    pub sliding: HT,
    pub rolling: HR,
    pub torsion: HO,
}

/// A law composed of a normal part, three friction parts and the attractive-force option.
#[derive(Clone, Debug)]
pub struct ContactLaw<N, T = Off, R = Off, O = Off, const NON_NEGATIVE: bool = false> {
    pub normal: N,
    pub sliding: T,
    pub rolling: R,
    pub torsion: O,
}

impl<N> ContactLaw<N> {
    /// A law with only a normal part.
    pub fn normal_only(normal: N) -> Self {
        ContactLaw {
            normal,
            sliding: Off,
            rolling: Off,
            torsion: Off,
        }
    }
}

impl<N, T, R, O, const NON_NEGATIVE: bool> Law for ContactLaw<N, T, R, O, NON_NEGATIVE>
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
        history: &mut Self::History,
    ) -> ContactForce {
        // In f64 the casts are the identity; in f32 the law runs on rounded kinematics.
        let kin = N::Real::kinematics(kin);
        let pair = N::Real::pair(pair);
        let zero = N::Real::of(0.0);
        let mut f_n =
            self.normal
                .force(&pair, kin.overlap, kin.approach_speed, &mut history.normal);
        if NON_NEGATIVE && f_n < zero {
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
        let load = self.normal.friction_load(f_n, kin.overlap);
        self.sliding
            .apply(&kin, &pair, load, &mut history.sliding, &mut out);
        self.rolling
            .apply(&kin, &pair, load, &mut history.rolling, &mut out);
        self.torsion
            .apply(&kin, &pair, load, &mut history.torsion, &mut out);
        N::Real::widen(out)
    }

    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64 {
        self.normal.stiffness(pair, overlap)
    }

    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64 {
        self.normal.elastic_energy(pair, overlap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::normal::LinearSpringDashpot;
    use crate::Vec3;

    #[test]
    fn clamping_removes_only_attractive_forces() {
        let normal = LinearSpringDashpot::<f64>::with_damping(1000.0, 1.0);
        let kin = ContactKinematics::normal_only(Vec3::new(1.0, 0.0, 0.0), 1.0e-5, -1.0);
        let pair = PairProperties {
            reduced_mass: 1.0,
            reduced_radius: 1.0,
            partner_a: 0,
            partner_b: 0,
            frictionless: false,
        };
        let mut h = ContactHistory::default();
        let free = ContactLaw::normal_only(normal).evaluate(&kin, &pair, &mut h);
        let clamped = ContactLaw::<_, Off, Off, Off, true> {
            normal,
            sliding: Off,
            rolling: Off,
            torsion: Off,
        };
        let c = clamped.evaluate(&kin, &pair, &mut h);
        assert!((free.normal_force - (0.01 - 1.0)).abs() < 1e-15);
        // Attractive force acts on a towards b, i.e. along +n.
        assert!(free.force_on_a.x > 0.0);
        assert_eq!(c.normal_force, 0.0);
        assert_eq!(c.force_on_a, Vec3::zeros());
        let pushing = ContactKinematics::normal_only(Vec3::new(1.0, 0.0, 0.0), 1.0e-5, 0.0);
        let r = clamped.evaluate(&pushing, &pair, &mut h);
        assert_eq!(r.normal_force, 0.01);
        assert_eq!(r.force_on_a, Vec3::new(-0.01, 0.0, 0.0));
    }
}
