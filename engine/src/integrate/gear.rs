//! Gear's fifth-value predictor–corrector for second-order equations (Gear 1971; Allen &
//! Tildesley, Computer Simulation of Liquids, §3.2), for translation and rotation.
//!
//! With the scaled derivatives r0 = x, r1 = Δt·v, r2 = Δt²/2·a, r3 = Δt³/6·ȧ, r4 = Δt⁴/24·ä:
//! 1. predict with the Taylor (Pascal-triangle) matrix;
//! 2. evaluate the force at the predicted x and v;
//! 3. correct every r_i by α_i·Δr2, Δr2 = Δt²/2·(F/m − a_pred), with
//!    α = (19/120, 3/4, 1, 1/2, 1/12).
//!
//! Fourth order for smooth forces; a contact's force is not smooth at its start and end, so a
//! DEM collision does not reach that order (Kruggel-Emden et al. 2008; physics.md §5).

use super::{symplectic_euler, Integrator, KickReport};
use crate::state::{permute, ParticleState};
use crate::Vec3;

const ALPHA: [f64; 5] = [19.0 / 120.0, 0.75, 1.0, 0.5, 1.0 / 12.0];

/// The higher scaled derivatives the predictor carries, for translation and rotation.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct GearState {
    /// r2, r3, r4 of the position, and of the rotation (of ω: r1 = Δt·ω, so the rotation keeps
    /// r2.. of the angle's series).
    pub x: [Vec<Vec3>; 3],
    pub w: [Vec<Vec3>; 3],
    initialised: bool,
}

impl GearState {
    /// Starts from the forces at t = 0: r2 = Δt²/2·F/m, and zero higher derivatives.
    fn init(&mut self, s: &ParticleState, dt: f64) {
        let n = s.len();
        let h2 = 0.5 * dt * dt;
        self.x[0] = (0..n).map(|i| h2 / s.mass[i] * s.force[i]).collect();
        self.w[0] = (0..n).map(|i| h2 / s.inertia[i] * s.torque[i]).collect();
        for k in 1..3 {
            self.x[k] = vec![Vec3::zeros(); n];
            self.w[k] = vec![Vec3::zeros(); n];
        }
        self.initialised = true;
    }

    /// The predictor. Returns the largest squared displacement since `reference`.
    pub fn predict(&mut self, s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64 {
        if !self.initialised {
            self.init(s, dt);
        }
        let mut moved = 0.0f64;
        for i in 0..s.len() {
            let [r2, r3, r4] = [self.x[0][i], self.x[1][i], self.x[2][i]];
            let r1 = dt * s.velocity[i];
            s.position[i] += r1 + r2 + r3 + r4;
            s.velocity[i] = (r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4) / dt;
            self.x[0][i] = r2 + 3.0 * r3 + 6.0 * r4;
            self.x[1][i] = r3 + 4.0 * r4;
            let [q2, q3, q4] = [self.w[0][i], self.w[1][i], self.w[2][i]];
            let q1 = dt * s.angular_velocity[i];
            s.angular_velocity[i] = (q1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4) / dt;
            self.w[0][i] = q2 + 3.0 * q3 + 6.0 * q4;
            self.w[1][i] = q3 + 4.0 * q4;
            if let Some(x0) = reference.get(i) {
                moved = moved.max((s.position[i] - x0).norm_squared());
            } else {
                moved = f64::INFINITY;
            }
        }
        moved
    }

    /// The corrector, after the forces at the predicted state.
    pub fn correct(&mut self, s: &mut ParticleState, dt: f64) {
        let h2 = 0.5 * dt * dt;
        for i in 0..s.len() {
            let d = h2 / s.mass[i] * s.force[i] - self.x[0][i];
            s.position[i] += ALPHA[0] * d;
            s.velocity[i] += ALPHA[1] * d / dt;
            self.x[0][i] += ALPHA[2] * d;
            self.x[1][i] += ALPHA[3] * d;
            self.x[2][i] += ALPHA[4] * d;
            let e = h2 / s.inertia[i] * s.torque[i] - self.w[0][i];
            s.angular_velocity[i] += ALPHA[1] * e / dt;
            self.w[0][i] += ALPHA[2] * e;
            self.w[1][i] += ALPHA[3] * e;
            self.w[2][i] += ALPHA[4] * e;
        }
    }
}

impl Integrator for GearState {
    fn before_forces(&mut self, s: &mut ParticleState, dt: f64, reference: &[Vec3]) -> f64 {
        self.predict(s, dt, reference)
    }

    fn after_forces(&mut self, s: &mut ParticleState, dt: f64) -> KickReport {
        self.correct(s, dt);
        symplectic_euler::report(s)
    }

    fn permute(&mut self, order: &[usize]) {
        if self.initialised {
            for v in self.x.iter_mut().chain(self.w.iter_mut()) {
                permute(v, order);
            }
        }
    }

    fn saved(&self) -> Option<GearState> {
        Some(self.clone())
    }

    fn restore(&mut self, state: GearState) {
        *self = state;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleInit;

    /// A harmonic oscillator x'' = −x over one period: Gear's error is orders of magnitude
    /// below velocity Verlet's (≈ (ω·Δt)²·2π/24 ≈ 1e-4 at Δt = 0.02), and shrinks with Δt. (The
    /// start from zero higher derivatives limits the observed order.)
    #[test]
    fn harmonic_oscillator_converges_at_high_order() {
        let run = |dt: f64| {
            let mut s = ParticleState::default();
            s.push_sphere(ParticleInit {
                position: Vec3::new(1.0, 0.0, 0.0),
                velocity: Vec3::zeros(),
                angular_velocity: Vec3::zeros(),
                radius: 0.1,
                density: 1000.0,
                material: 0,
            });
            let m = s.mass[0];
            s.force[0] = -m * s.position[0];
            let mut g = GearState::default();
            let steps = (2.0 * std::f64::consts::PI / dt).round() as usize;
            for _ in 0..steps {
                g.predict(&mut s, dt, &[]);
                s.force[0] = -m * s.position[0];
                g.correct(&mut s, dt);
            }
            let t = steps as f64 * dt;
            (s.position[0].x - t.cos()).abs()
        };
        let (e1, e2) = (run(2e-2), run(1e-2));
        assert!(e1 < 1e-8, "{e1}");
        assert!(e2 < e1 / 3.0, "{e1} {e2}");
    }
}
