//! Sphere–wall contacts, kept sparse: only the contacts, not a slot for every particle and wall.
//!
//! The particle pass goes in fixed chunks of `PARTICLE_CHUNK` particles. Each chunk keeps its
//! wall contacts in particle-index then wall order ([`WallContacts`], with the histories entry
//! for entry in [`WallHistories`]). Each force evaluation a chunk reads the last evaluation's
//! contacts (`old`) and writes this one's (`new`): a particle's contact with wall k takes the
//! history of its old contact with wall k, and a contact that has ended is not written, so its
//! history starts again from zero, as a dense per-particle-and-wall array would have it.
//!
//! Memory: two lists of (4 + 4 + 88 + |H|) bytes per contact, instead of 89 + |H| bytes for
//! every particle and wall. In a box of five walls where a quarter of the particles touch one,
//! that is about 60 B per particle instead of about 600. A list that outgrows its room is given
//! twice its count ([`end`]), so at most twice that once the counts have seen their highs.

use super::forces::PARTICLE_CHUNK;
use super::step::Simulation;
use crate::contact::Law;
use crate::observe::{WallContact, WallContacts};

/// The histories of a chunk's wall contacts, entry for entry with its [`WallContacts`].
#[derive(Clone, Debug)]
pub(super) struct WallHistories<H> {
    pub new: Vec<H>,
    pub old: Vec<H>,
}

impl<H> Default for WallHistories<H> {
    fn default() -> Self {
        WallHistories {
            new: Vec::new(),
            old: Vec::new(),
        }
    }
}

/// Starts a chunk's force evaluation: the last one's contacts become the old ones. Returns the
/// room of the new list, for [`end`].
pub(super) fn begin<H>(contacts: &mut WallContacts, histories: &mut WallHistories<H>) -> usize {
    std::mem::swap(&mut contacts.old, &mut contacts.new);
    contacts.new.clear();
    std::mem::swap(&mut histories.old, &mut histories.new);
    histories.new.clear();
    contacts.new.capacity()
}

/// Ends a chunk's force evaluation. If its contacts outgrew the list's `room`, this gives the
/// list, its histories and the chunk's wall forces room for twice as many and 4 more. A `push`
/// alone would only double the old room, so a chunk whose count wanders would allocate again at
/// nearly each new high, and a soak's heap would step up through the run; with this margin a
/// new high must double the last one that grew it.
pub(super) fn end<H, F>(
    contacts: &mut WallContacts,
    histories: &mut WallHistories<H>,
    forces: &mut Vec<F>,
    room: usize,
) {
    // The three lists are pushed together, an entry per contact: each holds n.
    let n = contacts.new.len();
    if n > room {
        let more = n + 4;
        contacts.new.reserve_exact(more);
        histories.new.reserve_exact(more);
        forces.reserve_exact(more);
    }
}

impl<L: Law> Simulation<'_, L> {
    /// Every current wall contact with its history, in index then wall order.
    pub(super) fn wall_contact_list(&self) -> Vec<(WallContact, L::History)> {
        self.wall_contacts
            .iter()
            .zip(&self.wall_histories)
            .flat_map(|(c, h)| c.new.iter().copied().zip(h.new.iter().copied()))
            .collect()
    }

    /// Moves the wall contacts to the particles' new order: the old particle k is the new
    /// particle `new_of_old[k]`.
    pub(super) fn permute_wall_contacts(&mut self, new_of_old: &[u32]) {
        let mut all = self.wall_contact_list();
        for (c, _) in &mut all {
            c.particle = new_of_old[c.particle as usize];
        }
        self.place_wall_contacts(all);
    }

    /// Puts contacts (by current index) into their chunks, each chunk's in index then wall
    /// order. A particle's contacts come in wall order, and the sort is stable.
    pub(super) fn place_wall_contacts(&mut self, mut all: Vec<(WallContact, L::History)>) {
        all.sort_by_key(|(c, _)| c.particle);
        let chunks = self.state.len().div_ceil(PARTICLE_CHUNK).max(1);
        self.wall_contacts.clear();
        self.wall_contacts
            .resize_with(chunks, WallContacts::default);
        self.wall_histories.clear();
        self.wall_histories
            .resize_with(chunks, WallHistories::default);
        for (c, h) in all {
            let k = c.particle as usize / PARTICLE_CHUNK;
            self.wall_contacts[k].new.push(c);
            self.wall_histories[k].new.push(h);
        }
    }

    /// Whether the contacts are a consistent list for `n` particles and `walls` walls: each
    /// in range, in index then wall order, without repeats.
    pub(super) fn wall_contacts_fit(
        all: &[(WallContact, L::History)],
        n: usize,
        walls: usize,
    ) -> bool {
        all.iter()
            .all(|(c, _)| (c.particle as usize) < n && (c.wall as usize) < walls)
            && all
                .windows(2)
                .all(|w| (w[0].0.particle, w[0].0.wall) < (w[1].0.particle, w[1].0.wall))
    }
}
