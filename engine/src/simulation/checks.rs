//! The diagnostics of a run that goes unstable, and the energy bound the run is held to.

use super::step::Simulation;
use crate::contact::{Law, PairProperties};
use crate::observe::{energy, WallContacts};
use crate::stability::{Instability, Partner};

impl<L: Law> Simulation<'_, L> {
    /// The elastic energy of every interacting contact's normal spring [J]: the pairs', the
    /// walls' and the meshes'.
    pub(super) fn elastic_energy(&self) -> f64 {
        let s = &self.state;
        let pairs: f64 = self
            .interacting_pairs()
            .map(|(k, r, _)| {
                let [a, b] = self.neighbors.pairs[k];
                let pair = PairProperties::of_particles(s, a as usize, b as usize);
                self.law.elastic_energy(&pair, r.overlap)
            })
            .sum();
        let walls: f64 = self
            .wall_contacts
            .iter()
            .flat_map(WallContacts::current)
            .map(|c| {
                let pair =
                    PairProperties::of_wall(s, c.particle as usize, &self.walls[c.wall as usize]);
                self.law.elastic_energy(&pair, c.result.overlap)
            })
            .sum();
        let meshes: f64 = self
            .mesh_chunks
            .iter()
            .flat_map(|c| &c.new)
            .map(|c| {
                let mesh = &self.scene.meshes[c.mesh as usize];
                let pair = PairProperties::of_mesh(s, c.index as usize, mesh);
                self.law.elastic_energy(&pair, c.overlap)
            })
            .sum();
        pairs + walls + meshes
    }

    /// The diagnostic for a non-finite state: the first such particle.
    pub(super) fn non_finite(&self) -> Instability {
        let s = &self.state;
        let particle = (0..s.len())
            .find(|&i| {
                let all = s.position[i]
                    .iter()
                    .chain(s.velocity[i].iter())
                    .chain(s.angular_velocity[i].iter());
                !all.into_iter().all(|c| c.is_finite())
            })
            .unwrap_or(0);
        Instability::NonFinite {
            step: self.step,
            particle: self.id_of(particle),
        }
    }

    /// The diagnostic for an excessive overlap: the worst contact.
    pub(super) fn excessive_overlap(&self) -> Instability {
        let limit = self.scene.max_overlap_fraction;
        let r = &self.state.radius;
        let mut worst = (f64::NEG_INFINITY, 0, Partner::Particle(0));
        for (k, res, _) in self.interacting_pairs() {
            let [a, b] = self.neighbors.pairs[k];
            let (a, b) = (a as usize, b as usize);
            let fraction = res.overlap / r[a].min(r[b]);
            if fraction > worst.0 || fraction.is_nan() {
                worst = (fraction, self.id_of(a), Partner::Particle(self.id_of(b)));
            }
        }
        for c in self.wall_contacts.iter().flat_map(WallContacts::current) {
            let i = c.particle as usize;
            let fraction = c.result.overlap / r[i];
            if fraction > worst.0 {
                let wall = self.walls[c.wall as usize].name.clone();
                worst = (fraction, self.id_of(i), Partner::Wall(wall));
            }
        }
        Instability::ExcessiveOverlap {
            step: self.step,
            particle: worst.1,
            partner: worst.2,
            fraction: worst.0,
            limit,
        }
    }

    /// The scene's index of the particle now at index i (its id).
    fn id_of(&self, i: usize) -> usize {
        self.state.id.get(i).map_or(i, |&id| id as usize)
    }

    fn mechanical_energy(&self) -> f64 {
        let gravity = &self.scene.gravity;
        let potential = match &self.scene.periodic {
            // From the unwrapped positions: a wrap is no fall.
            Some(b) => -self
                .state
                .mass
                .iter()
                .zip(&self.state.position)
                .zip(&self.image)
                .map(|((m, x), image)| m * gravity.dot(&b.unwrapped(x, image)))
                .sum::<f64>(),
            None => energy::gravitational(&self.state, gravity),
        };
        energy::kinetic(&self.state) + potential
    }

    /// Whether gravity pulls along a periodic axis: a chute, whose particles may fall without
    /// end, so the energy bound below does not apply.
    fn falls_without_end(&self) -> bool {
        self.scene
            .periodic
            .is_some_and(|b| (0..3).any(|k| b.periodic[k] && self.scene.gravity[k] != 0.0))
    }

    /// The energy a run may release at most: the initial kinetic energy, the elastic energy of
    /// initial overlaps (bounded by Σ f_n·δ), and the work gravity can do across the scene's
    /// extent (particles and wall points).
    pub(super) fn init_energy_budget(&mut self) {
        self.energy0 = self.mechanical_energy();
        let elastic: f64 = self
            .interacting_pairs()
            .map(|(_, r, _)| r)
            .chain(
                self.wall_contacts
                    .iter()
                    .flat_map(WallContacts::current)
                    .map(|c| &c.result),
            )
            .map(|r| (r.normal_force * r.overlap).abs())
            .sum();
        // At the start the state and the walls are the scene's own.
        let extent = self.scene.extent();
        let total_mass: f64 = self.state.mass.iter().sum();
        self.energy_budget = energy::kinetic(&self.state)
            + elastic
            + total_mass * self.scene.gravity.norm() * extent;
    }

    pub(super) fn check_energy(&self) -> Result<(), Instability> {
        if self.falls_without_end() {
            return Ok(());
        }
        let e = self.mechanical_energy();
        let bound = self.energy0
            + self.wall_work.max(0.0)
            + 2.0 * self.energy_budget
            + 1e-12 * self.energy0.abs();
        if e > bound {
            let particle = (0..self.state.len())
                .max_by(|&i, &j| {
                    let ki = self.state.mass[i] * self.state.velocity[i].norm_squared();
                    let kj = self.state.mass[j] * self.state.velocity[j].norm_squared();
                    ki.total_cmp(&kj)
                })
                .unwrap_or(0);
            return Err(Instability::EnergyGrowth {
                step: self.step,
                energy: e,
                bound,
                particle: self.id_of(particle),
            });
        }
        Ok(())
    }
}
