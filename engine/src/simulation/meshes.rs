//! Contacts with triangle-mesh walls, inside the particle pass.
//!
//! A particle's mesh contacts are found afresh every step ([`TriangleMesh::contacts`]). Their
//! history is kept per chunk of the particle pass, in the particles' order: each step a chunk
//! reads last step's contacts (`old`) and writes this step's (`new`). A new contact takes the
//! history of the particle's old contact with the same mesh whose normal is nearest its own
//! (n·n_old > ½), so a sphere that rolls from one triangle onto the next keeps its springs.
//!
//! The force and torque on each mesh are summed in id order, in blocks of `PARTICLE_CHUNK` ids
//! as the plane walls' are, so they depend neither on the threads nor on the particles' order
//! in memory. The torque is taken about the mesh's `origin`, moving with it.

use super::forces::PARTICLE_CHUNK;
use super::step::Simulation;
use crate::contact::geometry::{sphere_surface, BodyState};
use crate::contact::{ContactContext, Law, PairProperties, StepContext};
use crate::wall::mesh::Candidate;
use crate::wall::{MeshGrid, MeshHit, TriangleMesh};
use crate::Vec3;
use serde::{Deserialize, Serialize};

/// One sphere's contact with a mesh: what the next step needs of it.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub(super) struct MeshContact<H> {
    /// The particle's current index.
    pub index: u32,
    pub mesh: u32,
    pub normal: Vec3,
    pub history: H,
    /// The overlap δ [m], for the contact's elastic energy.
    pub overlap: f64,
}

/// A chunk's mesh contacts and working space.
#[derive(Clone, Debug)]
pub(super) struct MeshChunk<H> {
    pub old: Vec<MeshContact<H>>,
    pub new: Vec<MeshContact<H>>,
    /// (particle id, mesh, force on the particle, its moment about the mesh's origin).
    pub log: Vec<(u32, u32, Vec3, Vec3)>,
    cursor: usize,
    scratch: Vec<Candidate>,
    hits: Vec<MeshHit>,
    taken: Vec<bool>,
}

impl<H> Default for MeshChunk<H> {
    fn default() -> Self {
        MeshChunk {
            old: Vec::new(),
            new: Vec::new(),
            log: Vec::new(),
            cursor: 0,
            scratch: Vec::new(),
            hits: Vec::new(),
            taken: Vec::new(),
        }
    }
}

impl<H> MeshChunk<H> {
    /// Starts a pass: last step's contacts become the old ones. Returns the room of the new
    /// list, for [`Self::end`].
    pub fn begin(&mut self) -> usize {
        std::mem::swap(&mut self.old, &mut self.new);
        self.new.clear();
        self.log.clear();
        self.cursor = 0;
        self.new.capacity()
    }

    /// Ends a pass. If the contacts outgrew the list's `room`, the list and the log get room
    /// for twice as many and 4 more, as the wall contacts do (`walls::end`): a `push` alone
    /// would only double the old room, and a count that wanders would allocate again at
    /// nearly each new high.
    pub fn end(&mut self, room: usize) {
        // The list and the log are pushed together, an entry per contact: each holds n.
        let n = self.new.len();
        if n > room {
            self.new.reserve_exact(n + 4);
            self.log.reserve_exact(n + 4);
        }
    }
}

/// The meshes and their grids at one force evaluation.
pub(super) struct Meshes<'a> {
    pub meshes: &'a [TriangleMesh],
    pub grids: &'a [MeshGrid],
}

/// What a particle's mesh contacts add to it.
#[derive(Default)]
pub(super) struct MeshSum {
    pub force: Vec3,
    pub torque: Vec3,
    pub contacts: usize,
    pub max_fraction: f64,
}

