//! Normal contact forces, one law per file.
//!
//! A normal law returns the scalar normal force f_n [N], positive when repulsive, from the
//! overlap δ, the approach speed δ̇ and the pair's properties. The force on body a is −f_n·n.

pub mod hertz;
pub mod linear;
pub mod luding;

pub use hertz::Hertz;
pub use linear::LinearSpringDashpot;
pub use luding::LudingHysteretic;

use super::PairProperties;
use crate::real::Real;
use nalgebra::ComplexField;

/// A normal force law, evaluated in the floating-point type `Real` (f64 or f32).
pub trait NormalForce: Send + Sync {
    /// The type the law computes in.
    type Real: Real;
    /// Per-contact state the law keeps while a contact lasts (`()` for a memoryless law).
    type History: Copy + Default + Send + Sync + std::fmt::Debug + 'static;

    /// The normal force f_n [N] for overlap δ > 0 and approach speed δ̇.
    fn force(
        &self,
        pair: &PairProperties<Self::Real>,
        overlap: Self::Real,
        approach_speed: Self::Real,
        history: &mut Self::History,
    ) -> Self::Real;

    /// The normal load of the Coulomb limits of the friction parts [N]: |f_n| unless the law
    /// measures it otherwise (Luding's adhesive law measures it from the adhesive branch).
    #[inline(always)]
    fn friction_load(&self, normal_force: Self::Real, _overlap: Self::Real) -> Self::Real {
        normal_force.abs()
    }

    /// The elastic energy stored in a contact at overlap δ [J] (the work of the elastic part of
    /// the force from 0 to δ, on the loading branch for a hysteretic law).
    fn elastic_energy(&self, pair: &PairProperties, overlap: f64) -> f64;

    /// The largest contact stiffness dF/dδ [N/m] this law reaches for the given pair at overlap δ,
    /// used for the stability limit and the time-step advice.
    fn stiffness(&self, pair: &PairProperties, overlap: f64) -> f64;
}
