//! The Verlet list: candidate pairs within r_i + r_j + range + skin, found through the cell list
//! (range is the contact law's reach beyond touching, 0 for a contact law).
//!
//! Besides the pairs (i < j, sorted by i then j) it keeps, for each particle, the list of the
//! pair slots it takes part in (`incidence`), ordered by the partner's id, so that per-particle
//! force sums run in parallel and in a fixed order: results depend neither on the number of
//! threads nor on the order of the particles in memory.

use super::CellList;
use crate::boundary::PeriodicBox;
use crate::state::{fit, make_room};
use crate::Vec3;
use rayon::prelude::*;

/// Particles per block of the pair search (a job for one thread, and one vector of pairs).
const BUILD_BLOCK: usize = 1024;

/// A Verlet neighbour list with its rebuild criterion.
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// The skin distance [m] added to the contact reach.
    pub skin: f64,
    /// The contact law's range [m]: how far beyond touching a pair interacts.
    pub range: f64,
    /// Candidate pairs (i, j), i < j, sorted.
    pub pairs: Vec<[u32; 2]>,
    /// `incidence[incidence_start[i]..incidence_start[i+1]]` are entries 2·pair + side, where side
    /// is 0 when particle i is the pair's first body and 1 when it is the second, ordered by the
    /// partner's id.
    pub incidence_start: Vec<u32>,
    pub incidence: Vec<u32>,
    /// Number of rebuilds so far.
    pub rebuilds: u64,
    reference: Vec<Vec3>,
    cells: CellList,
}

impl NeighborList {
    /// An empty list with the given skin [m], for a contact law (range 0).
    pub fn new(skin: f64) -> Self {
        Self::with_range(skin, 0.0)
    }

    /// An empty list with the given skin and law range [m].
    pub fn with_range(skin: f64, range: f64) -> Self {
        NeighborList {
            skin,
            range,
            ..Default::default()
        }
    }

    /// Whether any particle moved more than skin/2 since the last build.
    pub fn needs_rebuild(&self, positions: &[Vec3]) -> bool {
        if self.reference.len() != positions.len() {
            return true;
        }
        let moved = positions
            .par_iter()
            .zip(self.reference.par_iter())
            .map(|(x, x0)| (x - x0).norm_squared())
            .reduce(|| 0.0, f64::max);
        self.moved_too_far(moved)
    }

    /// Whether a largest squared displacement `moved` since the last build calls for a rebuild.
    pub fn moved_too_far(&self, moved: f64) -> bool {
        moved > 0.25 * self.skin * self.skin
    }

    /// The positions at the last build.
    pub fn reference(&self) -> &[Vec3] {
        &self.reference
    }

    /// The particles in a spatial order (cell by cell, see [`CellList::items`]), for particles
    /// at these positions: the order a rebuild may sort them into, so that neighbours in space
    /// are near in memory.
    pub fn spatial_order(
        &mut self,
        positions: &[Vec3],
        radii: &[f64],
        periodic: Option<&PeriodicBox>,
    ) -> Vec<usize> {
        let r_max = radii.iter().copied().fold(0.0, f64::max);
        self.cells
            .build(positions, 2.0 * r_max + self.range + self.skin, periodic);
        self.cells.items().iter().map(|&i| i as usize).collect()
    }

    /// Rebuilds the pair list for the given positions, radii and particle ids; with a
    /// periodic box (positions in [lo, hi) along its periodic axes), pairs meet through their
    /// nearest images.
    pub fn build(
        &mut self,
        positions: &[Vec3],
        radii: &[f64],
        ids: &[u32],
        periodic: Option<&PeriodicBox>,
    ) {
        let r_max = radii.iter().copied().fold(0.0, f64::max);
        // With range 0 the sums below are the exact contact-law reach, r_i + r_j + skin.
        let skin = self.range + self.skin;
        self.cells.build(positions, 2.0 * r_max + skin, periodic);
        let cells = &self.cells;
        // Found in blocks of particles, each block's pairs in one vector (a vector per particle
        // would cost its header and its spare capacity, per particle, at every rebuild).
        let blocks: Vec<Vec<[u32; 2]>> = positions
            .par_chunks(BUILD_BLOCK)
            .enumerate()
            .map(|(block, xs)| {
                let mut found = Vec::new();
                let mut near = Vec::new();
                for (k, xi) in xs.iter().enumerate() {
                    let i = block * BUILD_BLOCK + k;
                    near.clear();
                    cells.for_each_near(xi, |items| {
                        for &j in items {
                            let j_us = j as usize;
                            if j_us > i {
                                let reach = radii[i] + radii[j_us] + skin;
                                let d = match periodic {
                                    Some(b) => b.separation(xi, &positions[j_us]),
                                    None => positions[j_us] - xi,
                                };
                                if d.norm_squared() < reach * reach {
                                    near.push(j);
                                }
                            }
                        }
                    });
                    near.sort_unstable();
                    found.extend(near.iter().map(|&j| [i as u32, j]));
                }
                found.shrink_to_fit();
                found
            })
            .collect();
        let total = blocks.iter().map(Vec::len).sum();
        make_room(&mut self.pairs, total);
        for block in blocks {
            self.pairs.extend_from_slice(&block);
        }
        self.build_incidence(positions.len(), ids);
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.rebuilds += 1;
    }

