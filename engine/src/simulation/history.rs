//! Contact history across neighbour-list rebuilds and across a reordering of the particles.
//!
//! A pair's history (springs, δ_max) and its last result belong to the two particles, not to
//! a slot of the list: at a rebuild they are keyed by the particles' ids and put back where the
//! same two particles meet in the new list. The list orders a pair by the particles' current
//! indices, so after a reordering the same pair may come as (b, a): its history is then seen
//! from the other body ([`Law::swap_bodies`]: a sliding spring changes sign, a rolling spring
//! does not) and its result is mirrored (force negated, torques exchanged). LAMMPS does the same
//! with its `transfer_history_factor`.

use super::step::Simulation;
use crate::contact::{Law, PairProperties};
use crate::observe::PairResult;
use crate::state::permute;

/// An interacting pair of the old list: (smaller id, larger id), whether its first body had
/// the smaller id, and its slot in the old arrays.
type Carried = ((u32, u32), bool, u32);

impl<L: Law> Simulation<'_, L> {
    /// Rebuilds the Verlet list, carrying the history of every interacting pair, and first
    /// sorts the particles in space when the scene asks for it (a sorted list is read
    /// near-sequentially). A law without history carries nothing: the force evaluation that
    /// follows rewrites every result.
    pub(super) fn rebuild_neighbors(&mut self) {
        let carried = if std::mem::size_of::<L::History>() > 0 {
            self.carry_out()
        } else {
            Vec::new()
        };
        self.wrap_positions();
        if self.scene.spatial_sort.applies(self.state.len()) {
            let s = &self.state;
            let order =
                self.neighbors
                    .spatial_order(&s.position, &s.radius, self.scene.periodic.as_ref());
            self.permute_particles(&order);
        }
        self.rebuild_with(&carried);
    }

    /// Reorders the particles: the new particle k is the old particle `order[k]` (a
    /// permutation of 0..n). Trajectories do not change, bit for bit: pair sums follow ids, and
    /// the wall forces are summed in id order (`forces`).
    pub fn reorder(&mut self, order: &[usize]) {
        let carried = self.carry_out();
        self.wrap_positions();
        self.permute_particles(order);
        self.rebuild_with(&carried);
    }

    /// Brings every position into the periodic box, counting the crossings (a list rebuild is
    /// the only time positions jump: between rebuilds the list's displacements stay honest).
    fn wrap_positions(&mut self) {
        let Some(b) = &self.scene.periodic else {
            return;
        };
        for (x, image) in self.state.position.iter_mut().zip(&mut self.image) {
            b.wrap(x, image);
        }
    }

    /// Moves every per-particle array to the new order.
    fn permute_particles(&mut self, order: &[usize]) {
        self.state.permute(order);
        self.integrator.permute(order);
        let stride = self.wall_stride;
        let rows: Vec<usize> = order
            .iter()
            .flat_map(|&i| i * stride..(i + 1) * stride)
            .collect();
        permute(&mut self.wall_history, &rows);
        permute(&mut self.wall_results, &rows);
        permute(&mut self.wall_active, &rows);
        if !self.scene.meshes.is_empty() {
            self.permute_mesh_contacts(order);
        }
        if !self.image.is_empty() {
            permute(&mut self.image, order);
        }
        for (k, &id) in self.state.id.iter().enumerate() {
            self.index_of[id as usize] = k as u32;
        }
    }

    /// The pairs that interact, keyed by ids, sorted.
    fn carry_out(&self) -> Vec<Carried> {
        let ids = &self.state.id;
        let mut carried: Vec<Carried> = self
            .neighbors
            .pairs
            .iter()
            .zip(&self.pair_active)
            .enumerate()
            .filter(|(_, (_, active))| **active)
            .map(|(slot, ([a, b], _))| {
                let (p, q) = (ids[*a as usize], ids[*b as usize]);
                ((p.min(q), p.max(q)), p < q, slot as u32)
            })
            .collect();
        carried.sort_unstable_by_key(|c| c.0);
        carried
    }

    /// Builds the list at the current positions and puts the carried pairs' history and
    /// results back, seen from the new first body.
    fn rebuild_with(&mut self, carried: &[Carried]) {
        std::mem::swap(&mut self.pair_history, &mut self.old_history);
        std::mem::swap(&mut self.pair_results, &mut self.old_results);
        let s = &self.state;
        self.neighbors
            .build(&s.position, &s.radius, &s.id, self.scene.periodic.as_ref());
        let n_pairs = self.neighbors.pairs.len();
        self.pair_history.clear();
        self.pair_history.resize(n_pairs, L::History::default());
        self.pair_results.clear();
        self.pair_results.resize(n_pairs, PairResult::default());
        self.pair_active.clear();
        self.pair_active.resize(n_pairs, false);
        self.pair_props.clear();
        self.pair_props.extend(
            self.neighbors
                .pairs
                .iter()
                .map(|[a, b]| PairProperties::of_particles(s, *a as usize, *b as usize)),
        );
        if carried.is_empty() {
            return;
        }
        let ids = &s.id;
        for (slot, [a, b]) in self.neighbors.pairs.iter().enumerate() {
            let (p, q) = (ids[*a as usize], ids[*b as usize]);
            let key = (p.min(q), p.max(q));
            let Ok(k) = carried.binary_search_by_key(&key, |c| c.0) else {
                continue;
            };
            let (_, forward, old) = carried[k];
            let mut history = self.old_history[old as usize];
            let mut result = self.old_results[old as usize];
            if forward != (p < q) {
                L::swap_bodies(&mut history);
                result = result.swapped();
            }
            self.pair_history[slot] = history;
            self.pair_results[slot] = result;
            self.pair_active[slot] = true;
        }
    }
}
