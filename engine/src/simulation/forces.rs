//! The force evaluation: a pass over the pairs, then a pass over the particles.
//!
//! 1. **Pairs**, in parallel over the Verlet list: the law's force and torques for each pair
//!    within the law's reach, or a reset history for a pair that is not.
//! 2. **Particles**, in parallel over fixed chunks of particles: gravity, the particle's pair
//!    results (through the incidence list, ordered by the partner's id) and its wall contacts.
//!    Every particle's sum is in an order fixed by ids, so the result depends neither on the
//!    threads nor on the particles' order in memory.
//!
//! The wall forces (which move stress-controlled walls) are summed over particles in id order:
//! each chunk logs its wall contacts, the logs are sorted by (id, wall), and the sum runs over
//! blocks of [`PARTICLE_CHUNK`] ids, each block from zero, the blocks in order (while particles
//! keep their ids' order this is exactly the chunk-by-chunk sum).

use super::step::Simulation;
use crate::contact::geometry::{sphere_sphere, sphere_wall, BodyState};
use crate::contact::{ContactContext, Law, PairProperties, StepContext};
use crate::observe::PairResult;
use crate::Vec3;
use rayon::prelude::*;

/// Particles per chunk of the particle pass.
pub(super) const PARTICLE_CHUNK: usize = 256;

/// What one chunk of the particle pass found besides the particles' forces.
#[derive(Clone, Debug, Default)]
pub(super) struct ChunkSums {
    contacts: usize,
    max_fraction: f64,
    /// (particle id, wall, force of the wall on the particle).
    walls: Vec<(u32, u32, Vec3)>,
}

/// max that lets a NaN win, so that a NaN overlap is reported.
#[inline(always)]
fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