    /// A list as an earlier [`build`](Self::build) left it (its pairs, the positions it was
    /// built at, the rebuilds so far), for particles with these ids: a checkpoint's list.
    pub fn restore(
        &mut self,
        pairs: Vec<[u32; 2]>,
        reference: Vec<Vec3>,
        rebuilds: u64,
        ids: &[u32],
    ) {
        self.pairs = pairs;
        self.build_incidence(ids.len(), ids);
        self.reference = reference;
        self.rebuilds = rebuilds;
    }

    fn build_incidence(&mut self, n: usize, ids: &[u32]) {
        self.incidence_start.clear();
        self.incidence_start.resize(n + 1, 0);
        for [i, j] in &self.pairs {
            self.incidence_start[*i as usize + 1] += 1;
            self.incidence_start[*j as usize + 1] += 1;
        }
        for k in 0..n {
            self.incidence_start[k + 1] += self.incidence_start[k];
        }
        fit(&mut self.incidence, 2 * self.pairs.len(), 0);
        let mut fill = self.incidence_start.clone();
        for (p, [i, j]) in self.pairs.iter().enumerate() {
            for (side, body) in [(0, *i), (1, *j)] {
                let slot = &mut fill[body as usize];
                self.incidence[*slot as usize] = 2 * p as u32 + side;
                *slot += 1;
            }
        }
        // In pair order, a particle's entries are by partner index; by id they are the same order
        // until particles are reordered (then the sort does the work).
        let pairs = &self.pairs;
        let partner = |e: &u32| ids[pairs[(e / 2) as usize][(1 - e % 2) as usize] as usize];
        for i in 0..n {
            let (a, b) = (self.incidence_start[i], self.incidence_start[i + 1]);
            self.incidence[a as usize..b as usize].sort_unstable_by_key(partner);
        }
    }

    /// The pair slots particle `i` takes part in, as 2·pair + side.
    #[inline(always)]
    pub fn incident(&self, i: usize) -> &[u32] {
        &self.incidence[self.incidence_start[i] as usize..self.incidence_start[i + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The list must hold exactly the pairs a brute-force search finds.
    #[test]
    fn matches_brute_force_search() {
        let mut state = 12345u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 400;
        let positions: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rnd(), rnd(), 0.3 * rnd()) * 0.02)
            .collect();
        let radii: Vec<f64> = (0..n).map(|_| 4.0e-4 + 6.0e-4 * rnd()).collect();
        let mut list = NeighborList::new(2.0e-4);
        let ids: Vec<u32> = (0..n as u32).collect();
        list.build(&positions, &radii, &ids, None);
        let mut brute = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                let reach = radii[i] + radii[j] + 2.0e-4;
                if (positions[j] - positions[i]).norm_squared() < reach * reach {
                    brute.push([i as u32, j as u32]);
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(list.pairs, brute);
        for i in 0..n {
            for &e in list.incident(i) {
                assert_eq!(list.pairs[(e / 2) as usize][(e % 2) as usize], i as u32);
            }
        }
        assert!(!list.needs_rebuild(&positions));
        // A law's range widens the reach as the skin does.
        let mut ranged = NeighborList::with_range(1.0e-4, 1.0e-4);
        ranged.build(&positions, &radii, &ids, None);
        assert_eq!(ranged.pairs, brute);
        // With other ids, each particle's entries follow its partners' ids.
        let reversed: Vec<u32> = (0..n as u32).rev().collect();
        let mut by_id = NeighborList::new(2.0e-4);
        by_id.build(&positions, &radii, &reversed, None);
        for i in 0..n {
            let partners: Vec<u32> = by_id
                .incident(i)
                .iter()
                .map(|e| reversed[by_id.pairs[(e / 2) as usize][(1 - e % 2) as usize] as usize])
                .collect();
            assert!(partners.windows(2).all(|w| w[0] < w[1]), "particle {i}");
        }
        let mut moved = positions.clone();
        moved[7].x += 1.01e-4;
        assert!(list.needs_rebuild(&moved));
    }

    /// Across periodic faces the list holds exactly the pairs whose nearest images are within
    /// reach, for boxes of one, two and many cells along an axis.
    #[test]
    fn periodic_pairs_match_a_nearest_image_search() {
        let mut state = 777u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (r, skin) = (5.0e-4, 2.0e-4);
        // Lengths of 2.2, 4.5 and 30 reaches: one, two and many cells.
        for (lx, ly, lz) in [
            (2.7e-3, 2.7e-3, 2.7e-3),
            (5.4e-3, 3.0e-2, 2.7e-3),
            (3.6e-2, 1.0e-2, 5.4e-3),
        ] {
            let b = PeriodicBox::new(Vec3::zeros(), Vec3::new(lx, ly, lz), [true, true, true]);
            let n = 300;
            let positions: Vec<Vec3> = (0..n)
                .map(|_| Vec3::new(rnd() * lx, rnd() * ly, rnd() * lz))
                .collect();
            let radii = vec![r; n];
            let ids: Vec<u32> = (0..n as u32).collect();
            let mut list = NeighborList::new(skin);
            list.build(&positions, &radii, &ids, Some(&b));
            let reach = 2.0 * r + skin;
            let mut brute = Vec::new();
            for i in 0..n {
                for j in i + 1..n {
                    if b.separation(&positions[i], &positions[j]).norm() < reach {
                        brute.push([i as u32, j as u32]);
                    }
                }
            }
            assert!(!brute.is_empty());
            assert_eq!(list.pairs, brute, "box {lx} × {ly} × {lz}");
        }
    }
}
