//! Symplectic (semi-implicit) Euler: v_{n+1} = v_n + Δt·F_n/m, x_{n+1} = x_n + Δt·v_{n+1}; the
//! same for ω. One pass over the particles per step instead of velocity Verlet's two, first
//! order in Δt. The forces at x_{n+1} see v_{n+1}.

use super::{Integrator, KickReport};
use crate::state::ParticleState;
use crate::Vec3;
use rayon::prelude::*;

const MIN_CHUNK: usize = 1024;

/// Symplectic Euler as an [`Integrator`]: everything happens before the forces.
#[derive(Clone, Copy, Debug, Default)]
pub struct SymplecticEuler;

impl Integrator for SymplecticEuler {
    fn before_forces(&mut self, s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64 {
        kick_drift(s, dt, reference)
    }

    fn after_forces(&mut self, s: &mut ParticleState, _dt: f64) -> KickReport {
        report(s)
    }
}

/// The kick and drift; returns the largest squared displacement since `reference`.
pub fn kick_drift(s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64 {
    let full = reference.len() == s.len();
    s.position
        .par_iter_mut()
        .zip(s.velocity.par_iter_mut())
        .zip(s.angular_velocity.par_iter_mut())
        .zip(s.force.par_iter())
        .zip(s.torque.par_iter())
        .zip(s.mass.par_iter())
        .zip(s.inertia.par_iter())
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .map(|(k, ((((((x, v), w), f), t), m), i))| {
            *v += (dt / m) * f;
            *w += (dt / i) * t;
            *x += dt * *v;
            if full {
                (*x - reference[k]).norm_squared()
            } else {
                f64::INFINITY
            }
        })
        .reduce(|| 0.0, f64::max)
}

/// After the forces: nothing to integrate; the finiteness check and the momentum.
pub fn report(s: &ParticleState) -> KickReport {
    s.position
        .par_iter()
        .zip(s.velocity.par_iter())
        .zip(s.angular_velocity.par_iter())
        .zip(s.mass.par_iter())
        .with_min_len(MIN_CHUNK)
        .map(|(((x, v), w), m)| KickReport::of(x, v, w, *m))
        .reduce(KickReport::identity, KickReport::merge)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleInit;

    /// Under a constant force the position error is ½·a·Δt·t: first order.
    #[test]
    fn constant_force_is_first_order_in_position() {
        let run = |dt: f64| {
            let mut s = ParticleState::default();
            s.push_sphere(ParticleInit {
                position: Vec3::zeros(),
                velocity: Vec3::zeros(),
                angular_velocity: Vec3::zeros(),
                radius: 0.1,
                density: 1000.0,
                material: 0,
            });
            s.force[0] = Vec3::new(s.mass[0], 0.0, 0.0);
            for _ in 0..(1.0 / dt).round() as usize {
                kick_drift(&mut s, dt, &[]);
            }
            s.position[0].x - 0.5
        };
        let (e1, e2) = (run(1e-2), run(5e-3));
        assert!((e1 - 0.5 * 1e-2).abs() < 1e-12, "{e1}");
        assert!((e1 / e2 - 2.0).abs() < 1e-9);
        assert!(report(&ParticleState::default()).finite);
    }
}
