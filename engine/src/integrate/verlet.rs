//! Velocity Verlet for translation and rotation, in the form LIGGGHTS and LAMMPS use
//! (`fix nve/sphere`).
//!
//! One step from t_n to t_{n+1} = t_n + Δt:
//! 1. half kick and drift: v_{n+½} = v_n + (Δt/2)·F_n/m, ω_{n+½} = ω_n + (Δt/2)·T_n/I,
//!    x_{n+1} = x_n + Δt·v_{n+½};
//! 2. forces F_{n+1}, T_{n+1} at the new positions x_{n+1};
//! 3. half kick: v_{n+1} = v_{n+½} + (Δt/2)·F_{n+1}/m, and the same for ω.
//!
//! **Which velocity the dashpot sees.** Step 2 runs between the two half kicks, so every
//! velocity-dependent force (the dashpots) sees the half-step velocity v_{n+½} together with the
//! positions x_{n+1}. LIGGGHTS and LAMMPS do the same (liggghts-lammps.md §5: "the force printed
//! at step n is the force evaluated at x(n), with v(n−½) in the damping term"), so the engine
//! matches them to round-off. The price is that a damped contact is integrated to first order
//! in Δt: the measured restitution converges as O(η·Δt), while an undamped contact converges as
//! O(Δt²).

use super::{Integrator, KickReport};
use crate::state::ParticleState;
use crate::Vec3;
use rayon::prelude::*;

/// Arrays shorter than this are not split across threads.
const MIN_CHUNK: usize = 1024;

/// Velocity Verlet as an [`Integrator`].
#[derive(Clone, Copy, Debug, Default)]
pub struct VelocityVerlet;

impl Integrator for VelocityVerlet {
    fn before_forces(&mut self, s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64 {
        kick_drift(s, dt, reference)
    }

    fn after_forces(&mut self, s: &mut ParticleState, dt: f64) -> KickReport {
        kick(s, dt)
    }

    fn fused_half_kick(&self) -> bool {
        true
    }

    fn fused_drift(&self) -> bool {
        true
    }
}

/// One particle's half kick: v + (h/m)·F and ω + (h/I)·T, with h = Δt/2. The passes that kick
/// (here, and the particle pass that fuses both kicks, `simulation::forces`) all call it, so that
/// each gives the same bits.
#[inline(always)]
pub fn half_kick(v: &Vec3, w: &Vec3, f: &Vec3, t: &Vec3, m: f64, i: f64, h: f64) -> (Vec3, Vec3) {
    (v + (h / m) * f, w + (h / i) * t)
}

/// Step 1: the first half kick and the drift. Returns the largest squared displacement since
/// `reference` (the positions of the last neighbour-list build), or infinity when `reference`
/// does not match, so that the rebuild test costs no extra pass over the particles.
pub fn kick_drift(s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64 {
    let h = 0.5 * dt;
    if reference.len() != s.len() {
        for k in 0..s.len() {
            let (v, w) = (&s.velocity[k], &s.angular_velocity[k]);
            let (f, t) = (&s.force[k], &s.torque[k]);
            (s.velocity[k], s.angular_velocity[k]) =
                half_kick(v, w, f, t, s.mass[k], s.inertia[k], h);
            s.position[k] += dt * s.velocity[k];
        }
        return f64::INFINITY;
    }
    s.position
        .par_iter_mut()
        .zip(s.velocity.par_iter_mut())
        .zip(s.angular_velocity.par_iter_mut())
        .zip(s.force.par_iter())
        .zip(s.torque.par_iter())
        .zip(s.mass.par_iter())
        .zip(s.inertia.par_iter())
        .zip(reference.par_iter())
        .with_min_len(MIN_CHUNK)
        .map(|(((((((x, v), w), f), t), m), i), x0)| {
            // In locals, each stored once (a value read back from a store in two parts stalls).
            let (vn, wn) = half_kick(v, w, f, t, *m, *i, h);
            let xn = *x + dt * vn;
            (*v, *w, *x) = (vn, wn, xn);
            (xn - x0).norm_squared()
        })
        .reduce(|| 0.0, f64::max)
}

/// Step 3: the second half kick. Reports non-finite state and the total momentum in the same
/// pass.
pub fn kick(s: &mut ParticleState, dt: f64) -> KickReport {
    let h = 0.5 * dt;
    s.velocity
        .par_iter_mut()
        .zip(s.angular_velocity.par_iter_mut())
        .zip(s.force.par_iter())
        .zip(s.torque.par_iter())
        .zip(s.mass.par_iter())
        .zip(s.inertia.par_iter())
        .zip(s.position.par_iter())
        .with_min_len(MIN_CHUNK)
        .map(|((((((v, w), f), t), m), i), x)| {
            let (vn, wn) = half_kick(v, w, f, t, *m, *i, h);
            *v = vn;
            *w = wn;
            KickReport::of(x, &vn, &wn, *m)
        })
        .reduce(KickReport::identity, KickReport::merge)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleInit;

    /// Under a constant force velocity Verlet is exact: x = x0 + v0 t + ½ a t².
    #[test]
    fn constant_force_is_integrated_exactly() {
        let mut s = ParticleState::default();
        s.push_sphere(ParticleInit {
            position: Vec3::zeros(),
            velocity: Vec3::new(1.0, 0.0, 0.0),
            angular_velocity: Vec3::zeros(),
            radius: 0.1,
            density: 1000.0,
            material: 0,
        });
        let m = s.mass[0];
        let a = Vec3::new(0.0, 0.0, -9.81);
        s.force[0] = m * a;
        s.torque[0] = Vec3::new(0.0, 0.0, s.inertia[0] * 2.0);
        let dt = 1.0e-3;
        let x0 = s.position.clone();
        let mut moved = 0.0;
        for _ in 0..1000 {
            moved = kick_drift(&mut s, dt, &x0);
            assert!(kick(&mut s, dt).finite);
        }
        let t = 1.0;
        let x = Vec3::new(1.0, 0.0, 0.0) * t + 0.5 * a * t * t;
        assert!((s.position[0] - x).norm() < 1e-12);
        assert!((s.angular_velocity[0].z - 2.0).abs() < 1e-12);
        assert!((moved - x.norm_squared()).abs() < 1e-12);
        s.velocity[0].x = f64::NAN;
        assert!(!kick(&mut s, dt).finite);
    }
}
