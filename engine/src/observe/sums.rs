//! The sums over the particles that a series row reads: the two kinetic energies and the first
//! moment of the mass,
//!
//! E_t = Σ ½ m |v|²,  E_r = Σ ½ I |ω|²,  M·x_cm = Σ m x,
//!
//! each summed in chunks of [`SUM_CHUNK`] consecutive particles (memory order), every chunk from
//! zero and the chunks in order. That is the order the particle pass visits them in, so the pass
//! can add them up right after its second half kick (`Observer::reads_sums`) and give the same
//! bits as [`ParticleSums::of`] on the state, on any thread count.
//!
//! ```
//! use engine::observe::ParticleSums;
//! use engine::state::{ParticleInit, ParticleState};
//! use engine::Vec3;
//!
//! let mut s = ParticleState::default();
//! s.push_sphere(ParticleInit {
//!     position: Vec3::new(0.0, 0.0, 2.0),
//!     velocity: Vec3::new(3.0, 0.0, 4.0),
//!     angular_velocity: Vec3::zeros(),
//!     radius: 0.5,
//!     density: 1000.0,
//!     material: 0,
//! });
//! let sums = ParticleSums::of(&s);
//! let m = s.mass[0];
//! assert_eq!(sums.translational_energy, 0.5 * m * 25.0);
//! assert_eq!(sums.mass_moment.z, m * 2.0);
//! assert_eq!(sums.rotational_energy, 0.0);
//! ```

use crate::state::ParticleState;
use crate::Vec3;

/// Particles per chunk of the sums: the particle pass's chunk.
pub const SUM_CHUNK: usize = 256;

/// Σ ½ m |v|², Σ ½ I |ω|² and Σ m x over the particles (see the module docs for the order).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ParticleSums {
    /// Σ ½ m |v|² [J].
    pub translational_energy: f64,
    /// Σ ½ I |ω|² [J].
    pub rotational_energy: f64,
    /// Σ m x [kg·m].
    pub mass_moment: Vec3,
}

impl ParticleSums {
    /// The sums over the current state.
    pub fn of(s: &ParticleState) -> Self {
        let mut total = ParticleSums::default();
        for start in (0..s.len()).step_by(SUM_CHUNK) {
            let mut chunk = ParticleSums::default();
            for i in start..(start + SUM_CHUNK).min(s.len()) {
                chunk.add(
                    s.mass[i],
                    s.inertia[i],
                    &s.position[i],
                    &s.velocity[i],
                    &s.angular_velocity[i],
                );
            }
            total.merge(&chunk);
        }
        total
    }

    /// Adds one particle to a chunk's sums.
    #[inline(always)]
    pub fn add(&mut self, m: f64, inertia: f64, x: &Vec3, v: &Vec3, w: &Vec3) {
        self.translational_energy += 0.5 * m * v.norm_squared();
        self.rotational_energy += 0.5 * inertia * w.norm_squared();
        self.mass_moment += m * x;
    }

    /// Adds the next chunk's sums.
    #[inline(always)]
    pub fn merge(&mut self, chunk: &ParticleSums) {
        self.translational_energy += chunk.translational_energy;
        self.rotational_energy += chunk.rotational_energy;
        self.mass_moment += chunk.mass_moment;
    }
}
