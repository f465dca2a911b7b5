//! Friction parts: sliding (linear, or Hertz–Mindlin in [`mindlin`]), rolling and torsion
//! resistance, each a [`FrictionPart`], and the Coulomb spring they share ([`coulomb_spring`]).
//!
//! A part adds its force and torques to a contact from the contact kinematics and the normal
//! load (see [`crate::contact::normal::NormalForce::friction_base`]). [`Off`] is the part that
//! is not there: zero-sized, with no history and no code. `Option<P>` is a part switched on or
//! off when the run starts: it keeps P's history and costs one predictable branch per contact
//! when off (see [`crate::contact::select`] for which parts are chosen which way).

pub mod coulomb_spring;
pub mod mindlin;
pub mod rolling;
pub mod sliding;
pub mod torsion;

pub use coulomb_spring::{CoulombParams, CoulombSpring, SpringState};
pub use mindlin::{MindlinFriction, MindlinHistory, MindlinParams};
pub use rolling::RollingResistance;
pub use sliding::SlidingFriction;
pub use torsion::TorsionResistance;

use super::context::ContactContext;
use super::geometry::{ContactKinematics, PairProperties};
use super::law::ContactForce;
use super::real::Real;

/// What a friction part acts on, in the laws' type S: the contact's kinematics and pair, the
/// normal load of the Coulomb limits and the time step, and the step's context.
#[derive(Clone, Copy, Debug)]
pub struct FrictionInput<'a, S: Real> {
    pub kin: &'a ContactKinematics<S>,
    pub pair: &'a PairProperties<S>,
    /// The normal load of the Coulomb limits [N].
    pub load: S,
    /// Δt [s], rounded to S once per contact.
    pub dt: S,
    pub context: &'a ContactContext<'a>,
}

/// One friction part of a contact law, evaluated in the floating-point type S.
pub trait FrictionPart<S: Real>: Send + Sync {
    /// Per-contact state (`()` when the part is off).
    type History: crate::contact::History;

    /// Adds the part's force and torques to `out`.
    fn apply(
        &self,
        input: &FrictionInput<'_, S>,
        history: &mut Self::History,
        out: &mut ContactForce<S>,
    );

    /// The history as seen with the pair's two bodies swapped (a ↔ b, n → −n): what the part's
    /// relative velocity does under the swap, its spring does too.
    fn swap_bodies(history: &mut Self::History);
}

/// A part that is switched off: it compiles to nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Off;

impl<S: Real> FrictionPart<S> for Off {
    type History = ();

    #[inline(always)]
    fn apply(&self, _: &FrictionInput<'_, S>, _: &mut (), _: &mut ContactForce<S>) {}

    fn swap_bodies(_: &mut ()) {}
}

/// A part chosen at the start of the run: `None` skips it.
impl<S: Real, P: FrictionPart<S>> FrictionPart<S> for Option<P> {
    type History = P::History;

    #[inline(always)]
    fn apply(
        &self,
        input: &FrictionInput<'_, S>,
        history: &mut P::History,
        out: &mut ContactForce<S>,
    ) {
        if let Some(part) = self {
            part.apply(input, history, out);
        }
    }

    fn swap_bodies(history: &mut P::History) {
        P::swap_bodies(history);
    }
}
