//! What a YADE script writes (`rows.json`: its rows, an agglomeration's frames of positions
//! and the seconds of its main loop), read back in the scene's frame.

use super::dump;
use engine::simulation::Scene;
use engine::Vec3;
use std::path::Path;

/// The shift of positions into YADE's periodic cell, which starts at the origin: the box's lo
/// (zero for an open scene).
pub(super) fn periodic_offset(scene: &Scene) -> Vec3 {
    scene.periodic.map_or(Vec3::zeros(), |p| p.lo)
}

/// What a YADE script writes: its rows and the seconds of its main loop.
#[derive(serde::Deserialize)]
pub struct Rows {
    pub kind: String,
    pub rows: Vec<Vec<f64>>,
    /// An agglomeration's positions at each row: x, y, z of each body in turn.
    #[serde(default)]
    pub frames: Vec<Vec<f64>>,
    /// The steps of the frames, where they are not those of the rows (a cyclic box's).
    #[serde(default)]
    pub frame_steps: Vec<u64>,
    pub loop_seconds: f64,
}

/// The positions of an agglomeration's rows, each at its row's step, in the scene's frame.
pub(super) fn position_frames(rows: &Rows, scene: &Scene) -> Result<Vec<dump::Positions>, String> {
    let n = scene.particles.len();
    if rows.frames.len() != rows.rows.len() {
        return Err(format!(
            "rows.json: {} frames of positions for {} rows",
            rows.frames.len(),
            rows.rows.len()
        ));
    }
    let offset = periodic_offset(scene);
    let mut frames = Vec::with_capacity(rows.frames.len());
    for (row, flat) in rows.rows.iter().zip(&rows.frames) {
        if flat.len() != 3 * n {
            return Err(format!(
                "rows.json: step {}: {} coordinates, expected {}",
                row[0],
                flat.len(),
                3 * n
            ));
        }
        let x = flat
            .chunks(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]) + offset)
            .collect();
        frames.push((row[0] as u64, x));
    }
    frames.sort_by_key(|f: &dump::Positions| f.0);
    frames.dedup_by_key(|f| f.0);
    Ok(frames)
}

/// The frames of `count` bodies at their own steps ([`Rows::frame_steps`]), in the scene's frame
/// (an open box's).
pub(super) fn stepped_frames(rows: &Rows, count: usize) -> Result<Vec<dump::Positions>, String> {
    if rows.frames.len() != rows.frame_steps.len() {
        return Err(format!(
            "rows.json: {} frames of positions for {} frame steps",
            rows.frames.len(),
            rows.frame_steps.len()
        ));
    }
    let mut frames = Vec::with_capacity(rows.frames.len());
    for (step, flat) in rows.frame_steps.iter().zip(&rows.frames) {
        if flat.len() != 3 * count {
            return Err(format!(
                "rows.json: step {step}: {} coordinates, expected {}",
                flat.len(),
                3 * count
            ));
        }
        let x = flat
            .chunks(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect();
        frames.push((*step, x));
    }
    frames.sort_by_key(|f: &dump::Positions| f.0);
    frames.dedup_by_key(|f| f.0);
    Ok(frames)
}

/// Reads `rows.json`.
pub fn read_rows(dir: &Path) -> Result<Rows, String> {
    let path = dir.join("rows.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}
