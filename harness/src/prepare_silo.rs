//! `dembench prepare` for a silo case: the fill its discharge starts from, in every code; and
//! for a pile case, the bed it is pushed into (the same pour, into a closed box).
//!
//! The `[silo.fill]` lattice is dropped into the silo with its floor closed (the orifice's
//! polygon filled by a fan of the same outer corners), under gravity and with the case's full
//! contact law, for `duration`. The settled positions are written as the case's `[packing]`,
//! with the solid fraction φ of the fill's core (centres at least 2d from the side walls and
//! the floor and 3d below the top, each sphere counted whole), from which Beverloo's ρ_b = φ·ρ_p
//! is taken.

use crate::case::build::{self, packing_path};
use crate::case::packing::Packing;
use crate::case::schema::{CaseKind, SiloSpec};
use crate::case::Case;
use engine::observe::{Observer, StepView};
use std::path::Path;

/// What a fill produced.
#[derive(Clone, Debug)]
pub struct Filled {
    pub packing: Packing,
    pub path: std::path::PathBuf,
    /// The kinetic energy at the end over M·g·d: how settled the fill is.
    pub kinetic_ratio: f64,
    /// The fill's top, max(z + r) [m].
    pub top: f64,
    pub wall_seconds: f64,
}

#[derive(Default)]
struct Last {
    positions: Vec<[f64; 4]>,
    kinetic: f64,
}

impl Observer for Last {
    /// It reads the particles after the last step only, which is never drifted ahead.
    fn reads_state(&self, _step: u64) -> bool {
        false
    }

    fn observe(&mut self, view: &StepView<'_>) {
        if view.step != view.total_steps {
            return;
        }
        self.positions = crate::prepare::scene_order(view);
        self.kinetic = view.state.translational_energy() + view.state.rotational_energy();
    }
}

/// The solid fraction of the core of a fill in a box of side `width`, and the fill's top.
pub fn core_fraction(positions: &[[f64; 4]], width: f64) -> (f64, f64) {
    let n = positions.len().max(1) as f64;
    let d = 2.0 * positions.iter().map(|p| p[3]).sum::<f64>() / n;
    let top = positions.iter().map(|p| p[2] + p[3]).fold(0.0, f64::max);
    let (lo, hi, z_hi) = (2.0 * d, width - 2.0 * d, top - 3.0 * d);
    let inside = |p: &[f64; 4]| {
        (lo..hi).contains(&p[0]) && (lo..hi).contains(&p[1]) && (2.0 * d..z_hi).contains(&p[2])
    };
    let solid: f64 = positions
        .iter()
        .filter(|p| inside(p))
        .map(|p| 4.0 / 3.0 * std::f64::consts::PI * p[3].powi(3))
        .sum();
    let volume = (hi - lo).max(0.0).powi(2) * (z_hi - 2.0 * d).max(0.0);
    (if volume > 0.0 { solid / volume } else { 0.0 }, top)
}

/// Fills the silo of a case and writes its packing to `out` (the case's `[packing] file` when
/// `None`).
pub fn fill(case: &Case, out: Option<&Path>) -> Result<Filled, String> {
    let f = &case.file;
    let shown = case.path.display();
    // A pile's bed is poured into its box: the silo with a closed floor.
    let pile_box = f.pile.as_ref().map(crate::case::pile::box_spec);
    let table = if pile_box.is_some() { "pile" } else { "silo" };
    let spec = f
        .silo
        .as_ref()
        .or(pile_box.as_ref())
        .ok_or(format!("{shown}: no [silo] or [pile] table"))?;
    let fill = spec.fill.as_ref().ok_or(format!(
        "{shown}: no [{table}.fill] table (duration, lattice)"
    ))?;
    let pack = f
        .packing
        .as_ref()
        .ok_or(format!("{shown}: no [packing] table (file and material)"))?;
    let mut prep = case.clone();
    let p = &mut prep.file;
    p.case.kind = CaseKind::Silo;
    p.packing = None;
    p.particles.clear();
    p.lattices = vec![fill.lattice.clone()];
    p.verify.clear();
    p.compare.clear();
    p.output = Default::default();
    p.time.duration = fill.duration;
    p.pile = None;
    p.silo = Some(SiloSpec {
        orifice: 0.0,
        ..spec.clone()
    });
    let built = build::build(&prep).map_err(|e| format!("fill: {e}"))?;
    let mut last = Last::default();
    let stats = engine::simulation::run(&built.scene, &mut last)
        .map_err(|e| format!("fill of {}: {e}", case.name()))?;
    let (solid_fraction, top) = core_fraction(&last.positions, spec.width);
    let mass: f64 = built.scene.particles.mass.iter().sum();
    let d = 2.0 * fill.lattice.radius;
    let packing = Packing {
        case: case.name().to_string(),
        dimension: 3,
        pressure: 0.0,
        stress: [0.0; 3],
        solid_fraction,
        walls: Vec::new(),
        particles: last.positions,
    };
    let path = out.map_or_else(|| packing_path(case, &pack.file), Path::to_path_buf);
    packing.write(&path)?;
    Ok(Filled {
        packing,
        path,
        kinetic_ratio: last.kinetic / (mass * built.scene.gravity.norm() * d).max(1e-300),
        top,
        wall_seconds: stats.wall_seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A simple cubic lattice of touching spheres (spacing d) fills π/6 of its core, and its top
    /// is the highest centre plus r.
    #[test]
    fn a_simple_cubic_fill_has_the_core_fraction_pi_over_six() {
        let (d, n) = (1.0e-3, 20);
        let positions: Vec<[f64; 4]> = (0..n * n * n)
            .map(|k| {
                let (i, j, l) = (k % n, (k / n) % n, k / (n * n));
                let c = |m: usize| (m as f64 + 0.5) * d;
                [c(i), c(j), c(l), 0.5 * d]
            })
            .collect();
        let (phi, top) = core_fraction(&positions, n as f64 * d);
        assert!((top - n as f64 * d).abs() < 1e-15, "{top}");
        // The core [2d, 18d]² × [2d, 17d] holds 16 × 16 × 15 centres, exactly its volume's worth.
        assert!((phi - std::f64::consts::PI / 6.0).abs() < 1e-12, "{phi}");
    }
}
