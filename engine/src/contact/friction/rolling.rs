//! Rolling resistance: a Coulomb spring on the rolling velocity.
//!
//! v_r = −a·n × (ω_a − ω_b), with a = R* = a_i·a_j/(a_i + a_j) the reduced radius (R* = r
//! against a wall). The spring is projected into the tangent plane and limited like the sliding
//! spring ([`crate::contact::friction::coulomb_spring`]), with its own k_r, γ_r, μ_r,s and μ_r,d. Its
//! force is a pseudo-force: it only yields the torques a·n × f_r on a and −a·n × f_r on b.
//! Source: Luding, EJECE 12 (2008) 785, objective rolling velocity; MercuryDPM
//! `FrictionInteraction` (which uses 2R* where this uses R*); physics.md §2.4.

use super::{FrictionInput, FrictionPart};
use crate::contact::friction::coulomb_spring::{CoulombSpring, SpringState};
use crate::contact::law::ContactForce;
use crate::contact::real::Real;

/// Rolling resistance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingResistance<S: Real = f64> {
    pub spring: CoulombSpring<S>,
}

impl<S: Real> FrictionPart<S> for RollingResistance<S> {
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
        let a = input.pair.reduced_radius;
        let v = -(n.cross(&kin.relative_spin()) * a);
        let projected = h.elongation - n * h.elongation.dot(&n);
        let f = self.spring.update(h, projected, v, load, dt);
        let torque = n.cross(&f) * a;
        out.torque_on_a += torque;
        out.torque_on_b -= torque;
    }

    /// v_r = −a·n × (ω_a − ω_b) is the same with a ↔ b and n → −n, and so is ξ.
    fn swap_bodies(_: &mut SpringState<S>) {}
}
