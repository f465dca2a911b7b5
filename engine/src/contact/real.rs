//! The floating-point type of the contact laws: f64 (the default) or f32.
//!
//! Positions, velocities and the time integration stay in f64. A scene that selects f32 gets its
//! contact laws evaluated in f32: the kinematics of each contact (normal, overlap, relative
//! velocities), already computed in f64 from the positions, are rounded to f32, the law and its
//! history (tangential springs, δ_max) run in f32, and the force is widened back to f64 for the
//! sums over particles. So f32 costs accuracy only in the force law (relative round-off ~6e-8
//! per evaluation), never in the positions, and halves the memory of the per-contact history.

use crate::contact::law::ContactForce;
use crate::contact::{ContactKinematics, PairProperties};
use nalgebra::{RealField, Vector3};

/// A floating-point type the contact laws can run in: plain data, as a contact's history is
/// ([`crate::contact::History`]), since a history holds numbers of this type.
pub trait Real: RealField + crate::contact::History {
    /// The number, rounded to this type.
    fn of(x: f64) -> Self;
    /// The number, widened to f64.
    fn wide(self) -> f64;
    /// A contact's kinematics and pair in this type, and a force back in f64: plain copies for
    /// f64 (so the default path costs nothing), roundings for f32.
    fn kinematics(k: &ContactKinematics<f64>) -> ContactKinematics<Self>;
    fn pair(p: &PairProperties<f64>) -> PairProperties<Self>;
    fn widen(f: ContactForce<Self>) -> ContactForce<f64>;
}

impl Real for f64 {
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn wide(self) -> f64 {
        self
    }
    #[inline(always)]
    fn kinematics(k: &ContactKinematics<f64>) -> ContactKinematics<f64> {
        *k
    }
    #[inline(always)]
    fn pair(p: &PairProperties<f64>) -> PairProperties<f64> {
        *p
    }
    #[inline(always)]
    fn widen(f: ContactForce<f64>) -> ContactForce<f64> {
        f
    }
}

impl Real for f32 {
    #[inline(always)]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn wide(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn kinematics(k: &ContactKinematics<f64>) -> ContactKinematics<f32> {
        k.cast()
    }
    #[inline(always)]
    fn pair(p: &PairProperties<f64>) -> PairProperties<f32> {
        p.cast()
    }
    #[inline(always)]
    fn widen(f: ContactForce<f32>) -> ContactForce<f64> {
        f.wide()
    }
}

/// A vector rounded or widened component-wise.
#[inline(always)]
pub fn cast3<A: Real, B: Real>(v: &Vector3<A>) -> Vector3<B> {
    Vector3::new(B::of(v.x.wide()), B::of(v.y.wide()), B::of(v.z.wide()))
}

/// The precision of the contact laws of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    #[default]
    F64,
    F32,
}
