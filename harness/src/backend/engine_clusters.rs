//! The engine's record of an agglomerating gas: the clusters of every row
//! ([`crate::measure::clusters`]) and, in 2D, snapshots of the discs by cluster for the report
//! (`engine/clusters/snapshot-*.json`, [`ClusterSnapshot`]) when the number of clusters first falls to
//! 80, 50 and 20 % of the particles, and at the end.

use crate::measure::clusters::{self, ClusterSnapshot};
use engine::dimension::Dimension;
use engine::observe::StepView;
use engine::Vec3;
use std::path::{Path, PathBuf};

/// The shares N_c/N at which a 2D snapshot is written, falling.
const SNAPSHOT_SHARES: [f64; 3] = [0.8, 0.5, 0.2];

pub struct ClusterRecorder {
    /// Where 2D snapshots go; `None` in 3D.
    dir: Option<PathBuf>,
    /// The shares still to snapshot, falling.
    pending: Vec<f64>,
}

impl ClusterRecorder {
    pub fn new(engine_dir: &Path, dimension: Dimension) -> Self {
        ClusterRecorder {
            dir: (dimension == Dimension::Two).then(|| engine_dir.join("clusters")),
            pending: SNAPSHOT_SHARES.to_vec(),
        }
    }

    /// The shares still to snapshot, for a checkpoint.
    pub fn pending(&self) -> &[f64] {
        &self.pending
    }

    /// Continues from a checkpoint's pending shares.
    pub fn resume(&mut self, pending: Vec<f64>) {
        self.pending = pending;
    }

    /// The cluster columns of the view's row, writing a snapshot where one is due.
    pub fn observe(&mut self, view: &StepView<'_>) -> Result<[f64; 4], String> {
        let s = view.state;
        // In the scene's order, so that a cluster's label is its smallest scene index.
        let (x, r): (Vec<Vec3>, Vec<f64>) = (0..s.len())
            .map(|k| (s.position[view.index(k)], s.radius[view.index(k)]))
            .unzip();
        let (labels, stats) = clusters::label(&x, &r, view.periodic);
        let Some(dir) = &self.dir else {
            return Ok(stats.row());
        };
        let n = s.len().max(1) as f64;
        let mut due = None;
        while self
            .pending
            .first()
            .is_some_and(|share| stats.clusters as f64 <= share * n)
        {
            due = Some(self.pending.remove(0));
        }
        // Numbered in time order: snapshot-1-nc80, snapshot-2-nc50, …, snapshot-k-end.
        let order = SNAPSHOT_SHARES.len() - self.pending.len();
        let name = match due {
            Some(share) => format!("snapshot-{order}-nc{:02.0}.json", 100.0 * share),
            None if view.step == view.total_steps => format!("snapshot-{}-end.json", order + 1),
            None => return Ok(stats.row()),
        };
        let periodic = view.periodic;
        let discs = x
            .iter()
            .zip(&r)
            .zip(&labels)
            .map(|((x, r), label)| {
                let mut x = *x;
                if let Some(p) = periodic {
                    p.wrap(&mut x, &mut [0; 3]);
                }
                [x.x, x.z, *r, *label as f64]
            })
            .collect();
        let (lo, hi) = periodic.map_or(([0.0; 2], [0.0; 2]), |p| {
            ([p.lo.x, p.lo.z], [p.hi.x, p.hi.z])
        });
        let snap = ClusterSnapshot {
            time: view.time,
            box_min: lo,
            box_max: hi,
            discs,
            clusters: stats.clusters,
            largest: stats.largest,
        };
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let path = dir.join(name);
        let text = serde_json::to_string(&snap).map_err(|e| e.to_string())?;
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(stats.row())
    }
}
