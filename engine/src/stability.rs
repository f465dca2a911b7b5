//! Detection of runs that go unstable.
//!
//! A run stops with an [`Instability`] when a position, velocity or force stops being finite,
//! when an overlap exceeds a sane fraction of the smaller radius, or when the mechanical energy
//! (kinetic plus gravitational) grows beyond what the scene could ever release. Each diagnostic
//! names the step, the particles and the likely cause.

use std::fmt;

/// The partner of a particle in a contact.
#[derive(Clone, Debug, PartialEq)]
pub enum Partner {
    Particle(usize),
    Wall(String),
}

impl fmt::Display for Partner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Partner::Particle(j) => write!(f, "particle {j}"),
            Partner::Wall(name) => write!(f, "wall '{name}'"),
        }
    }
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Instability {
    /// A position, velocity or force of a particle is NaN or infinite.
    NonFinite { step: u64, particle: usize },
    /// An overlap beyond the allowed fraction of the smaller radius.
    ExcessiveOverlap {
        step: u64,
        particle: usize,
        partner: Partner,
        /// δ / min(r) [-].
        fraction: f64,
        limit: f64,
    },
    /// The kinetic plus gravitational energy grew beyond the bound.
    EnergyGrowth {
        step: u64,
        energy: f64,
        bound: f64,
        /// The particle with the largest kinetic energy.
        particle: usize,
    },
}

impl Instability {
    /// The particle the diagnostic names first (by its id).
    pub fn particle(&self) -> usize {
        match self {
            Instability::NonFinite { particle, .. }
            | Instability::ExcessiveOverlap { particle, .. }
            | Instability::EnergyGrowth { particle, .. } => *particle,
        }
    }

    /// The step at which the instability was detected.
    pub fn step(&self) -> u64 {
        match self {
            Instability::NonFinite { step, .. }
            | Instability::ExcessiveOverlap { step, .. }
            | Instability::EnergyGrowth { step, .. } => *step,
        }
    }
}

impl fmt::Display for Instability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Instability::NonFinite { step, particle } => write!(
                f,
                "unstable at step {step}: particle {particle} has a non-finite position, velocity \
                 or force; likely cause: a time step too large for the stiffest contact"
            ),
            Instability::ExcessiveOverlap {
                step,
                particle,
                partner,
                fraction,
                limit,
            } => write!(
                f,
                "unstable at step {step}: particle {particle} and {partner} overlap by {:.3} of \
                 the smaller radius (limit {limit}); likely cause: a time step too large, a \
                 stiffness too low for the impact speed, or overlapping initial positions",
                fraction
            ),
            Instability::EnergyGrowth {
                step,
                energy,
                bound,
                particle,
            } => write!(
                f,
                "unstable at step {step}: the kinetic plus gravitational energy {energy:.6e} J \
                 exceeds the bound {bound:.6e} J (fastest: particle {particle}); likely cause: a \
                 time step too large for the stiffest contact"
            ),
        }
    }
}

impl std::error::Error for Instability {}
