//! `dembench prepare CASE`: makes the packing a biaxial case starts from.
//!
//! 1. A seeded random loose packing ([`crate::case::packing::loose`]) in a box of the case's
//!    aspect ratio at the case's low solid fraction.
//! 2. Isotropic compression: the left, bottom (and front) walls stay fixed; the right, top (and
//!    back) walls are stress-controlled at the target pressure p₀, with the preparation's wall
//!    mass and damping, for `duration`, without gravity and (unless `friction = true`) without
//!    friction, which gives a dense packing.
//! 3. The final particle positions and wall points are written with the measured stress, so
//!    that every code starts from the same state, at rest.

use crate::case::build::{self, packing_path};
use crate::case::packing::{self, Packing};
use crate::case::schema::{CaseKind, ParticleSpec, WallControlSpec, WallSpec};
use crate::case::Case;
use engine::dimension::Dimension;
use engine::observe::{stress, Observer, StepView};
use std::path::{Path, PathBuf};

/// What a preparation produced.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub packing: Packing,
    pub path: PathBuf,
    /// Final kinetic energy over the elastic energy.
    pub kinetic_to_elastic: f64,
    pub wall_seconds: f64,
}

/// Every particle's centre and radius, [x, y, z, r], in the scene's order (wherever the engine
/// keeps each one now).
pub fn scene_order(view: &StepView<'_>) -> Vec<[f64; 4]> {
    let s = view.state;
    (0..s.len())
        .map(|k| {
            let i = view.index(k);
            let x = s.position[i];
            [x.x, x.y, x.z, s.radius[i]]
        })
        .collect()
}

struct Final {
    positions: Vec<[f64; 4]>,
    walls: Vec<packing::PackedWall>,
    stress: [f64; 3],
    kinetic: f64,
    elastic: f64,
    solid_fraction: f64,
    dimension: Dimension,
}

impl Observer for Final {
    /// It reads the particles after the last step only, which is never drifted ahead.
    fn reads_state(&self, _step: u64) -> bool {
        false
    }

    fn observe(&mut self, view: &StepView<'_>) {
        if view.step != view.total_steps {
            return;
        }
        let s = view.state;
        let span = |a: usize| {
            let planes = || view.walls.iter().filter(|w| w.is_plane());
            let lo = planes().find(|w| w.normal[a] > 0.5);
            let hi = planes().find(|w| w.normal[a] < -0.5);
            match (lo, hi) {
                (Some(l), Some(h)) => h.point[a] - l.point[a],
                _ => 1.0,
            }
        };
        let spans = [span(0), span(1), span(2)];
        let volume: f64 = spans.iter().product();
        let sigma = stress::contact_stress(view, volume);
        self.stress = [sigma[(0, 0)], sigma[(1, 1)], sigma[(2, 2)]];
        self.positions = scene_order(view);
        self.walls = view
            .walls
            .iter()
            .map(|w| packing::PackedWall {
                name: w.name.clone(),
                point: [w.point.x, w.point.y, w.point.z],
                normal: [w.normal.x, w.normal.y, w.normal.z],
            })
            .collect();
        self.kinetic = s.translational_energy() + s.rotational_energy();
        self.elastic = (view.elastic_energy)();
        let solid: f64 = s
            .radius
            .iter()
            .map(|&r| self.dimension.particle_volume(r))
            .sum();
        self.solid_fraction = solid / volume;
    }
}

/// Runs the preparation of a case and writes its packing to `out` (the case's `[packing] file`
/// when `None`).
pub fn prepare(case: &Case, out: Option<&Path>) -> Result<Prepared, String> {
    let f = &case.file;
    let spec = f
        .preparation
        .as_ref()
        .ok_or_else(|| format!("{}: no [preparation] table", case.path.display()))?;
    let pack = f.packing.as_ref().ok_or_else(|| {
        format!(
            "{}: no [packing] table (file and material)",
            case.path.display()
        )
    })?;
    let dimension = f.scene.dimension;
    let (particles, size) = packing::loose(spec, dimension)?;
    let mut prep = case.clone();
    let p = &mut prep.file;
    p.case.kind = CaseKind::Bulk;
    p.packing = None;
    p.preparation = None;
    p.lattices.clear();
    p.sweep = None;
    p.verify.clear();
    p.compare.clear();
    p.output = Default::default();
    p.time.duration = spec.duration;
    if !spec.friction {
        p.contact.tangential = None;
        p.contact.rolling = None;
        p.contact.torsion = None;
    }
    p.particles = particles
        .iter()
        .map(|q| ParticleSpec {
            material: pack.material.clone(),
            radius: q[3],
            position: [q[0], q[1], q[2]],
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        })
        .collect();
    let wall_material = |name: &str| {
        f.walls
            .iter()
            .find(|w| w.name == name)
            .and_then(|w| w.material.clone())
    };
    p.walls = packing::box_walls(size, dimension)
        .into_iter()
        .map(|w| {
            let moving = ["right", "top", "back"].contains(&w.name.as_str());
            WallSpec {
                material: wall_material(&w.name),
                control: if moving {
                    WallControlSpec::Stress {
                        pressure: spec.pressure,
                        pressure_end: None,
                        ramp: None,
                        mass: spec.wall_mass,
                        damping: spec.wall_damping,
                        amplitude: None,
                        period: None,
                        cycles: None,
                        wave: None,
                    }
                } else {
                    WallControlSpec::Fixed
                },
                frictionless: f.walls.iter().any(|c| c.name == w.name && c.frictionless),
                name: w.name,
                point: Some(w.point),
                normal: Some(w.normal),
                shape: Default::default(),
                edge: None,
                size: None,
                axis: None,
                radius: None,
                span: None,
            }
        })
        .collect();
    let built = build::build(&prep).map_err(|e| format!("preparation: {e}"))?;
    let mut last = Final {
        positions: Vec::new(),
        walls: Vec::new(),
        stress: [0.0; 3],
        kinetic: 0.0,
        elastic: 0.0,
        solid_fraction: 0.0,
        dimension: if dimension == 2 {
            Dimension::Two
        } else {
            Dimension::Three
        },
    };
    let stats = engine::simulation::run(&built.scene, &mut last)
        .map_err(|e| format!("preparation of {}: {e}", case.name()))?;
    let packing = Packing {
        case: case.name().to_string(),
        dimension,
        pressure: spec.pressure,
        stress: last.stress,
        solid_fraction: last.solid_fraction,
        walls: last.walls,
        particles: last.positions,
    };
    let path = out.map_or_else(|| packing_path(case, &pack.file), Path::to_path_buf);
    packing.write(&path)?;
    Ok(Prepared {
        packing,
        path,
        kinetic_to_elastic: last.kinetic / last.elastic.max(1e-300),
        wall_seconds: stats.wall_seconds,
    })
}
