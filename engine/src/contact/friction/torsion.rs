//! Torsion resistance: a Coulomb spring on the relative spin about the normal.
//!
//! v_o = a·(n·(ω_a − ω_b))·n, with a = R* the reduced radius (r against a wall). The spring is
//! projected onto the current normal, ξ ← (ξ·n)·n, and limited like the sliding spring
//! ([`crate::contact::friction::coulomb_spring`]), with its own k_o, γ_o, μ_o,s and μ_o,d. It yields
//! the torques a·f_o on a and −a·f_o on b.
//! Source: Luding, EJECE 12 (2008) 785, spin velocity; MercuryDPM `FrictionInteraction`;
//! physics.md §2.4.

use super::{FrictionInput, FrictionPart};
use crate::contact::friction::coulomb_spring::{CoulombSpring, SpringState};
use crate::contact::law::ContactForce;
use crate::contact::real::Real;

/// Torsion resistance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorsionResistance<S: Real = f64> {
    pub spring: CoulombSpring<S>,
}

impl<S: Real> FrictionPart<S> for TorsionResistance<S> {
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
        let v = n * (a * kin.relative_spin().dot(&n));
        let projected = n * h.elongation.dot(&n);
        let f = self.spring.update(h, projected, v, load, dt);
        out.torque_on_a += f * a;
        out.torque_on_b -= f * a;
    }

    /// v_o = a·(n·(ω_a − ω_b))·n changes sign with the swap, and so does ξ.
    fn swap_bodies(h: &mut SpringState<S>) {
        h.elongation = -h.elongation;
    }
}
