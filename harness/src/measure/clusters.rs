//! Clusters of touching particles, the same for every code.
//!
//! Two particles are bonded while they overlap, |x_b − x_a| < a_a + a_b, through the nearest
//! image in a periodic box. A cluster is a connected component of the bond graph (a lone particle
//! is a cluster of size 1), found by union–find over the pairs of a cell list. This is the
//! contact criterion of applications.md §2.4: for Luding's law, whose contacts end at δ = 0 (no
//! non-contact tail), a bond is exactly a contact that carries force. The criterion needs only
//! positions and radii, so it is computed from every code's dumped positions with the same
//! function, and an engine run measured in-process agrees with its own dump.
//!
//! Per frame ([`Stats`]):
//! - `clusters` N_c, with the singletons;
//! - `largest_cluster` S_max [particles];
//! - `mean_cluster_size` ⟨s⟩_w = Σs²/Σs, the weight-average: the size of the cluster a particle
//!   picked at random belongs to (1 for a gas of singletons, N for one cluster);
//! - `coordination` Z = 2·bonds/N.

use engine::boundary::PeriodicBox;
use engine::neighbor::CellList;
use engine::Vec3;

/// The cluster columns of an agglomeration series, after the cooling ones.
pub const COLUMNS: [&str; 4] = [
    "clusters",
    "largest_cluster",
    "mean_cluster_size",
    "coordination",
];

/// The cluster statistics of one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    pub clusters: usize,
    pub largest: usize,
    /// Σs²/Σs.
    pub mean_size: f64,
    pub bonds: usize,
    pub particles: usize,
}

impl Stats {
    /// The row of [`COLUMNS`].
    pub fn row(&self) -> [f64; 4] {
        [
            self.clusters as f64,
            self.largest as f64,
            self.mean_size,
            2.0 * self.bonds as f64 / self.particles.max(1) as f64,
        ]
    }
}

/// A 2D gas at one moment, for a picture coloured by cluster.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize, PartialEq)]
pub struct ClusterSnapshot {
    pub time: f64,
    /// The periodic box: x and z extents [m] (lower corner, upper corner).
    pub box_min: [f64; 2],
    pub box_max: [f64; 2],
    /// [x, z, r, cluster label] per disc, positions wrapped into the box; the label is the
    /// smallest scene index in the disc's cluster.
    pub discs: Vec<[f64; 4]>,
    pub clusters: usize,
    pub largest: usize,
}

