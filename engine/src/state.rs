//! Particle state as structure-of-arrays.
//!
//! Each field is one contiguous array indexed by particle, so that the hot loops read only the
//! fields they need. Mass and moment of inertia are derived from the radius and the density of
//! the particle's material when a particle is added: m = ρ·(4/3)·π·r³ and I = (2/5)·m·r² for a
//! solid sphere, or m = ρ·π·r² and I = (1/2)·m·r² per unit thickness for a disc (2D).

use crate::Vec3;

/// The state of every particle in a scene.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ParticleState {
    /// A stable identifier per particle; contact history is keyed by it.
    pub id: Vec<u32>,
    /// Centre position x [m].
    pub position: Vec<Vec3>,
    /// Translational velocity v [m/s].
    pub velocity: Vec<Vec3>,
    /// Angular velocity ω [rad/s].
    pub angular_velocity: Vec<Vec3>,
    /// Total force F [N] from the last force evaluation (contacts, walls and gravity).
    pub force: Vec<Vec3>,
    /// Total torque T [N·m] from the last force evaluation.
    pub torque: Vec<Vec3>,
    /// Radius r [m].
    pub radius: Vec<f64>,
    /// Mass m [kg].
    pub mass: Vec<f64>,
    /// Moment of inertia I [kg·m²] about any axis through the centre.
    pub inertia: Vec<f64>,
    /// Index of the particle's material in the scene's material table.
    pub material: Vec<usize>,
    /// Temperature T [K] per particle, the field the contact laws see through their context;
    /// empty when the scene has none.
    pub temperature: Vec<f64>,
}

/// Reorders `v` so that its new element k is its old element `order[k]`.
pub fn permute<T: Clone>(v: &mut Vec<T>, order: &[usize]) {
    let old = std::mem::take(v);
    v.extend(order.iter().map(|&i| old[i].clone()));
}

/// Empties `v` and makes room for `n` elements. A vector too small is freed first and
/// allocated anew (a `reserve` would grow it to twice its old capacity, and hold the old block
/// while it copies): the neighbour list's arrays are the engine's largest, and its memory
/// figure is their peak. The new block holds `n` and a sixteenth more, so that a count that
/// wanders around its level (candidate pairs from one rebuild to the next) stops reallocating
/// once it has been near its highs: a soak's heap then stays flat.
pub fn make_room<T>(v: &mut Vec<T>, n: usize) {
    v.clear();
    if v.capacity() < n {
        *v = Vec::with_capacity(n + n / 16);
    }
}

/// Sets `v` to `n` copies of `value`, in room made by [`make_room`].
pub fn fit<T: Clone>(v: &mut Vec<T>, n: usize, value: T) {
    make_room(v, n);
    v.resize(n, value);
}

/// One particle as given by a caller, before it is stored in the arrays.
#[derive(Clone, Copy, Debug)]
pub struct ParticleInit {
    pub position: Vec3,
    pub velocity: Vec3,
    pub angular_velocity: Vec3,
    pub radius: f64,
    /// Material density ρ [kg/m³].
    pub density: f64,
    pub material: usize,
}

impl ParticleState {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends a solid sphere. Mass and inertia follow from its radius and density.
    pub fn push_sphere(&mut self, p: ParticleInit) {
        // Written out rather than through Dimension::particle_volume: this order of operations
        // keeps every mass, and so every trajectory, bit-identical to before.
        let mass = p.density * 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3);
        self.push(p, mass, 0.4 * mass * p.radius * p.radius);
    }

    /// Appends a disc of unit thickness (2D): m = ρ·π·r², I = m·r²/2.
    pub fn push_disc(&mut self, p: ParticleInit) {
        let mass = p.density * std::f64::consts::PI * p.radius * p.radius;
        self.push(p, mass, 0.5 * mass * p.radius * p.radius);
    }

    fn push(&mut self, p: ParticleInit, mass: f64, inertia: f64) {
        self.id.push(self.position.len() as u32);
        self.position.push(p.position);
        self.velocity.push(p.velocity);
        self.angular_velocity.push(p.angular_velocity);
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.radius.push(p.radius);
        self.mass.push(mass);
        self.inertia.push(inertia);
        self.material.push(p.material);
    }

    /// Reorders the particles: the new particle k is the old particle `order[k]`, ids and all.
    /// `order` must be a permutation of 0..len.
    pub fn permute(&mut self, order: &[usize]) {
        assert_eq!(order.len(), self.len(), "a permutation of every particle");
        permute(&mut self.id, order);
        permute(&mut self.position, order);
        permute(&mut self.velocity, order);
        permute(&mut self.angular_velocity, order);
        permute(&mut self.force, order);
        permute(&mut self.torque, order);
        permute(&mut self.radius, order);
        permute(&mut self.mass, order);
        permute(&mut self.inertia, order);
        permute(&mut self.material, order);
        if !self.temperature.is_empty() {
            permute(&mut self.temperature, order);
        }
    }

    /// Translational kinetic energy Σ ½ m v² [J].
    pub fn translational_energy(&self) -> f64 {
        self.mass
            .iter()
            .zip(&self.velocity)
            .map(|(m, v)| 0.5 * m * v.norm_squared())
            .sum()
    }

    /// Rotational kinetic energy Σ ½ I ω² [J].
    pub fn rotational_energy(&self) -> f64 {
        self.inertia
            .iter()
            .zip(&self.angular_velocity)
            .map(|(i, w)| 0.5 * i * w.norm_squared())
            .sum()
    }

    /// Total linear momentum Σ m v [kg·m/s].
    pub fn momentum(&self) -> Vec3 {
        self.mass
            .iter()
            .zip(&self.velocity)
            .fold(Vec3::zeros(), |acc, (m, v)| acc + *m * v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_mass_and_inertia_follow_from_radius_and_density() {
        let mut s = ParticleState::default();
        s.push_sphere(ParticleInit {
            position: Vec3::zeros(),
            velocity: Vec3::new(1.0, 0.0, 0.0),
            angular_velocity: Vec3::new(0.0, 0.0, 2.0),
            radius: 5.0e-4,
            density: 2000.0,
            material: 0,
        });
        // Reference mass of a 1 mm glass bead, as in the LIGGGHTS/LAMMPS decks.
        assert!((s.mass[0] - 1.0471975511965976e-6).abs() < 1e-20);
        assert!((s.inertia[0] - 0.4 * s.mass[0] * 2.5e-7).abs() < 1e-25);
        assert!((s.translational_energy() - 0.5 * s.mass[0]).abs() < 1e-20);
        assert!((s.rotational_energy() - 2.0 * s.inertia[0]).abs() < 1e-25);
    }

    #[test]
    fn a_permutation_moves_every_field_with_the_particle() {
        let mut s = ParticleState::default();
        for k in 0..3 {
            s.push_disc(ParticleInit {
                position: Vec3::new(k as f64, 0.0, 0.0),
                velocity: Vec3::zeros(),
                angular_velocity: Vec3::zeros(),
                radius: 0.1 * (k + 1) as f64,
                density: 1000.0,
                material: k,
            });
        }
        s.temperature = vec![300.0, 400.0, 500.0];
        s.permute(&[2, 0, 1]);
        assert_eq!(s.id, vec![2, 0, 1]);
        assert_eq!(s.material, vec![2, 0, 1]);
        assert_eq!(s.temperature, vec![500.0, 300.0, 400.0]);
        assert_eq!(s.position[0].x, 2.0);
        assert_eq!(s.radius[1], 0.1);
    }
}
