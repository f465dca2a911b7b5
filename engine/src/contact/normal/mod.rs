//! Normal contact forces, one law per file.
//!
//! A normal law returns the scalar normal force f_n [N], positive when repulsive, from the
//! overlap δ, the approach speed δ̇, the pair's properties and the step's context. The force on
//! body a is −f_n·n.
//!
//! Each file holds the law's formula and source, its parameter struct as a case file gives it
//! (with `validate()`, implementing [`NormalParams`]), and the law itself (implementing
//! [`NormalForce`]). [`crate::contact::select`] registers the laws a scene can name.

pub mod calibrate;
pub mod hertz;
pub mod linear;
pub mod luding;
pub mod sintering;
pub mod sintering_tables;

pub use hertz::{Hertz, HertzParams};
pub use linear::{LinearDamping, LinearParams, LinearSpringDashpot};
pub use luding::{LudingHysteretic, LudingParams};
pub use sintering::{SinteringLuding, SinteringParams};

use super::context::ContactContext;
use super::param::ParamError;
use super::real::Real;
use super::PairProperties;
use crate::dimension::Dimension;
use crate::material::Elastic;

/// A normal force law, evaluated in the floating-point type `Real` (f64 or f32).
pub trait NormalForce: Send + Sync {
    /// The type the law computes in.
    type Real: Real;
    /// Per-contact state the law keeps while a contact lasts (`()` for a memoryless law).
    type History: crate::contact::History;

    /// The normal force f_n [N] at overlap δ and approach speed δ̇. Called while δ > 0, and for a
    /// law with a [`range`](Self::range) while δ > −range.
    fn force(
        &self,
        pair: &PairProperties<Self::Real>,
        overlap: Self::Real,
        approach_speed: Self::Real,
        context: &ContactContext<'_>,
        history: &mut Self::History,
    ) -> Self::Real;

    /// The gap [m] up to which the law acts before the bodies touch (adhesion at a distance);
    /// 0 for a contact law. The neighbour list reaches this far beyond contact, and a contact's
    /// history lives until the gap exceeds it.
    #[inline(always)]
    fn range(&self) -> f64 {
        0.0
    }

    /// The history as seen with the pair's two bodies swapped (a ↔ b, n → −n). Scalar histories
    /// such as δ_max stay as they are; a vector measured from a to b changes sign.
    fn swap_bodies(history: &mut Self::History);

    /// The signed normal load the Coulomb limits of the friction parts are measured on [N]: f_n
    /// unless the law measures it otherwise (Luding's adhesive law measures it from the adhesive
    /// branch, f_n + kc·δ). The limit takes its magnitude, or only its compressive part
    /// ([`crate::contact::select::FrictionLoad`]).
    #[inline(always)]
    fn friction_base(
        &self,
        normal_force: Self::Real,
        _overlap: Self::Real,
        _history: &Self::History,
    ) -> Self::Real {
        normal_force
    }

    /// The contact's current (k1, k̂2, kc) [N/m] where they change in time (sintering), for
    /// observers; `None` for a law whose stiffness is a parameter.
    #[inline(always)]
    fn contact_stiffness(_history: &Self::History) -> Option<[f64; 3]> {
        None
    }

    /// The elastic energy stored in a contact at overlap δ [J] (the work of the elastic part of
    /// the force from 0 to δ, on the loading branch for a hysteretic law).
    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64;

    /// The largest contact stiffness dF/dδ [N/m] this law reaches for the given pair at overlap δ,
    /// used for the stability limit and the time-step advice.
    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64;
}

/// The parameters of a normal law, as a case file gives them under `[contact.normal]`.
pub trait NormalParams {
    /// The model's name in a case file: `model = "…"`.
    const NAME: &'static str;

    /// The law these parameters make, in the floating-point type S.
    type Law<S: Real>: NormalForce<Real = S> + 'static;

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ParamError>;

    /// Whether the total normal force is clamped at zero (no attractive force).
    fn limit_force(&self) -> bool;

    /// Whether the law needs the elastic constants (E, ν) of every contact partner.
    fn needs_moduli(&self) -> bool {
        false
    }

    /// `Ok` when the law is defined in this dimension, or why not.
    fn check_dimension(&self, _dimension: Dimension) -> Result<(), String> {
        Ok(())
    }

    /// The law, for contact partners with these elastic constants: the materials, then the
    /// walls ([`Elastic::RIGID`] for a rigid wall; `None` where a material gives no E or ν).
    fn build<S: Real>(&self, elastic: &[Option<Elastic>]) -> Result<Self::Law<S>, String>;
}
