//! Mechanical energies of the particles.
//!
//! E_kin = Σ ½·m·v² + ½·I·ω², E_grav = −Σ m·g·x (zero at the origin).

use crate::state::ParticleState;
use crate::Vec3;
use rayon::prelude::*;

/// Kinetic energy, translational plus rotational [J].
pub fn kinetic(s: &ParticleState) -> f64 {
    s.translational_energy() + s.rotational_energy()
}

/// Gravitational potential energy −Σ m·g·x [J].
pub fn gravitational(s: &ParticleState, gravity: &Vec3) -> f64 {
    -s.mass
        .par_iter()
        .zip(s.position.par_iter())
        .map(|(m, x)| m * gravity.dot(x))
        .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleInit;

    #[test]
    fn energy_of_a_raised_moving_sphere() {
        let mut s = ParticleState::default();
        s.push_sphere(ParticleInit {
            position: Vec3::new(0.0, 0.0, 2.0),
            velocity: Vec3::new(3.0, 0.0, 0.0),
            angular_velocity: Vec3::zeros(),
            radius: 0.1,
            density: 1000.0,
            material: 0,
        });
        let m = s.mass[0];
        let g = Vec3::new(0.0, 0.0, -9.81);
        assert!((kinetic(&s) - 4.5 * m).abs() < 1e-12);
        assert!((gravitational(&s, &g) - m * 9.81 * 2.0).abs() < 1e-12);
    }
}