/// The contacts of particle `i` (id `id`, mass `mass`, material `material`) with every mesh.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn particle_on_meshes<L: Law>(
    law: &L,
    step: &StepContext<'_>,
    meshes: &Meshes<'_>,
    i: usize,
    id: u32,
    me: BodyState<'_>,
    mass: f64,
    material: usize,
    chunk: &mut MeshChunk<L::History>,
) -> MeshSum {
    let mut sum = MeshSum::default();
    let MeshChunk {
        old,
        new,
        log,
        cursor,
        scratch,
        hits,
        taken,
    } = chunk;
    let start = *cursor;
    while *cursor < old.len() && old[*cursor].index as usize == i {
        *cursor += 1;
    }
    let mine = &old[start..*cursor];
    taken.clear();
    taken.resize(mine.len(), false);
    let range = law.range();
    for (k, mesh) in meshes.meshes.iter().enumerate() {
        let shift = mesh.displacement(step.time);
        let p = me.position - shift;
        mesh.contacts(&meshes.grids[k], &p, me.radius, range, scratch, hits);
        for hit in hits.iter() {
            let mut best: Option<(usize, f64)> = None;
            for (o, c) in mine.iter().enumerate() {
                let d = c.normal.dot(&hit.normal);
                if c.mesh as usize == k && !taken[o] && d > 0.5 && best.is_none_or(|b| d > b.1) {
                    best = Some((o, d));
                }
            }
            let mut history = match best {
                Some((o, _)) => {
                    taken[o] = true;
                    mine[o].history
                }
                None => L::History::default(),
            };
            let kin = sphere_surface(me, hit.normal, hit.overlap, mesh.velocity);
            let pair = PairProperties {
                reduced_mass: mass,
                reduced_radius: me.radius * mesh.reduced_radius_factor,
                partner_a: material,
                partner_b: mesh.partner,
                frictionless: mesh.frictionless,
                wall: true,
            };
            let context = ContactContext {
                step,
                a: i,
                b: None,
            };
            let f = law.evaluate(&kin, &pair, &context, &mut history);
            sum.force += f.force_on_a;
            sum.torque += f.torque_on_a;
            sum.contacts += 1;
            sum.max_fraction = super::forces::max_nan(sum.max_fraction, hit.overlap / me.radius);
            let moment = (hit.point - mesh.origin).cross(&f.force_on_a);
            log.push((id, k as u32, f.force_on_a, moment));
            new.push(MeshContact {
                index: i as u32,
                mesh: k as u32,
                normal: hit.normal,
                history,
                overlap: hit.overlap,
            });
        }
    }
    sum
}

impl<L: Law> Simulation<'_, L> {
    /// The force and torque of the particles on each mesh, summed in id order.
    pub(super) fn sum_mesh_forces(&mut self) {
        if self.scene.meshes.is_empty() {
            return;
        }
        let mut log: Vec<(u32, u32, Vec3, Vec3)> = std::mem::take(&mut self.mesh_log);
        log.clear();
        for c in &self.mesh_chunks {
            log.extend_from_slice(&c.log);
        }
        log.sort_unstable_by_key(|(id, k, _, _)| (*id, *k));
        let m = self.scene.meshes.len();
        let (force, torque) = (&mut self.mesh_forces, &mut self.mesh_torques);
        force.clear();
        force.resize(m, Vec3::zeros());
        torque.clear();
        torque.resize(m, Vec3::zeros());
        let partial = &mut self.mesh_partial;
        partial.resize(m, (Vec3::zeros(), Vec3::zeros()));
        let mut block = None;
        for &(id, k, f, t) in &log {
            let b = id as usize / PARTICLE_CHUNK;
            if block != Some(b) {
                if block.is_some() {
                    add(force, torque, partial);
                }
                partial.fill((Vec3::zeros(), Vec3::zeros()));
                block = Some(b);
            }
            partial[k as usize].0 += f;
            partial[k as usize].1 += t;
        }
        if block.is_some() {
            add(force, torque, partial);
        }
        for (f, t) in force.iter_mut().zip(torque.iter_mut()) {
            *f = -*f;
            *t = -*t;
        }
        self.mesh_log = log;
    }

    /// Moves the mesh contacts to the particles' new order: the old particle k is the new
    /// particle `new_of_old[k]`.
    pub(super) fn permute_mesh_contacts(&mut self, new_of_old: &[u32]) {
        let mut all: Vec<MeshContact<L::History>> = Vec::new();
        for c in &mut self.mesh_chunks {
            all.append(&mut c.new);
            c.old.clear();
        }
        for c in &mut all {
            c.index = new_of_old[c.index as usize];
        }
        self.place_mesh_contacts(all);
    }

    /// Puts contacts (by current index) into their chunks, each chunk's in index order.
    pub(super) fn place_mesh_contacts(&mut self, mut all: Vec<MeshContact<L::History>>) {
        all.sort_by_key(|c| c.index);
        let chunks = self.state.len().div_ceil(PARTICLE_CHUNK).max(1);
        self.mesh_chunks.resize_with(chunks, MeshChunk::default);
        for c in &mut self.mesh_chunks {
            c.new.clear();
            c.old.clear();
        }
        for c in all {
            self.mesh_chunks[c.index as usize / PARTICLE_CHUNK]
                .new
                .push(c);
        }
    }

    /// Every current mesh contact, in index order.
    pub(super) fn mesh_contacts(&self) -> Vec<MeshContact<L::History>> {
        self.mesh_chunks
            .iter()
            .flat_map(|c| c.new.iter().copied())
            .collect()
    }

    /// The power of the moving meshes on the particles, −Σ F_on_mesh·v_mesh [W].
    pub(super) fn mesh_power(&self) -> f64 {
        self.scene
            .meshes
            .iter()
            .zip(&self.mesh_forces)
            .map(|(m, f)| -f.dot(&m.velocity))
            .sum()
    }
}

fn add(force: &mut [Vec3], torque: &mut [Vec3], partial: &[(Vec3, Vec3)]) {
    for ((f, t), (pf, pt)) in force.iter_mut().zip(torque.iter_mut()).zip(partial) {
        *f += pf;
        *t += pt;
    }
}
