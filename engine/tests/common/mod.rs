//! Helpers shared by the engine's integration tests.

#![allow(dead_code)]

use engine::state::{ParticleInit, ParticleState};
use engine::Vec3;

/// A column of `count` = [nx, ny, nz] polydisperse spheres (radius 0.4–0.5 mm, 2000 kg/m³) on
/// a lattice of 1.05 mm from (0.6 mm, 0.6 mm, 0.6 mm), with random velocities of up to
/// ±0.2 m/s per component, and random spins of up to `spin` rad/s where given; drawn from a
/// fixed generator seeded with `seed`, so that a test's scene is the same on every run.
pub fn sphere_column(count: [usize; 3], seed: u64, spin: Option<f64>) -> ParticleState {
    let mut particles = ParticleState::default();
    let mut state = seed;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..count[2] {
        for j in 0..count[1] {
            for i in 0..count[0] {
                let position =
                    Vec3::new(i as f64, j as f64, k as f64) * 1.05e-3 + Vec3::repeat(6.0e-4);
                let velocity = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 0.4;
                let angular_velocity = match spin {
                    Some(w) => Vec3::new(rnd(), rnd(), rnd()) * w,
                    None => Vec3::zeros(),
                };
                particles.push_sphere(ParticleInit {
                    position,
                    velocity,
                    angular_velocity,
                    radius: 4.0e-4 + 1.0e-4 * rnd(),
                    density: 2000.0,
                    material: 0,
                });
            }
        }
    }
    particles
}
