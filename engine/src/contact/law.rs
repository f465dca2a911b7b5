//! The composition of a contact law from its parts.
//!
//! A law is a normal part `N` plus an option that forbids attractive normal forces. The option is
//! a const generic, so a run picks its whole law once (see [`crate::simulation::run`]) and the
//! compiler removes what is off: there is no branch per contact on the choice of model.
//!
//! The force-clamping option mirrors LIGGGHTS `limitForce on` and LAMMPS `limit_damping`: the
//! total normal force is max(f_n, 0), so a damped contact ends when the force reaches zero
//! (Schwager & Pöschel 2007; physics.md §4.2), not when the overlap does.

use super::geometry::{ContactKinematics, PairProperties};
use super::normal::NormalForce;
use crate::Vec3;

/// The result of one contact evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// The force on body a [N]; body b gets its negative.
    pub force_on_a: Vec3,
    /// The scalar normal force f_n [N], positive when repulsive.
    pub normal_force: f64,
}

/// A complete contact law, as the time step sees it.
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
}

/// A law composed of a normal part and the attractive-force option.
#[derive(Clone, Debug)]
pub struct ContactLaw<N, const NON_NEGATIVE: bool> {
    pub normal: N,
}

impl<N: NormalForce, const NON_NEGATIVE: bool> Law for ContactLaw<N, NON_NEGATIVE> {
    type History = N::History;

    #[inline(always)]
    fn evaluate(
        &self,
        kin: &ContactKinematics,
        pair: &PairProperties,
        history: &mut Self::History,
    ) -> ContactForce {
        let mut f_n = self
            .normal
            .force(pair, kin.overlap, kin.approach_speed, history);
        if NON_NEGATIVE {
            f_n = f_n.max(0.0);
        }
        ContactForce {
            force_on_a: -f_n * kin.normal,
            normal_force: f_n,
        }
    }

    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64 {
        self.normal.stiffness(pair, overlap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::normal::LinearSpringDashpot;

    #[test]
    fn clamping_removes_only_attractive_forces() {
        let normal = LinearSpringDashpot::with_damping(1000.0, 1.0);
        let kin = ContactKinematics {
            normal: Vec3::new(1.0, 0.0, 0.0),
            overlap: 1.0e-5,
            approach_speed: -1.0,
        };
        let pair = PairProperties {
            reduced_mass: 1.0,
            reduced_radius: 1.0,
            partner_a: 0,
            partner_b: 0,
        };
        let free = ContactLaw::<_, false> { normal }.evaluate(&kin, &pair, &mut ());
        let clamped = ContactLaw::<_, true> { normal }.evaluate(&kin, &pair, &mut ());
        assert!((free.normal_force - (0.01 - 1.0)).abs() < 1e-15);
        // Attractive force acts on a towards b, i.e. along +n.
        assert!(free.force_on_a.x > 0.0);
        assert_eq!(clamped.normal_force, 0.0);
        assert_eq!(clamped.force_on_a, Vec3::zeros());
        let pushing = ContactKinematics {
            approach_speed: 0.0,
            ..kin
        };
        let r = ContactLaw::<_, true> { normal }.evaluate(&pushing, &pair, &mut ());
        assert_eq!(r.normal_force, 0.01);
        assert_eq!(r.force_on_a, Vec3::new(-0.01, 0.0, 0.0));
    }
}
