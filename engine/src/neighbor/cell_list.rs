//! A uniform grid of cubic cells over the particles' bounding box.
//!
//! Particles are binned by a counting sort into a compressed layout (`start`/`items`), so a
//! rebuild reuses its buffers. Any two particles closer than the cell size lie in the same or in
//! adjacent cells.

use crate::Vec3;

/// The largest number of cells per particle before the cell size is enlarged; this bounds the
/// memory when a few particles fly far from the rest.
const MAX_CELLS_PER_PARTICLE: usize = 8;

/// A cell list.
#[derive(Clone, Debug, Default)]
pub struct CellList {
    origin: Vec3,
    cell_size: f64,
    dims: [usize; 3],
    /// `start[c]..start[c + 1]` indexes `items` for cell c.
    start: Vec<u32>,
    items: Vec<u32>,
    cell_of: Vec<u32>,
}

impl CellList {
    /// Bins the positions into cells no smaller than `min_cell_size`.
    pub fn build(&mut self, positions: &[Vec3], min_cell_size: f64) {
        let n = positions.len();
        let (lo, hi) = positions.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), x| (lo.inf(x), hi.sup(x)),
        );
        let extent = if n == 0 { Vec3::zeros() } else { hi - lo };
        let mut cell = min_cell_size.max(f64::MIN_POSITIVE);
        let max_cells = MAX_CELLS_PER_PARTICLE * n + 64;
        let dims = loop {
            let d = [0, 1, 2].map(|k| (extent[k] / cell).floor() as usize + 1);
            if d[0].saturating_mul(d[1]).saturating_mul(d[2]) <= max_cells {
                break d;
            }
            cell *= 1.5;
        };
        self.origin = if n == 0 { Vec3::zeros() } else { lo };
        self.cell_size = cell;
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
            let c = ((x[k] - self.origin[k]) / self.cell_size).floor();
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

    /// Calls `f` with the particles of every cell adjacent to (or equal to) the cell of `x`.
    pub fn for_each_near(&self, x: &Vec3, mut f: impl FnMut(&[u32])) {
        let c = self.coords(x);
        let range = |k: usize| c[k].saturating_sub(1)..=(c[k] + 1).min(self.dims[k] - 1);
        for cz in range(2) {
            for cy in range(1) {
                for cx in range(0) {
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

    /// The cell edge length [m].
    pub fn cell_size(&self) -> f64 {
        self.cell_size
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
        cells.build(&positions, 0.2);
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
        cells.build(&positions, 1.0e-3);
        assert!(cells.start.len() <= MAX_CELLS_PER_PARTICLE * 2 + 65);
    }
}
