//! Sliding friction: a tangential Coulomb spring at the contact point.
//!
//! With v_t the tangential relative velocity of the contact point (see
//! [`crate::contact::geometry`]), the spring ξ is projected into the current tangent plane,
//! ξ ← ξ − (ξ·n)·n, advanced by v_t·Δt, and limited as in [`crate::contact::friction::coulomb_spring`]:
//! f_t = −k_t·ξ − γ_t·v_t while |f_t| ≤ μ_s·f, else μ_d·f along the trial force.
//!
//! The force f_t acts on a at the contact point and −f_t on b, so the torques are
//! (r_a − δ/2)·n × f_t on a and (r_b − δ/2)·n × f_t on b.
//! Source: Luding, EJECE 12 (2008) 785, eqs. for the tangential force; MercuryDPM
//! `SlidingFrictionInteraction`; physics.md §2.3.

use super::{FrictionInput, FrictionPart};
use crate::contact::friction::coulomb_spring::{CoulombSpring, SpringState};
use crate::contact::law::ContactForce;
use crate::contact::real::Real;

/// Sliding friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingFriction<S: Real = f64> {
    pub spring: CoulombSpring<S>,
}

impl<S: Real> FrictionPart<S> for SlidingFriction<S> {
    type History = SpringState<S>;

    #[inline(always)]
    fn apply(
        &self,
        input: &FrictionInput<'_, S>,
        h: &mut SpringState<S>,
        out: &mut ContactForce<S>,
    ) {
        let (kin, load, dt) = (input.kin, input.load, input.dt);
        let n = kin.normal;
        let projected = h.elongation - n * h.elongation.dot(&n);
        let f = self
            .spring
            .update(h, projected, kin.tangential_velocity(), load, dt);
        let arm_cross = n.cross(&f);
        out.force_on_a += f;
        out.torque_on_a += arm_cross * kin.arm_a;
        out.torque_on_b += arm_cross * kin.arm_b;
    }

    /// v_t is the velocity of a's contact point relative to b's: it changes sign with the swap, and so does ξ.
    fn swap_bodies(h: &mut SpringState<S>) {
        h.elongation = -h.elongation;
    }
}