impl<L: Law> Simulation<'_, L> {
    /// Evaluates all contact forces and the total force and torque on every particle.
    pub(super) fn compute_forces(&mut self) {
        // The field is lent to the context while the passes write the forces.
        let temperature = std::mem::take(&mut self.state.temperature);
        let step = StepContext {
            time: self.step as f64 * self.scene.dt,
            dt: self.scene.dt,
            temperature: &temperature,
        };
        let (pair_fraction, pair_contacts) = self.pair_pass(&step);
        self.particle_pass(&step);
        self.state.temperature = temperature;
        self.sum_wall_forces();
        let walls_contacts: usize = self.chunks.iter().map(|c| c.contacts).sum();
        let walls_fraction = self
            .chunks
            .iter()
            .fold(0.0, |m, c| max_nan(m, c.max_fraction));
        self.contacts = pair_contacts + walls_contacts;
        self.max_overlap_fraction = max_nan(pair_fraction, walls_fraction);
        self.stats.max_contacts = self.stats.max_contacts.max(pair_contacts);
        self.stats.contact_steps += self.contacts as u64;
    }

    /// The pair forces; returns the largest δ/min(r) and the number of interacting pairs.
    fn pair_pass(&mut self, step: &StepContext<'_>) -> (f64, usize) {
        let law = &self.law;
        let range = law.range();
        let s = &self.state;
        let (x, v, w, r) = (&s.position, &s.velocity, &s.angular_velocity, &s.radius);
        let body = |i: usize| BodyState::new(&x[i], &v[i], &w[i], r[i]);
        self.pair_results
            .par_iter_mut()
            .zip(self.pair_history.par_iter_mut())
            .zip(self.pair_active.par_iter_mut())
            .zip(self.neighbors.pairs.par_iter())
            .with_min_len(256)
            .map(|(((res, hist), active), [a, b])| {
                let (a, b) = (*a as usize, *b as usize);
                match sphere_sphere(body(a), body(b), range) {
                    Some(kin) => {
                        let pair = PairProperties::of_particles(s, a, b);
                        let context = ContactContext {
                            step,
                            a,
                            b: Some(b),
                        };
                        let f = law.evaluate(&kin, &pair, &context, hist);
                        *res = PairResult {
                            force_on_a: f.force_on_a,
                            torque_on_a: f.torque_on_a,
                            torque_on_b: f.torque_on_b,
                            normal_force: f.normal_force,
                            overlap: kin.overlap,
                        };
                        *active = true;
                        (kin.overlap / r[a].min(r[b]), 1)
                    }
                    None => {
                        // A pair that stays apart writes nothing.
                        if *active {
                            *hist = L::History::default();
                            *res = PairResult::default();
                            *active = false;
                        }
                        (0.0, 0)
                    }
                }
            })
            .reduce(|| (0.0, 0), |p, q| (max_nan(p.0, q.0), p.1 + q.1))
    }

    /// Every particle's total force and torque: gravity, its pairs and its walls.
    fn particle_pass(&mut self, step: &StepContext<'_>) {
        let law = &self.law;
        let range = law.range();
        let walls = &self.walls;
        let gravity = self.scene.gravity;
        let dimension = self.scene.dimension;
        let pair_results = &self.pair_results;
        let pair_active = &self.pair_active;
        let neighbors = &self.neighbors;
        let stride = self.wall_stride;
        let s = &mut self.state;
        let (x, v, w, r, m, mat, id) = (
            &s.position,
            &s.velocity,
            &s.angular_velocity,
            &s.radius,
            &s.mass,
            &s.material,
            &s.id,
        );
        let n = s.len();
        self.chunks
            .resize_with(n.div_ceil(PARTICLE_CHUNK).max(1), ChunkSums::default);
        s.force
            .par_chunks_mut(PARTICLE_CHUNK)
            .zip(s.torque.par_chunks_mut(PARTICLE_CHUNK))
            .zip(self.wall_results.par_chunks_mut(PARTICLE_CHUNK * stride))
            .zip(self.wall_history.par_chunks_mut(PARTICLE_CHUNK * stride))
            .zip(self.wall_active.par_chunks_mut(PARTICLE_CHUNK * stride))
            .zip(self.chunks.par_iter_mut())
            .enumerate()
            .for_each(|(c, (((((fs, ts), wress), whists), wacts), sums))| {
                sums.contacts = 0;
                sums.max_fraction = 0.0;
                sums.walls.clear();
                for j in 0..fs.len() {
                    let i = c * PARTICLE_CHUNK + j;
                    let wres = &mut wress[j * stride..(j + 1) * stride];
                    let whist = &mut whists[j * stride..(j + 1) * stride];
                    let wact = &mut wacts[j * stride..(j + 1) * stride];
                    let mut fi = m[i] * gravity;
                    let mut ti = Vec3::zeros();
                    for &e in neighbors.incident(i) {
                        let p = (e / 2) as usize;
                        if !pair_active[p] {
                            continue;
                        }
                        let res = &pair_results[p];
                        if e % 2 == 0 {
                            fi += res.force_on_a;
                            ti += res.torque_on_a;
                        } else {
                            fi -= res.force_on_a;
                            ti += res.torque_on_b;
                        }
                    }
                    let me = BodyState::new(&x[i], &v[i], &w[i], r[i]);
                    for (k, wall) in walls.iter().enumerate() {
                        match sphere_wall(me, wall, range) {
                            Some(kin) => {
                                let pair = PairProperties {
                                    reduced_mass: m[i],
                                    reduced_radius: r[i],
                                    partner_a: mat[i],
                                    partner_b: wall.partner,
                                    frictionless: wall.frictionless,
                                };
                                let context = ContactContext {
                                    step,
                                    a: i,
                                    b: None,
                                };
                                let f = law.evaluate(&kin, &pair, &context, &mut whist[k]);
                                fi += f.force_on_a;
                                ti += f.torque_on_a;
                                sums.walls.push((id[i], k as u32, f.force_on_a));
                                sums.contacts += 1;
                                sums.max_fraction = max_nan(sums.max_fraction, kin.overlap / r[i]);
                                wres[k] = PairResult {
                                    force_on_a: f.force_on_a,
                                    torque_on_a: f.torque_on_a,
                                    torque_on_b: Vec3::zeros(),
                                    normal_force: f.normal_force,
                                    overlap: kin.overlap,
                                };
                                wact[k] = true;
                            }
                            None => {
                                if wact[k] {
                                    whist[k] = L::History::default();
                                    wres[k] = PairResult::default();
                                    wact[k] = false;
                                }
                            }
                        }
                    }
                    fs[j] = dimension.project_force(fi);
                    ts[j] = dimension.project_torque(ti);
                }
            });
    }

    /// The force of the particles on each wall, summed in id order (see the module docs).
    fn sum_wall_forces(&mut self) {
        self.wall_log.clear();
        for c in &self.chunks {
            self.wall_log.extend_from_slice(&c.walls);
        }
        // Already in order while the particles keep their ids' order: a linear check then.
        self.wall_log.sort_unstable_by_key(|(id, k, _)| (*id, *k));
        let totals = &mut self.wall_forces;
        let partial = &mut self.wall_partial;
        totals.fill(Vec3::zeros());
        let mut block = None;
        for &(id, k, f) in &self.wall_log {
            let b = id as usize / PARTICLE_CHUNK;
            if block != Some(b) {
                if block.is_some() {
                    add_into(totals, partial);
                }
                partial.fill(Vec3::zeros());
                block = Some(b);
            }
            partial[k as usize] += f;
        }
        if block.is_some() {
            add_into(totals, partial);
        }
        self.wall_force = totals.iter().sum();
        for f in totals.iter_mut() {
            *f = -*f;
        }
    }
}

fn add_into(totals: &mut [Vec3], partial: &[Vec3]) {
    for (t, p) in totals.iter_mut().zip(partial) {
        *t += p;
    }
}
