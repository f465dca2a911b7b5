//! Sphere–sphere contacts, kept sparse: a result and a history for the interacting pairs only,
//! not for every candidate pair of the neighbour list.
//!
//! The pair pass goes in fixed blocks of [`PAIR_BLOCK`] consecutive slots of the list. Each
//! block keeps its interacting pairs in slot order ([`PairContacts`], with the histories entry
//! for entry in [`PairHistories`]), and every slot holds a 2-byte local index
//! (`Simulation::pair_local`): 0 for a pair apart, k + 1 for the block's contact k. The block's
//! results start with a zero entry, so the particle pass reaches any slot's result through its
//! local index without a branch, and a pair apart adds that zero, as a dense array of results
//! would have it (the sums are the same, bit for bit).
//!
//! Each force evaluation a block copies its histories to its thread's scratch and writes this
//! evaluation's contacts in their place: a pair in contact takes its old history through its
//! old local index (the zero entry, a fresh history, for a pair that was apart), and a contact
//! that has ended is not written, so its history starts again from zero.
//!
//! Memory per candidate pair: 2 bytes; per contact: its slot, result and history, 2 + 88 + |H|
//! bytes, plus a scratch of one block's histories per thread. A dense layout held 89 + |H|
//! bytes for every candidate.

use super::step::Simulation;
use crate::contact::Law;
use crate::observe::{PairContacts, PairResult};
use crate::state::fit;
use std::sync::Mutex;

/// Slots per block of the pair pass. A slot's place in its block fits the 2-byte local index.
pub(super) const PAIR_BLOCK: usize = 512;
const _: () = assert!(PAIR_BLOCK < u16::MAX as usize);

/// A block's histories, entry for entry with its results: `[0]` is a fresh history, what a
/// pair that was apart starts from.
pub(super) type PairHistories<H> = Vec<H>;

/// The empty histories of a block.
pub(super) fn no_histories<H: Default>() -> PairHistories<H> {
    vec![H::default()]
}

/// One block's old histories per worker thread, and one for a caller outside the pool.
pub(super) struct Scratch<H>(Vec<Mutex<Vec<H>>>);

impl<H> Scratch<H> {
    pub fn new() -> Self {
        Scratch(Vec::new())
    }

    /// One scratch per thread of the current pool, and one more (allocated once).
    pub fn size_to_pool(&mut self) {
        let n = rayon::current_num_threads() + 1;
        if self.0.len() != n {
            self.0 = (0..n).map(|_| Mutex::new(Vec::new())).collect();
        }
    }

    /// Starts a block's force evaluation on this thread: the block's histories move to the
    /// thread's scratch, which is returned, and the block has no contact yet. A scratch is
    /// only ever held by its own thread, so the lock never waits.
    pub fn begin<'s>(
        &'s self,
        contacts: &mut PairContacts,
        histories: &mut PairHistories<H>,
    ) -> std::sync::MutexGuard<'s, Vec<H>>
    where
        H: Copy,
    {
        let t = rayon::current_thread_index().map_or(0, |t| t + 1) % self.0.len();
        let mut old = self.0[t].lock().unwrap_or_else(|e| e.into_inner());
        old.clear();
        old.extend_from_slice(histories);
        histories.truncate(1);
        contacts.slot.clear();
        contacts.results.truncate(1);
        old
    }
}

/// A candidate pair in contact: its slot, its last result and its history.
pub(super) type PairEntry<H> = (u32, PairResult, H);

/// The result of the pair at `slot`: its block's zero entry for a pair apart.
#[inline(always)]
pub(super) fn result_at<'c>(
    contacts: &'c [PairContacts],
    local: &[u16],
    slot: usize,
) -> &'c PairResult {
    &contacts[slot / PAIR_BLOCK].results[local[slot] as usize]
}

impl<L: Law> Simulation<'_, L> {
    /// Sizes the blocks and the local indices to the neighbour list, with no pair in contact.
    /// The blocks keep their arrays' capacity.
    pub(super) fn clear_pair_contacts(&mut self) {
        let n_pairs = self.neighbors.pairs.len();
        let blocks = n_pairs.div_ceil(PAIR_BLOCK);
        self.pair_contacts.truncate(blocks);
        for (b, c) in self.pair_contacts.iter_mut().enumerate() {
            c.base = b * PAIR_BLOCK;
            c.slot.clear();
            c.results.truncate(1);
        }
        let have = self.pair_contacts.len();
        self.pair_contacts
            .extend((have..blocks).map(|b| PairContacts::new(b * PAIR_BLOCK)));
        self.pair_histories.truncate(blocks);
        for h in &mut self.pair_histories {
            h.truncate(1);
        }
        self.pair_histories.resize_with(blocks, no_histories);
        fit(&mut self.pair_local, n_pairs, 0);
    }

    /// Adds a contact at `slot`, after every contact already placed (slots in increasing order).
    pub(super) fn place_pair_contact(&mut self, slot: usize, result: PairResult, h: L::History) {
        let (b, k) = (slot / PAIR_BLOCK, slot % PAIR_BLOCK);
        let contacts = &mut self.pair_contacts[b];
        contacts.slot.push(k as u16);
        contacts.results.push(result);
        self.pair_histories[b].push(h);
        self.pair_local[slot] = contacts.slot.len() as u16;
    }

    /// Every interacting pair: its slot, result and history, in slot order.
    pub(super) fn interacting_pairs(
        &self,
    ) -> impl Iterator<Item = (usize, &PairResult, &L::History)> + '_ {
        self.pair_contacts
            .iter()
            .zip(&self.pair_histories)
            .flat_map(|(c, h)| c.iter().zip(&h[1..]).map(|((slot, r), h)| (slot, r, h)))
    }

    /// Every interacting pair with its slot, result and history, in slot order.
    pub(super) fn pair_contact_list(&self) -> Vec<PairEntry<L::History>> {
        self.interacting_pairs()
            .map(|(slot, r, h)| (slot as u32, *r, *h))
            .collect()
    }

    /// The number of interacting pairs.
    pub(super) fn pair_contact_count(&self) -> usize {
        self.pair_contacts.iter().map(PairContacts::len).sum()
    }

    /// The history of the pair at `slot`, if it interacts.
    pub(super) fn pair_history_at(&self, slot: usize) -> Option<&L::History> {
        let local = *self.pair_local.get(slot)? as usize;
        if local == 0 {
            return None;
        }
        self.pair_histories.get(slot / PAIR_BLOCK)?.get(local)
    }

    /// Whether the contacts are a consistent list for `n_pairs` candidate pairs: each slot in
    /// range, in increasing order.
    pub(super) fn pair_contacts_fit(all: &[PairEntry<L::History>], n_pairs: usize) -> bool {
        all.iter().all(|(slot, ..)| (*slot as usize) < n_pairs)
            && all.windows(2).all(|w| w[0].0 < w[1].0)
    }

    /// Puts the contacts of a consistent list back (see [`Self::pair_contacts_fit`]).
    pub(super) fn place_pair_contacts(&mut self, all: Vec<PairEntry<L::History>>) {
        self.clear_pair_contacts();
        for (slot, result, h) in all {
            self.place_pair_contact(slot as usize, result, h);
        }
    }
}
