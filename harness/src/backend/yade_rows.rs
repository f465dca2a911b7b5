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

/// The dumped positions in the scene's frame, each at its own step ([`Rows::frame_steps`], a
/// cyclic box's frames) or, without them, at its row's step (an agglomeration's, one per row).
pub(super) fn position_frames(rows: &Rows, scene: &Scene) -> Result<Vec<dump::Positions>, String> {
    let n = scene.particles.len();
    let (steps, what): (Vec<u64>, &str) = if rows.frame_steps.is_empty() {
        (rows.rows.iter().map(|r| r[0] as u64).collect(), "rows")
    } else {
        (rows.frame_steps.clone(), "frame steps")
    };
    if rows.frames.len() != steps.len() {
        return Err(format!(
            "rows.json: {} frames of positions for {} {what}",
            rows.frames.len(),
            steps.len()
        ));
    }
    let offset = periodic_offset(scene);
    let mut frames = Vec::with_capacity(rows.frames.len());
    for (step, flat) in steps.into_iter().zip(&rows.frames) {
        if flat.len() != 3 * n {
            return Err(format!(
                "rows.json: step {step}: {} coordinates, expected {}",
                flat.len(),
                3 * n
            ));
        }
        let x = flat
            .chunks(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]) + offset)
            .collect();
        frames.push((step, x));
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

/// A silo's rows `[iter, discharged mass, kinetic energy]` or a pile's `[iter, force on the
/// pile along z, kinetic energy]` as its series; `None` for the other kinds.
pub fn series(rows: &Rows, dt: f64) -> Option<crate::series::Series> {
    let columns: &[&str] = match rows.kind.as_str() {
        "silo" => &crate::measure::silo::COLUMNS,
        "pile" => &crate::measure::pile::COLUMNS,
        _ => return None,
    };
    let mut s = crate::series::Series::new(columns);
    s.rows = rows
        .rows
        .iter()
        .map(|r| vec![r[0] * dt, r[1], r[2]])
        .collect();
    Some(s)
}
