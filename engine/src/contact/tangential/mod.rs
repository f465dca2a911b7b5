//! Friction parts: sliding, rolling and torsion resistance, each a [`FrictionPart`].
//!
//! A part adds its force and torques to a contact from the contact kinematics and the normal
//! load (see [`crate::contact::normal::NormalForce::friction_load`]). [`Off`] is the part that
//! is not there: zero-sized, with no history and no code.

pub mod rolling;
pub mod sliding;
pub mod torsion;

pub use rolling::RollingResistance;
pub use sliding::SlidingFriction;
pub use torsion::TorsionResistance;

use super::geometry::{ContactKinematics, PairProperties};
use super::law::ContactForce;
use crate::real::Real;

/// One friction part of a contact law, evaluated in the floating-point type S.
pub trait FrictionPart<S: Real>: Send + Sync {
    /// Per-contact state (`()` when the part is off).
    type History: Copy + Default + Send + Sync + std::fmt::Debug + 'static;

    /// Adds the part's force and torques to `out`; `load` is the normal load of the Coulomb
    /// limits [N].
    fn apply(
        &self,
        kin: &ContactKinematics<S>,
        pair: &PairProperties<S>,
        load: S,
        history: &mut Self::History,
        out: &mut ContactForce<S>,
    );
}

/// A part that is switched off: it compiles to nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Off;

impl<S: Real> FrictionPart<S> for Off {
    type History = ();

    #[inline(always)]
    fn apply(
        &self,
        _: &ContactKinematics<S>,
        _: &PairProperties<S>,
        _: S,
        _: &mut (),
        _: &mut ContactForce<S>,
    ) {
    }
}