/// Union–find with path halving and union by size.
struct Forest {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl Forest {
    fn new(n: usize) -> Self {
        Forest {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    fn root(&mut self, mut i: u32) -> u32 {
        while self.parent[i as usize] != i {
            let grand = self.parent[self.parent[i as usize] as usize];
            self.parent[i as usize] = grand;
            i = grand;
        }
        i
    }

    fn join(&mut self, a: u32, b: u32) {
        let (mut ra, mut rb) = (self.root(a), self.root(b));
        if ra == rb {
            return;
        }
        if self.size[ra as usize] < self.size[rb as usize] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb as usize] = ra;
        self.size[ra as usize] += self.size[rb as usize];
    }
}

/// Each particle's cluster label (the smallest index in its cluster) and the frame's
/// statistics. Positions may lie outside a periodic box: they are wrapped into it first.
pub fn label(
    positions: &[Vec3],
    radii: &[f64],
    periodic: Option<&PeriodicBox>,
) -> (Vec<usize>, Stats) {
    let n = positions.len();
    let wrapped: Vec<Vec3> = match periodic {
        Some(p) => positions
            .iter()
            .map(|x| {
                let mut x = *x;
                p.wrap(&mut x, &mut [0; 3]);
                x
            })
            .collect(),
        None => positions.to_vec(),
    };
    let mut forest = Forest::new(n);
    let mut bonds = 0;
    for_each_bond(&wrapped, radii, periodic, |a, b, _| {
        bonds += 1;
        forest.join(a as u32, b as u32);
    });
    // Labels: the smallest index of each cluster.
    let mut smallest = vec![u32::MAX; n];
    let roots: Vec<u32> = (0..n as u32).map(|i| forest.root(i)).collect();
    for (i, &r) in roots.iter().enumerate() {
        let s = &mut smallest[r as usize];
        *s = (*s).min(i as u32);
    }
    let labels = roots
        .iter()
        .map(|&r| smallest[r as usize] as usize)
        .collect();
    let sizes: Vec<u64> = (0..n)
        .filter(|&i| roots[i] as usize == i)
        .map(|i| forest.size[i] as u64)
        .collect();
    let squares: u64 = sizes.iter().map(|s| s * s).sum();
    let stats = Stats {
        clusters: sizes.len(),
        largest: sizes.iter().copied().max().unwrap_or(0) as usize,
        mean_size: if n == 0 {
            0.0
        } else {
            squares as f64 / n as f64
        },
        bonds,
        particles: n,
    };
    (labels, stats)
}

/// Calls `bond(a, b, x_b − x_a)` once for each overlapping pair a < b, |x_b − x_a| < a_a + a_b
/// (through the nearest image in a periodic box), found from a cell list. The positions must lie
/// in the periodic box, if there is one.
pub fn for_each_bond(
    positions: &[Vec3],
    radii: &[f64],
    periodic: Option<&PeriodicBox>,
    mut bond: impl FnMut(usize, usize, Vec3),
) {
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let mut cells = CellList::default();
    cells.build(positions, 2.0 * r_max, periodic);
    for (a, xa) in positions.iter().enumerate() {
        cells.for_each_near(xa, |cell| {
            for &b in cell {
                let b = b as usize;
                if b <= a {
                    continue;
                }
                let d = match periodic {
                    Some(p) => p.separation(xa, &positions[b]),
                    None => positions[b] - xa,
                };
                let reach = radii[a] + radii[b];
                if d.norm_squared() < reach * reach {
                    bond(a, b, d);
                }
            }
        });
    }
}

/// The statistics of one frame (see [`label`]).
pub fn stats(positions: &[Vec3], radii: &[f64], periodic: Option<&PeriodicBox>) -> Stats {
    label(positions, radii, periodic).1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> PeriodicBox {
        PeriodicBox::new(Vec3::zeros(), Vec3::repeat(1.0), [true; 3])
    }

    #[test]
    fn a_chain_across_the_faces_is_one_cluster() {
        // Five touching spheres of radius 0.05 along x from 0.9, wrapping through x = 1, and
        // two lone ones: a chain counts once, its bonds four times.
        let r = 0.05;
        let mut x: Vec<Vec3> = (0..5)
            .map(|k| Vec3::new((0.9 + 0.099 * k as f64) % 1.0, 0.5, 0.5))
            .collect();
        x.push(Vec3::new(0.5, 0.1, 0.5));
        x.push(Vec3::new(0.5, 0.9, 0.5));
        let radii = vec![r; x.len()];
        let (labels, s) = label(&x, &radii, Some(&unit_box()));
        assert_eq!((s.clusters, s.largest, s.bonds), (3, 5, 4));
        assert_eq!(labels, vec![0, 0, 0, 0, 0, 5, 6]);
        // Σs²/Σs = (25 + 1 + 1)/7.
        assert!((s.mean_size - 27.0 / 7.0).abs() < 1e-15);
        assert!((s.row()[3] - 8.0 / 7.0).abs() < 1e-15);
        // Without the periodic box the chain is cut where it wraps: 0–1 and 2–3–4.
        let open = stats(&x, &radii, None);
        assert_eq!((open.clusters, open.largest, open.bonds), (4, 3, 3));
    }

    #[test]
    fn touching_is_overlapping_and_positions_outside_the_box_are_wrapped() {
        let radii = [0.05, 0.05, 0.05];
        // 0 and 1 overlap by 1e-9 through the y faces, one of them a box length outside;
        // 2 is 1e-9 short of touching 1.
        let x = [
            Vec3::new(0.5, 0.02, 0.5),
            Vec3::new(0.5, 0.92 + 1e-9 - 1.0 + 2.0, 0.5),
            Vec3::new(0.5, 0.82 - 1e-9, 0.5),
        ];
        let s = stats(&x, &radii, Some(&unit_box()));
        assert_eq!((s.clusters, s.largest, s.bonds), (2, 2, 1), "{s:?}");
    }

    #[test]
    fn union_find_agrees_with_a_brute_force_search_on_a_random_gas() {
        let (n, r) = (400, 0.03);
        let mut seed = 7u64;
        let mut uniform = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let x: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(uniform(), uniform(), uniform()))
            .collect();
        let radii = vec![r; n];
        let b = unit_box();
        let (labels, s) = label(&x, &radii, Some(&b));
        // Brute force: every pair, and labels spread until nothing changes.
        let mut bonds = 0;
        let mut brute: Vec<usize> = (0..n).collect();
        let touching = |i: usize, j: usize| b.separation(&x[i], &x[j]).norm() < 2.0 * r;
        for i in 0..n {
            for j in i + 1..n {
                bonds += touching(i, j) as usize;
            }
        }
        loop {
            let mut changed = false;
            for i in 0..n {
                for j in 0..n {
                    if i != j && touching(i, j) && brute[j] < brute[i] {
                        brute[i] = brute[j];
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        assert_eq!(labels, brute);
        assert_eq!(s.bonds, bonds);
        assert!(s.bonds > 50 && s.largest > 3, "a test that bonds: {s:?}");
    }
}
