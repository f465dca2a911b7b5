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

use super::meshes::{particle_on_meshes, Meshes};
use super::pairs::{result_at, PAIR_BLOCK};
use super::step::Simulation;
use super::walls;
use crate::boundary::PeriodicBox;
use crate::contact::geometry::{sphere_sphere_at, sphere_wall, BodyState};
use crate::contact::{ContactContext, Law, PairProperties, StepContext};
use crate::integrate::{verlet, KickReport};
use crate::observe::{
    PairContacts, PairResult, ParticleSums, WallContact, WallContacts, SUM_CHUNK,
};
use crate::Vec3;
use rayon::prelude::*;
use std::time::Instant;

/// Particles per chunk of the particle pass.
pub(super) const PARTICLE_CHUNK: usize = 256;
// The particle sums are added up chunk by chunk in the pass (`ParticleSums`).
const _: () = assert!(PARTICLE_CHUNK == SUM_CHUNK);

/// How many particles ahead the particle pass asks for the pair results it will read.
const PREFETCH_AHEAD: usize = 4;

/// From this many particles the particle pass prefetches (measured on `bench/settle-10k`
/// scaled: +22 % at 1e5 particles; −4 % on `bench/dense-10k`, whose pairs stay in cache).
const PREFETCH_FROM: usize = 50_000;

