//! Time integration, chosen once per run: velocity Verlet (the default, as LIGGGHTS and LAMMPS),
//! symplectic Euler (one pass, first order) and Gear's predictor–corrector (higher order for
//! smooth forces).
//!
//! Each is an [`Integrator`]: a pass before the force evaluation and a pass after it. The run
//! makes its integrator once ([`IntegratorKind::make`]) and calls it through one pointer per
//! pass, never per particle.

pub mod gear;
pub mod symplectic_euler;
pub mod verlet;

use crate::state::ParticleState;
use crate::Vec3;

/// The integrators a scene can select.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IntegratorKind {
    #[default]
    VelocityVerlet,
    SymplecticEuler,
    Gear,
}

impl IntegratorKind {
    /// A fresh integrator of this kind.
    pub fn make(self) -> Box<dyn Integrator> {
        match self {
            IntegratorKind::VelocityVerlet => Box::new(verlet::VelocityVerlet),
            IntegratorKind::SymplecticEuler => Box::new(symplectic_euler::SymplecticEuler),
            IntegratorKind::Gear => Box::<gear::GearState>::default(),
        }
    }
}

/// One time-integration scheme.
pub trait Integrator: Send {
    /// The pass before the forces: moves the particles to t + Δt. Returns the largest squared
    /// displacement since `reference` (the positions of the last neighbour-list build), or
    /// infinity when `reference` does not match the particles.
    fn before_forces(&mut self, s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64;

    /// The pass after the forces at the new positions; reports non-finite state and the
    /// momentum.
    fn after_forces(&mut self, s: &mut ParticleState, dt: f64) -> KickReport;

    /// Whether [`after_forces`](Self::after_forces) is velocity Verlet's second half kick,
    /// v += (Δt/2)·F/m and ω += (Δt/2)·T/I for each particle on its own. The force pass then
    /// kicks each particle as soon as its force is summed, and `after_forces` is not called:
    /// one pass over the particles fewer, the same numbers.
    fn fused_half_kick(&self) -> bool {
        false
    }

    /// Whether [`before_forces`](Self::before_forces) is velocity Verlet's first half kick and
    /// drift, v += (Δt/2)·F/m, ω += (Δt/2)·T/I, x += Δt·v for each particle on its own (and
    /// [`fused_half_kick`](Self::fused_half_kick) holds). A run may then do it inside the last
    /// step's force pass, right after that particle's second half kick: the same numbers.
    fn fused_drift(&self) -> bool {
        false
    }

    /// Reorders the integrator's own per-particle state like the particles (see
    /// [`ParticleState::permute`]).
    fn permute(&mut self, _order: &[usize]) {}

    /// The integrator's own state beyond the particles', for a checkpoint: Gear's higher
    /// derivatives; `None` for a scheme that keeps none.
    fn saved(&self) -> Option<gear::GearState> {
        None
    }

    /// Takes back what [`saved`](Self::saved) gave.
    fn restore(&mut self, _state: gear::GearState) {}
}

/// What the pass after the forces saw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KickReport {
    /// Whether every position, velocity and angular velocity is finite.
    pub finite: bool,
    /// Total linear momentum Σ m·v after the pass [kg·m/s].
    pub momentum: Vec3,
}

/// Whether nine components are finite: their sum is, unless one is NaN or infinite (or the
/// numbers are near f64::MAX, which is unstable anyway). One branch instead of nine.
#[inline(always)]
pub fn all_finite(x: &Vec3, v: &Vec3, w: &Vec3) -> bool {
    (x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z).is_finite()
}

impl KickReport {
    /// The report of one particle at x with velocities v, ω and mass m.
    #[inline(always)]
    pub fn of(x: &Vec3, v: &Vec3, w: &Vec3, m: f64) -> Self {
        KickReport {
            finite: all_finite(x, v, w),
            momentum: m * *v,
        }
    }

    /// The report of no particles.
    pub fn identity() -> Self {
        KickReport {
            finite: true,
            momentum: Vec3::zeros(),
        }
    }

    /// Two reports combined.
    pub fn merge(a: Self, b: Self) -> Self {
        KickReport {
            finite: a.finite && b.finite,
            momentum: a.momentum + b.momentum,
        }
    }
}
