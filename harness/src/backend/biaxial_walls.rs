//! What the external backends share for a biaxial case: the two moving walls as the scripts
//! need them, and the series built from the rows the scripts write.
//!
//! Strains are measured from the scene's initial walls. Every code writes rows `[t, axial wall coordinate, lateral wall coordinate, F_axial (x, y, z),
//! F_lateral (x, y, z)]` (coordinates along the walls' axes, F the particles' force on the wall);
//! the series is then made here with the same [`BiaxialBox::row`] the engine uses, so no code
//! post-processes differently.

use crate::case::build::BuiltCase;
use crate::measure::biaxial::{self, BiaxialBox};
use crate::series::Series;
use engine::contact::{LawSpec, NormalModel};
use engine::wall::{WallControl, WallMotion};
use engine::Vec3;

/// The moving walls of a biaxial scene.
#[derive(Clone, Debug)]
pub struct MovingWalls {
    pub geometry: BiaxialBox,
    pub axial_motion: WallMotion,
    /// The axial wall's normal component along its axis (±1).
    pub axial_sign: f64,
    pub lateral_sign: f64,
    /// p [Pa], M [kg], γ [kg/s] of the lateral wall.
    pub pressure: f64,
    pub mass: f64,
    pub damping: f64,
    /// The pairs of walls whose spans make the lateral face area.
    pub area_pairs: Vec<[usize; 2]>,
}

impl MovingWalls {
    pub fn of(built: &BuiltCase) -> Result<Self, String> {
        let scene = &built.scene;
        let geometry = BiaxialBox::of(scene)?;
        let axial_motion = match &scene.wall_controls[geometry.axial_wall] {
            WallControl::Prescribed(m) => *m,
            _ => return Err("no strain-controlled wall".into()),
        };
        let (pressure, mass, damping, area_pairs) =
            match &scene.wall_controls[geometry.lateral_wall] {
                WallControl::Stress(s) => {
                    if !matches!(s.pressure, engine::wall::Pressure::Constant(_)) {
                        return Err("the scripts take a constant pressure only".into());
                    }
                    let pairs = match &s.area {
                        engine::wall::WallArea::Spans { pairs, .. } => pairs.clone(),
                        _ => return Err("the scripts take a box-face area only".into()),
                    };
                    (s.pressure.at(0.0), s.mass, s.damping, pairs)
                }
                _ => return Err("no stress-controlled wall".into()),
            };
        let stressed = scene
            .wall_controls
            .iter()
            .filter(|c| matches!(c, WallControl::Stress(_)))
            .count();
        if stressed != 1 {
            return Err("the scripts take one stress-controlled wall".into());
        }
        Ok(MovingWalls {
            axial_sign: scene.walls[geometry.axial_wall].normal[geometry.axial_axis],
            lateral_sign: scene.walls[geometry.lateral_wall].normal[geometry.lateral_axis],
            geometry,
            axial_motion,
            pressure,
            mass,
            damping,
            area_pairs,
        })
    }

    /// The pairs of walls whose spans make the lateral face area, with the axis of each:
    /// `(lower wall, upper wall, axis)`.
    pub fn area_spans(&self, built: &BuiltCase) -> Vec<(usize, usize, usize)> {
        self.area_pairs
            .iter()
            .map(|[a, b]| {
                let axis = built.scene.walls[*a].axis().unwrap_or(0);
                (*a, *b, axis)
            })
            .collect()
    }

    /// The axial wall's coordinate at t: its initial one plus s(t) along its normal.
    pub fn axial_coordinate(&self, built: &BuiltCase, t: f64) -> f64 {
        let w = &built.scene.walls[self.geometry.axial_wall];
        w.point[self.geometry.axial_axis] + self.axial_sign * self.axial_motion.displacement(t)
    }

    /// The axial wall's velocity along its axis at t.
    pub fn axial_velocity(&self, t: f64) -> f64 {
        self.axial_sign * self.axial_motion.speed(t)
    }

    /// The biaxial series from the scripts' rows.
    pub fn series(&self, built: &BuiltCase, rows: &[Vec<f64>]) -> Result<Series, String> {
        let g = &self.geometry;
        let mut walls = built.scene.walls.clone();
        let mut series = Series::new(&biaxial::COLUMNS);
        let spans0 = g.spans(&built.scene.walls);
        let mut forces = vec![Vec3::zeros(); walls.len()];
        for r in rows {
            if r.len() < 9 {
                return Err(format!("a wall row has {} numbers, expected 9", r.len()));
            }
            walls[g.axial_wall].point[g.axial_axis] = r[1];
            walls[g.lateral_wall].point[g.lateral_axis] = r[2];
            forces[g.axial_wall] = Vec3::new(r[3], r[4], r[5]);
            forces[g.lateral_wall] = Vec3::new(r[6], r[7], r[8]);
            series.rows.push(g.row(r[0], &walls, &forces, &spans0));
        }
        if series.rows.is_empty() {
            return Err("no wall rows".into());
        }
        Ok(series)
    }
}

/// k [N/m] and γ [kg/s] of a linear law with an absolute damping (or none): what the biaxial
/// decks map; a per-pair calibrated γ differs between the pairs of a polydisperse packing.
pub fn absolute_linear(law: &LawSpec, deck: &str) -> Result<(f64, f64), String> {
    match law.normal {
        NormalModel::Linear(p) if p.restitution.is_none() => {
            Ok((p.stiffness, p.damping.unwrap_or(0.0)))
        }
        _ => Err(format!(
            "{deck} maps the linear law with an absolute damping (a per-pair calibrated γ \
             differs between the pairs of a polydisperse packing)"
        )),
    }
}
