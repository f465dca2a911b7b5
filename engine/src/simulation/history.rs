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
use crate::state::{make_room, permute};

/// An interacting pair of the old list, keyed by (smaller id, larger id): whether its first
/// body had the smaller id, its history, and where its last result is in [`Carry::results`]
/// when the results are carried too. Only the interacting pairs are kept, so a rebuild holds
/// no second copy of the list's arrays.
struct Carried<H> {
    key: (u32, u32),
    forward: bool,
    result: u32,
    history: H,
}

/// What a rebuild carries: the interacting pairs, sorted by key, and their results (empty when
/// they are not carried).
struct Carry<H> {
    pairs: Vec<Carried<H>>,
    results: Vec<PairResult>,
}

impl<H> Carry<H> {
    fn none() -> Self {
        Carry {
            pairs: Vec::new(),
            results: Vec::new(),
        }
    }
}

impl<L: Law> Simulation<'_, L> {
    /// Rebuilds the Verlet list, carrying the history of every interacting pair, and first
    /// sorts the particles in space when the scene asks for it (a sorted list is read
    /// near-sequentially). A law without history carries nothing: the force evaluation that
    /// follows rewrites every result.
    pub(super) fn rebuild_neighbors(&mut self) {
        // The force evaluation that follows every in-step rebuild rewrites every interacting
        // pair's result, so only the history is carried; a law without history carries nothing.
        let carried = if std::mem::size_of::<L::History>() > 0 {
            self.carry_out(false)
        } else {
            Carry::none()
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
        debug_assert!(self.drifted.is_none(), "a reorder of a step drifted ahead");
        // Between steps the results are what an observer sees, so they are carried too.
        let carried = self.carry_out(true);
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
        // The contact lists hold particle indices: each is mapped through the inverse order.
        let mut new_of_old = vec![0u32; order.len()];
        for (k, &o) in order.iter().enumerate() {
            new_of_old[o] = k as u32;
        }
        self.permute_wall_contacts(&new_of_old);
        if !self.scene.meshes.is_empty() {
            self.permute_mesh_contacts(&new_of_old);
        }
        if !self.image.is_empty() {
            permute(&mut self.image, order);
        }
        for (k, &id) in self.state.id.iter().enumerate() {
            self.index_of[id as usize] = k as u32;
        }
    }

    /// The pairs that interact, keyed by ids, sorted; with `results`, their results too.
    fn carry_out(&self, results: bool) -> Carry<L::History> {
        let ids = &self.state.id;
        let n = self.pair_contact_count();
        let mut carry = Carry {
            pairs: Vec::with_capacity(n),
            results: Vec::with_capacity(if results { n } else { 0 }),
        };
        for (slot, result, history) in self.interacting_pairs() {
            let [a, b] = self.neighbors.pairs[slot];
            let (p, q) = (ids[a as usize], ids[b as usize]);
            carry.pairs.push(Carried {
                key: (p.min(q), p.max(q)),
                forward: p < q,
                result: carry.results.len() as u32,
                history: *history,
            });
            if results {
                carry.results.push(*result);
            }
        }
        carry.pairs.sort_unstable_by_key(|c| c.key);
        carry
    }

    /// Builds the list at the current positions and puts the carried pairs' history (and
    /// results) back, seen from the new first body. The per-slot arrays are sized to the new
    /// list, with a little room to spare (see [`make_room`]).
    fn rebuild_with(&mut self, carry: &Carry<L::History>) {
        let s = &self.state;
        self.neighbors
            .build(&s.position, &s.radius, &s.id, self.scene.periodic.as_ref());
        self.clear_pair_contacts();
        self.reduce_pairs();
        let carried = &carry.pairs;
        if carried.is_empty() {
            return;
        }
        for slot in 0..self.neighbors.pairs.len() {
            let [a, b] = self.neighbors.pairs[slot];
            let ids = &self.state.id;
            let (p, q) = (ids[a as usize], ids[b as usize]);
            let key = (p.min(q), p.max(q));
            let Ok(k) = carried.binary_search_by_key(&key, |c| c.key) else {
                continue;
            };
            let c = &carried[k];
            let mut history = c.history;
            let mut result = carry
                .results
                .get(c.result as usize)
                .copied()
                .unwrap_or_default();
            if c.forward != (p < q) {
                L::swap_bodies(&mut history);
                result = result.swapped();
            }
            self.place_pair_contact(slot, result, history);
        }
    }

    /// Caches m* = m_a·m_b/(m_a + m_b) and R* = r_a·r_b/(r_a + r_b) of every candidate pair
    /// (as [`PairProperties::of_particles`] has them), so that the pair pass does not divide.
    pub(super) fn reduce_pairs(&mut self) {
        let s = &self.state;
        let pairs = &self.neighbors.pairs;
        make_room(&mut self.pair_reduced, pairs.len());
        self.pair_reduced.extend(pairs.iter().map(|[a, b]| {
            let p = PairProperties::of_particles(s, *a as usize, *b as usize);
            [p.reduced_mass, p.reduced_radius]
        }));
    }
}