/// Asks the CPU to bring `x`'s cache line in; changes no value.
#[inline(always)]
fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch is a hint; it never faults and reads nothing into the program.
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        _mm_prefetch::<_MM_HINT_T0>((x as *const T).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

/// The most walls a particle's candidate set holds (one bit each); past them every particle is
/// tested against every wall.
const MAX_CANDIDATE_WALLS: usize = 32;

/// The bits of the first `n` walls of a group (all 32 from n = 32 on).
#[inline(always)]
fn every_wall(n: usize) -> u32 {
    u32::MAX >> MAX_CANDIDATE_WALLS.saturating_sub(n)
}

/// The fewest blocks of the pair pass, and chunks of the particle pass, that a thread is handed
/// at once: a pass over less runs on the calling thread alone. Waking the other worker costs
/// 10–30 µs (README, Performance), more than a small pass takes: in `cooling/haff-3d` (2000
/// spheres, few contacts) the particle pass took 45 µs a step split into its 8 chunks.
const PAIR_BLOCKS_PER_JOB: usize = 8;
const PARTICLE_CHUNKS_PER_JOB: usize = 16;

/// The separation of a pair's second body from its first: x_b − x_a in an open scene, through
/// the nearest image in a periodic box, (x_b − x_a) − L·round((x_b − x_a)/L). Both are exactly
/// antisymmetric, so a pair seen from its other body (after particles are reordered) computes
/// the mirrored contact bit for bit. The open case is zero-sized and adds nothing to the loop.
trait Images: Sync {
    fn separation(&self, xa: &Vec3, xb: &Vec3) -> Vec3;
}

/// No periodic axis.
struct Open;

impl Images for Open {
    #[inline(always)]
    fn separation(&self, xa: &Vec3, xb: &Vec3) -> Vec3 {
        xb - xa
    }
}

impl Images for PeriodicBox {
    #[inline(always)]
    fn separation(&self, xa: &Vec3, xb: &Vec3) -> Vec3 {
        PeriodicBox::separation(self, xa, xb)
    }
}

/// What one chunk of the particle pass found besides the particles' forces. Aligned to two
/// cache lines, so that the threads writing neighbouring chunks share none.
#[derive(Clone, Debug, Default)]
#[repr(align(128))]
pub(super) struct ChunkSums {
    contacts: usize,
    max_fraction: f64,
    /// (particle id, wall, force of the wall on the particle).
    walls: Vec<(u32, u32, Vec3)>,
    /// After a fused half kick: whether every particle is finite, and Σ m·v.
    finite: bool,
    momentum: Vec3,
    /// After a fused drift: the largest squared displacement since the list's reference.
    moved: f64,
    /// After a fused half kick, where asked: the chunk's particle sums.
    particle_sums: ParticleSums,
}

/// A particle's pair sums, added to `f` and `t` in the order of its incidence entries. Kept out
/// of line: inside the particle pass the running sums were kept on the stack, each add waiting
/// on the last one's store.
#[inline(never)]
fn gather(
    contacts: &[PairContacts],
    local: &[u16],
    incident: &[u32],
    f: Vec3,
    t: Vec3,
) -> (Vec3, Vec3) {
    // Component by component, in locals: the same adds as on the vectors.
    let ([mut fx, mut fy, mut fz], [mut tx, mut ty, mut tz]) = ([f.x, f.y, f.z], [t.x, t.y, t.z]);
    for &e in incident {
        let res = result_at(contacts, local, (e / 2) as usize);
        // The second body's side flips the force's sign bit: −f exactly, as f·(−1) is. Picked
        // by a select, not by indexing a two-element array (which went through the stack and
        // stalled every iteration on the store).
        let flip = u64::from(e % 2) << 63;
        let signed = |c: f64| f64::from_bits(c.to_bits() ^ flip);
        let torque = if e % 2 == 0 {
            &res.torque_on_a
        } else {
            &res.torque_on_b
        };
        fx += signed(res.force_on_a.x);
        fy += signed(res.force_on_a.y);
        fz += signed(res.force_on_a.z);
        tx += torque.x;
        ty += torque.y;
        tz += torque.z;
    }
    (Vec3::new(fx, fy, fz), Vec3::new(tx, ty, tz))
}

/// max that lets a NaN win, so that a NaN overlap is reported.
#[inline(always)]
pub(super) fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

impl<L: Law> Simulation<'_, L> {
    /// Evaluates all contact forces and the total force and torque on every particle; with
    /// `half_kick`, also kicks every particle (see [`Self::particle_pass`]) and returns what the
    /// kick saw; with `drift` as well, does the next step's first half kick and drift too, and
    /// keeps the largest squared displacement in `drifted`; with `sums` as well as `half_kick`,
    /// adds up the particle sums after the kick into `sums` (else `sums` is `None`).
    pub(super) fn compute_forces(
        &mut self,
        half_kick: bool,
        drift: bool,
        sums: bool,
    ) -> KickReport {
        // The field is lent to the context while the passes write the forces.
        let temperature = std::mem::take(&mut self.state.temperature);
        let step = StepContext {
            time: self.step as f64 * self.scene.dt,
            dt: self.scene.dt,
            temperature: &temperature,
        };
        let t0 = Instant::now();
        let (pair_fraction, pair_contacts) = match self.scene.periodic {
            Some(b) => self.pair_pass(&step, &b),
            None => self.pair_pass(&step, &Open),
        };
        let t1 = Instant::now();
        let sums = half_kick && sums;
        self.particle_pass(&step, half_kick, half_kick && drift, sums);
        let t2 = Instant::now();
        self.state.temperature = temperature;
        self.sum_wall_forces();
        self.sum_mesh_forces();
        let phases = &mut self.stats.phases;
        phases.pairs += (t1 - t0).as_secs_f64();
        phases.particles += (t2 - t1).as_secs_f64();
        phases.walls += t2.elapsed().as_secs_f64();
        let walls_contacts: usize = self.chunks.iter().map(|c| c.contacts).sum();
        let walls_fraction = self
            .chunks
            .iter()
            .fold(0.0, |m, c| max_nan(m, c.max_fraction));
        self.contacts = pair_contacts + walls_contacts;
        self.max_overlap_fraction = max_nan(pair_fraction, walls_fraction);
        self.stats.max_overlap_fraction =
            max_nan(self.stats.max_overlap_fraction, self.max_overlap_fraction);
        self.stats.max_contacts = self.stats.max_contacts.max(pair_contacts);
        self.stats.contact_steps += self.contacts as u64;
        if half_kick && drift {
            self.drifted = Some(self.chunks.iter().fold(0.0, |m, c| m.max(c.moved)));
        }
        self.sums = sums.then(|| {
            let mut total = ParticleSums::default();
            for c in &self.chunks {
                total.merge(&c.particle_sums);
            }
            total
        });
        self.chunks.iter().fold(KickReport::identity(), |a, c| {
            KickReport::merge(
                a,
                KickReport {
                    finite: c.finite,
                    momentum: c.momentum,
                },
            )
        })
    }

    /// The pair forces; returns the largest δ/min(r) and the number of interacting pairs.
    /// Pairs go in fixed blocks, each a plain loop; the blocks' maxima and counts are
    /// order-independent.
    fn pair_pass(&mut self, step: &StepContext<'_>, images: &impl Images) -> (f64, usize) {
        let law = &self.law;
        let range = law.range();
        let s = &self.state;
        let (x, v, w, r) = (&s.position, &s.velocity, &s.angular_velocity, &s.radius);
        let mat = &s.material;
        let pairs = &self.neighbors.pairs;
        let reduced = &self.pair_reduced;
        self.pair_scratch.size_to_pool();
        let scratch = &self.pair_scratch;
        self.pair_contacts
            .par_iter_mut()
            .zip(self.pair_histories.par_iter_mut())
            .zip(self.pair_local.par_chunks_mut(PAIR_BLOCK))
            .enumerate()
            .with_min_len(PAIR_BLOCKS_PER_JOB)
            .map(|(block, ((contacts, hist), local))| {
                let old = scratch.begin(contacts, hist);
                let base = block * PAIR_BLOCK;
                let (mut fraction, mut nan) = (0.0f64, false);
                for k in 0..local.len() {
                    let [a, b] = pairs[base + k];
                    let (a, b) = (a as usize, b as usize);
                    let d = images.separation(&x[a], &x[b]);
                    let body_a = BodyState::new(&x[a], &v[a], &w[a], r[a]);
                    let body_b = BodyState::new(&x[b], &v[b], &w[b], r[b]);
                    // The last evaluation's local index: its history, or a fresh one.
                    let was = local[k] as usize;
                    let Some(kin) = sphere_sphere_at(d, body_a, body_b, range) else {
                        local[k] = 0;
                        continue;
                    };
                    let context = ContactContext {
                        step,
                        a,
                        b: Some(b),
                    };
                    let [reduced_mass, reduced_radius] = reduced[base + k];
                    let pair = PairProperties {
                        reduced_mass,
                        reduced_radius,
                        partner_a: mat[a],
                        partner_b: mat[b],
                        frictionless: false,
                        wall: false,
                    };
                    let mut history = old[was];
                    let f = law.evaluate(&kin, &pair, &context, &mut history);
                    contacts.slot.push(k as u16);
                    contacts.results.push(PairResult {
                        force_on_a: f.force_on_a,
                        torque_on_a: f.torque_on_a,
                        torque_on_b: f.torque_on_b,
                        normal_force: f.normal_force,
                        overlap: kin.overlap,
                    });
                    hist.push(history);
                    local[k] = contacts.slot.len() as u16;
                    let q = kin.overlap / r[a].min(r[b]);
                    fraction = fraction.max(q);
                    nan |= q.is_nan();
                }
                (if nan { f64::NAN } else { fraction }, contacts.len())
            })
            .reduce(|| (0.0, 0), |p, q| (max_nan(p.0, q.0), p.1 + q.1))
    }

    /// Whether the particle pass may test each particle against its candidate walls only, after
    /// finding them anew when the list was rebuilt since. Exact: between rebuilds a particle
    /// moves less than skin/2 from where the list was built, and it was within skin/2 of that
    /// place when its candidates were found, so a wall farther than r + range + skin then cannot
    /// reach it before the next rebuild, while the walls stay where they were. A wall that moved
    /// since the last step sends every particle to every wall (the snapshot then follows it);
    /// so does a scene of more than [`MAX_CANDIDATE_WALLS`] walls.
    fn wall_candidates(&mut self) -> bool {
        let walls = &self.walls;
        if walls.is_empty() || walls.len() > MAX_CANDIDATE_WALLS {
            return false;
        }
        let same = self.wall_snapshot.len() == walls.len()
            && walls
                .iter()
                .zip(&self.wall_snapshot)
                .all(|(w, s)| (w.point, w.normal, w.shape) == *s);
        if !same {
            self.wall_snapshot.clear();
            self.wall_snapshot
                .extend(walls.iter().map(|w| (w.point, w.normal, w.shape)));
            self.wall_candidates_at = None;
            return false;
        }
        if self.wall_candidates_at == Some(self.neighbors.rebuilds) {
            return true;
        }
        let reach = self.law.range() + self.neighbors.skin;
        let s = &self.state;
        self.wall_candidates.clear();
        self.wall_candidates.extend((0..s.len()).map(|i| {
            let me = BodyState::new(
                &s.position[i],
                &s.velocity[i],
                &s.angular_velocity[i],
                s.radius[i],
            );
            walls.iter().enumerate().fold(0u32, |bits, (k, wall)| {
                bits | (u32::from(sphere_wall(me, wall, reach).is_some()) << k)
            })
        }));
        // The walls in contact, too.
        for c in self.wall_contacts.iter().flat_map(WallContacts::current) {
            self.wall_candidates[c.particle as usize] |= 1 << c.wall;
        }
        self.wall_candidates_at = Some(self.neighbors.rebuilds);
        true
    }

    /// Every particle's total force and torque: gravity, its pairs and its walls; with
    /// `half_kick`, then velocity Verlet's second half kick of that particle, v += (Δt/2)·F/m,
    /// ω += (Δt/2)·T/I, and its finiteness and momentum; with `drift`, then the next step's
    /// first half kick and drift, the same again and x += Δt·v (as `verlet::kick_drift`), and
    /// its displacement since the list's reference; with `add_sums` (and `half_kick`), each chunk's
    /// particle sums right after the second half kick, before any drift.
    fn particle_pass(
        &mut self,
        step: &StepContext<'_>,
        half_kick: bool,
        drift: bool,
        add_sums: bool,
    ) {
        let candidates = self.wall_candidates();
        let wall_bits = &self.wall_candidates;
        let law = &self.law;
        let range = law.range();
        let walls = &self.walls;
        let gravity = self.scene.gravity;
        let dimension = self.scene.dimension;
        let (dt, h) = (self.scene.dt, 0.5 * self.scene.dt);
        let (pair_contacts, pair_local) = (&self.pair_contacts, &self.pair_local);
        let neighbors = &self.neighbors;
        let s = &mut self.state;
        let (r, m, inertia, mat, id) = (&s.radius, &s.mass, &s.inertia, &s.material, &s.id);
        let n = s.len();
        // The positions of the list's last build, unless the particles changed since.
        let reference = Some(neighbors.reference()).filter(|x0| x0.len() == n);
        let prefetching = n >= PREFETCH_FROM;
        self.chunks
            .resize_with(n.div_ceil(PARTICLE_CHUNK).max(1), ChunkSums::default);
        self.mesh_chunks
            .resize_with(self.chunks.len(), Default::default);
        self.wall_contacts
            .resize_with(self.chunks.len(), Default::default);
        self.wall_histories
            .resize_with(self.chunks.len(), Default::default);
        let meshes = Meshes {
            meshes: &self.scene.meshes,
            grids: &self.mesh_grids,
        };
        s.force
            .par_chunks_mut(PARTICLE_CHUNK)
            .zip(s.position.par_chunks_mut(PARTICLE_CHUNK))
            .zip(s.torque.par_chunks_mut(PARTICLE_CHUNK))
            .zip(s.velocity.par_chunks_mut(PARTICLE_CHUNK))
            .zip(s.angular_velocity.par_chunks_mut(PARTICLE_CHUNK))
            .zip(self.wall_contacts.par_iter_mut())
            .zip(self.wall_histories.par_iter_mut())
            .zip(self.chunks.par_iter_mut())
            .zip(self.mesh_chunks.par_iter_mut())
            .enumerate()
            .with_min_len(PARTICLE_CHUNKS_PER_JOB)
            .for_each(
                |(c, ((((((((fs, xs), ts), vs), ws), wcs), whs), sums), mesh_chunk))| {
                    sums.walls.clear();
                    let mesh_room = mesh_chunk.begin();
                    let room = walls::begin(wcs, whs);
                    // The next of the last evaluation's wall contacts.
                    let mut cursor = 0;
                    // Locals, written into the chunk's sums once at its end.
                    let (mut contacts, mut max_fraction) = (0, 0.0f64);
                    // Σ(x + v + ω) over the chunk is finite unless some component is not (or the
                    // numbers are near f64::MAX, unstable anyway): one add per particle on the
                    // critical path instead of a nine-term sum and a test.
                    let (mut finite_sum, mut momentum) = (Vec3::zeros(), Vec3::zeros());
                    let mut moved = 0.0f64;
                    let mut particle_sums = ParticleSums::default();
                    for j in 0..fs.len() {
                        let i = c * PARTICLE_CHUNK + j;
                        // This particle's old wall contacts are old[o..cursor], in wall order.
                        let mut o = cursor;
                        while cursor < wcs.old.len() && wcs.old[cursor].particle as usize == i {
                            cursor += 1;
                        }
                        let mut fi = m[i] * gravity;
                        let mut ti = Vec3::zeros();
                        // The pairs of a particle a few ahead are loaded meanwhile: a pair on
                        // the far side of a particle sits a layer of the box away in memory.
                        if prefetching && i + PREFETCH_AHEAD < n {
                            for &e in neighbors.incident(i + PREFETCH_AHEAD) {
                                prefetch(result_at(pair_contacts, pair_local, (e / 2) as usize));
                            }
                        }
                        // Without a branch: a pair that does not interact reads its block's zero
                        // result, and the side picks the sign of the force and which torque
                        // (the same sum as subtracting).
                        (fi, ti) = gather(pair_contacts, pair_local, neighbors.incident(i), fi, ti);
                        let me = BodyState::new(&xs[j], &vs[j], &ws[j], r[i]);
                        // The walls in index order, a group of 32 at a time: the particle's
                        // candidates (the same sum as over all walls, as the others are out of
                        // reach), else every wall of the group.
                        for base in (0..walls.len()).step_by(MAX_CANDIDATE_WALLS) {
                            let mut bits = if candidates {
                                wall_bits[i]
                            } else {
                                every_wall(walls.len() - base)
                            };
                            while bits != 0 {
                                let k = base + bits.trailing_zeros() as usize;
                                bits &= bits - 1;
                                let wall = &walls[k];
                                while o < cursor && (wcs.old[o].wall as usize) < k {
                                    o += 1;
                                }
                                if let Some(kin) = sphere_wall(me, wall, range) {
                                    let pair = PairProperties {
                                        reduced_mass: m[i],
                                        reduced_radius: r[i] * wall.reduced_radius_factor,
                                        partner_a: mat[i],
                                        partner_b: wall.partner,
                                        frictionless: wall.frictionless,
                                        wall: true,
                                    };
                                    let context = ContactContext {
                                        step,
                                        a: i,
                                        b: None,
                                    };
                                    let mut history = if o < cursor && wcs.old[o].wall as usize == k
                                    {
                                        whs.old[o]
                                    } else {
                                        L::History::default()
                                    };
                                    let f = law.evaluate(&kin, &pair, &context, &mut history);
                                    fi += f.force_on_a;
                                    ti += f.torque_on_a;
                                    sums.walls.push((id[i], k as u32, f.force_on_a));
                                    contacts += 1;
                                    max_fraction = max_nan(max_fraction, kin.overlap / r[i]);
                                    wcs.new.push(WallContact {
                                        particle: i as u32,
                                        wall: k as u32,
                                        result: PairResult {
                                            force_on_a: f.force_on_a,
                                            torque_on_a: f.torque_on_a,
                                            torque_on_b: Vec3::zeros(),
                                            normal_force: f.normal_force,
                                            overlap: kin.overlap,
                                        },
                                    });
                                    whs.new.push(history);
                                }
                            }
                        }
                        if !meshes.meshes.is_empty() {
                            let on = particle_on_meshes(
                                law, step, &meshes, i, id[i], me, m[i], mat[i], mesh_chunk,
                            );
                            fi += on.force;
                            ti += on.torque;
                            contacts += on.contacts;
                            max_fraction = max_nan(max_fraction, on.max_fraction);
                        }
                        // In locals, and stored once: read back from memory, a vector the
                        // loop just stored in two parts stalls the load (store forwarding).
                        let (f, t) = (dimension.project_force(fi), dimension.project_torque(ti));
                        fs[j] = f;
                        ts[j] = t;
                        if half_kick {
                            let (v, w) =
                                verlet::half_kick(&vs[j], &ws[j], &f, &t, m[i], inertia[i], h);
                            finite_sum += xs[j] + v + w;
                            momentum += m[i] * v;
                            if add_sums {
                                particle_sums.add(m[i], inertia[i], &xs[j], &v, &w);
                            }
                            if drift {
                                let (v, w) = verlet::half_kick(&v, &w, &f, &t, m[i], inertia[i], h);
                                let x = xs[j] + dt * v;
                                (vs[j], ws[j], xs[j]) = (v, w, x);
                                if let Some(x0) = reference {
                                    moved = moved.max((x - x0[i]).norm_squared());
                                }
                            } else {
                                (vs[j], ws[j]) = (v, w);
                            }
                        }
                    }
                    sums.moved = if reference.is_some() {
                        moved
                    } else {
                        f64::INFINITY
                    };
                    sums.contacts = contacts;
                    sums.max_fraction = max_fraction;
                    sums.finite = finite_sum.iter().all(|c| c.is_finite());
                    sums.momentum = momentum;
                    sums.particle_sums = particle_sums;
                    walls::end(wcs, whs, &mut sums.walls, room);
                    mesh_chunk.end(mesh_room);
                },
            );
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
