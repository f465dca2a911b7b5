//! A uniform grid of cells over the particles' bounding box.
//!
//! Particles are binned by a counting sort into a compressed layout (`start`/`items`), so a
//! rebuild reuses its buffers. Any two particles closer than the cell size lie in the same or in
//! adjacent cells. Along a periodic axis the grid spans the box exactly (the cells may then be
//! longer than wide) and the cells of one face neighbour those of the opposite face.

use crate::boundary::PeriodicBox;
use crate::Vec3;

/// The largest number of cells per particle before the cell size is enlarged; this bounds the
/// memory when a few particles fly far from the rest.
const MAX_CELLS_PER_PARTICLE: usize = 8;

/// A cell list.
#[derive(Clone, Debug, Default)]
pub struct CellList {
    origin: Vec3,
    /// The cell's edge along each axis [m].
    size: Vec3,
    dims: [usize; 3],
    periodic: [bool; 3],
    /// `start[c]..start[c + 1]` indexes `items` for cell c.
    start: Vec<u32>,
    items: Vec<u32>,
    cell_of: Vec<u32>,
}

impl CellList {
    /// Bins the positions into cells no smaller than `min_cell_size`; along the periodic axes of
    /// `periodic` the grid spans its box, whose positions must lie in [lo, hi).
    pub fn build(
        &mut self,
        positions: &[Vec3],
        min_cell_size: f64,
        periodic: Option<&PeriodicBox>,
    ) {
        let n = positions.len();
        let (mut lo, hi) = positions.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), x| (lo.inf(x), hi.sup(x)),
        );
        let mut extent = if n == 0 { Vec3::zeros() } else { hi - lo };
        self.periodic = [false; 3];
        if let Some(b) = periodic {
            for k in (0..3).filter(|&k| b.periodic[k]) {
                self.periodic[k] = true;
                lo[k] = b.lo[k];
                extent[k] = b.length(k);
            }
        }
        let mut cell = min_cell_size.max(f64::MIN_POSITIVE);
        let max_cells = MAX_CELLS_PER_PARTICLE * n + 64;
        let dims_for = |cell: f64| {
            [0, 1, 2].map(|k| {
                // `as usize` saturates (a spread of 1e300 m, or NaN for an infinite one), so
                // the sums saturate too and the loop below enlarges the cell until they fit.
                let whole = (extent[k] / cell).floor() as usize;
                if self.periodic[k] {
                    // Whole cells over the box, each at least `cell` long.
                    whole.max(1)
                } else {
                    whole.saturating_add(1)
                }
            })
        };
        let dims = loop {
            let d = dims_for(cell);
            // An infinite cell is one cell along every finite axis: the loop ends.
            if d[0].saturating_mul(d[1]).saturating_mul(d[2]) <= max_cells || cell.is_infinite() {
                break d;
            }
            cell *= 1.5;
        };
        self.origin = if n == 0 && periodic.is_none() {
            Vec3::zeros()
        } else {
            lo
        };
        self.size = Vec3::from_fn(|k, _| {
            if self.periodic[k] {
                extent[k] / dims[k] as f64
            } else {
                cell
            }
        });
        self.dims = dims;
        let cells = dims[0] * dims[1] * dims[2];
        self.start.clear();
        self.start.resize(cells + 1, 0);
        self.cell_of.clear();
        for x in positions {
            let c = self.cell_index(self.coords(x));
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        self.items.clear();
        self.items.resize(n, 0);
        let mut fill = self.start.clone();
        for (i, c) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[*c as usize];
            self.items[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    /// Integer cell coordinates of a point, clamped into the grid.
    pub fn coords(&self, x: &Vec3) -> [usize; 3] {
        [0, 1, 2].map(|k| {
            let c = ((x[k] - self.origin[k]) / self.size[k]).floor();
            (c.max(0.0) as usize).min(self.dims[k] - 1)
        })
    }

    fn cell_index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// The particles of the cell at `c`.
    pub fn cell(&self, c: [usize; 3]) -> &[u32] {
        let i = self.cell_index(c);
        &self.items[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The cell coordinates next to (and equal to) `c` along axis k, each once: across the box
    /// along a periodic axis, clipped at the grid's edge along another.
    fn neighbours(&self, c: [usize; 3], k: usize) -> ([usize; 3], usize) {
        let d = self.dims[k];
        let mut out = [c[k]; 3];
        let mut len = 1;
        if self.periodic[k] {
            for o in [d - 1, 1] {
                let j = (c[k] + o) % d;
                if !out[..len].contains(&j) {
                    out[len] = j;
                    len += 1;
                }
            }
        } else {
            if c[k] > 0 {
                out[len] = c[k] - 1;
                len += 1;
            }
            if c[k] + 1 < d {
                out[len] = c[k] + 1;
                len += 1;
            }
        }
        (out, len)
    }

    /// Calls `f` with the particles of every cell adjacent to (or equal to) the cell of `x`,
    /// each cell once.
    pub fn for_each_near(&self, x: &Vec3, mut f: impl FnMut(&[u32])) {
        let c = self.coords(x);
        let (xs, nx) = self.neighbours(c, 0);
        let (ys, ny) = self.neighbours(c, 1);
        let (zs, nz) = self.neighbours(c, 2);
        for &cz in &zs[..nz] {
            for &cy in &ys[..ny] {
                for &cx in &xs[..nx] {
                    f(self.cell([cx, cy, cz]));
                }
            }
        }
    }

    /// Every particle, cell by cell (cells in x, then y, then z order), in index order within
    /// a cell: an order in which neighbours in space are near in memory.
    pub fn items(&self) -> &[u32] {
        &self.items
    }

    /// The cell edge lengths [m].
    pub fn cell_size(&self) -> Vec3 {
        self.size
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_particle_is_binned_once_and_found_near_itself() {
        let positions: Vec<Vec3> = (0..50)
            .map(|i| {
                let f = i as f64;
                Vec3::new((f * 0.37).sin(), (f * 0.71).cos(), f * 0.01)
            })
            .collect();
        let mut cells = CellList::default();
        cells.build(&positions, 0.2, None);
        let mut seen = vec![0; positions.len()];
        for (i, x) in positions.iter().enumerate() {
            let mut found = false;
            cells.for_each_near(x, |items| found |= items.contains(&(i as u32)));
            assert!(found);
            seen[i] += cells
                .cell(cells.coords(x))
                .iter()
                .filter(|&&j| j == i as u32)
                .count();
        }
        assert!(seen.iter().all(|&s| s == 1));
    }

    #[test]
    fn a_far_particle_does_not_blow_up_the_grid() {
        let positions = vec![Vec3::zeros(), Vec3::new(1.0e6, 1.0e6, 1.0e6)];
        let mut cells = CellList::default();
        cells.build(&positions, 1.0e-3, None);
        assert!(cells.start.len() <= MAX_CELLS_PER_PARTICLE * 2 + 65);
    }

    #[test]
    fn spreads_past_usize_and_infinity_give_a_small_grid() {
        // 1e302 m over 1 mm cells is more cells than usize holds; an infinite spread has no
        // finite cell at all. Both once overflowed the count (an index out of bounds).
        for far in [1.0e302, f64::INFINITY] {
            let positions = vec![
                Vec3::zeros(),
                Vec3::new(far, 0.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ];
            let mut cells = CellList::default();
            cells.build(&positions, 1.0e-3, None);
            assert!(cells.start.len() <= MAX_CELLS_PER_PARTICLE * 3 + 65);
            let binned: usize = (0..positions.len())
                .map(|i| cells.cell(cells.coords(&positions[i])).len())
                .sum();
            assert!(
                binned >= positions.len(),
                "{far}: every particle is in a cell"
            );
        }
    }
}
