//! What the external backends share for a biaxial case: the two moving walls as the scripts
//! need them, and the series built from the rows the scripts write.
//!
//! Strains are measured from the scene's initial walls. Every code writes rows `[t, axial wall
//! coordinate, F_axial (x, y, z)]` followed by `[coordinate, F (x, y, z)]` of each
//! stress-controlled wall (coordinates along the walls' axes, F the particles' force on the
//! wall);
//! the series is then made here with the same [`BiaxialBox::row`] the engine uses, so no code
//! post-processes differently.

use crate::case::build::BuiltCase;
use crate::measure::biaxial::{self, BiaxialBox};
use crate::series::Series;
use engine::contact::{LawSpec, NormalModel};
use engine::simulation::Scene;
use engine::wall::{Pressure, StressControl, WallArea, WallControl, WallMotion};
use engine::Vec3;

/// A stress-controlled wall of a biaxial or triaxial scene.
#[derive(Clone, Debug)]
pub struct Lateral {
    /// Its index among the scene's walls, and its axis.
    pub wall: usize,
    pub axis: usize,
    /// Its normal's component along its axis (±1).
    pub sign: f64,
    /// p(t) [Pa] (constant on a lateral wall, cycled on a load-controlled axial one), M [kg],
    /// γ [kg/s].
    pub pressure: Pressure,
    pub mass: f64,
    pub damping: f64,
    /// The pairs of walls whose spans make its face area: `(lower wall, upper wall, axis)`.
    pub spans: Vec<(usize, usize, usize)>,
}

impl Lateral {
    /// The stress-controlled wall k.
    fn of(scene: &Scene, k: usize, s: &StressControl) -> Result<Lateral, String> {
        let pairs = match &s.area {
            WallArea::Spans { pairs, .. } => pairs.clone(),
            _ => return Err("the scripts take a box-face area only".into()),
        };
        let axis = scene.walls[k]
            .axis()
            .ok_or("box walls must be axis-aligned")?;
        Ok(Lateral {
            wall: k,
            axis,
            sign: scene.walls[k].normal[axis],
            pressure: s.pressure,
            mass: s.mass,
            damping: s.damping,
            spans: pairs
                .iter()
                .map(|[a, b]| (*a, *b, scene.walls[*a].axis().unwrap_or(0)))
                .collect(),
        })
    }

    /// The pressure the servo gains are set for: the constant one, or the cycles' mean.
    pub fn typical_pressure(&self) -> f64 {
        match self.pressure {
            Pressure::Constant(p) => p,
            Pressure::Ramp { to, .. } => to,
            Pressure::Cyclic { from, cycles } => from + cycles.low + cycles.amplitude,
        }
    }

    /// p(t) as the scripts' text, `t` the time.
    pub fn pressure_text(&self, t: &str) -> Result<String, String> {
        super::motion_expr::pressure(&self.pressure, t)
            .ok_or_else(|| "the scripts take a constant or cycled pressure".into())
    }
}

/// How the axial wall of a biaxial or triaxial scene is driven.
#[derive(Clone, Debug)]
pub enum Axial {
    /// Strain control: a prescribed displacement.
    Motion(WallMotion),
    /// Load control: a stress-controlled wall whose pressure cycles.
    Load(Lateral),
}

/// The moving walls of a biaxial scene: the axial wall, strain-controlled or (a load-controlled
/// cyclic box) stress-controlled, and one stress-controlled wall per lateral axis that moves
/// (one under plane strain, two in a triaxial box). The first lateral is the box's measured
/// lateral wall.
#[derive(Clone, Debug)]
pub struct MovingWalls {
    pub geometry: BiaxialBox,
    pub axial: Axial,
    /// The axial wall's normal component along its axis (±1).
    pub axial_sign: f64,
    pub laterals: Vec<Lateral>,
}

impl MovingWalls {
    pub fn of(built: &BuiltCase) -> Result<Self, String> {
        let scene = &built.scene;
        let geometry = BiaxialBox::of(scene)?;
        let axial = match &scene.wall_controls[geometry.axial_wall] {
            WallControl::Prescribed(m) => Axial::Motion(*m),
            WallControl::Stress(s) => Axial::Load(Lateral::of(scene, geometry.axial_wall, s)?),
            WallControl::Fixed => return Err("the axial wall does not move".into()),
        };
        let mut laterals = Vec::new();
        for (k, c) in scene.wall_controls.iter().enumerate() {
            let WallControl::Stress(s) = c else { continue };
            if k == geometry.axial_wall {
                continue;
            }
            if !matches!(s.pressure, Pressure::Constant(_)) {
                return Err("the scripts take a constant lateral pressure only".into());
            }
            laterals.push(Lateral::of(scene, k, s)?);
        }
        if let Some(k) = laterals
            .iter()
            .position(|l| l.wall == geometry.lateral_wall)
        {
            laterals.swap(0, k);
        }
        let mut axes: Vec<usize> = laterals.iter().map(|l| l.axis).collect();
        axes.sort_unstable();
        axes.dedup();
        if laterals.is_empty() || axes.len() != laterals.len() {
            return Err("the scripts take one stress-controlled wall per lateral axis".into());
        }
        Ok(MovingWalls {
            axial_sign: scene.walls[geometry.axial_wall].normal[geometry.axial_axis],
            geometry,
            axial,
            laterals,
        })
    }

    /// The steps between the frames of positions a script dumps for the fabric
    /// ([`crate::measure::cyclic::frame_every`]): a cyclic case only.
    pub fn frame_every(&self, built: &BuiltCase, every: u64) -> Option<u64> {
        let scene = &built.scene;
        let c = crate::measure::cyclic::cycles(scene, &self.geometry).ok()?;
        Some(crate::measure::cyclic::frame_every(
            every, scene.dt, c.period,
        ))
    }

    /// The biaxial series from the scripts' rows: `[t, axial coordinate, F_axial (x, y, z)]`
    /// and, per lateral wall in the order of [`MovingWalls::laterals`], `[coordinate, F (x, y,
    /// z)]`.
    pub fn series(&self, built: &BuiltCase, rows: &[Vec<f64>]) -> Result<Series, String> {
        let g = &self.geometry;
        let mut walls = built.scene.walls.clone();
        let mut series = Series::new(&biaxial::COLUMNS);
        let spans0 = g.spans(&built.scene.walls);
        let mut forces = vec![Vec3::zeros(); walls.len()];
        let width = 5 + 4 * self.laterals.len();
        for r in rows {
            if r.len() < width {
                return Err(format!(
                    "a wall row has {} numbers, expected {width}",
                    r.len()
                ));
            }
            walls[g.axial_wall].point[g.axial_axis] = r[1];
            forces[g.axial_wall] = Vec3::new(r[2], r[3], r[4]);
            for (j, l) in self.laterals.iter().enumerate() {
                let o = 5 + 4 * j;
                walls[l.wall].point[l.axis] = r[o];
                forces[l.wall] = Vec3::new(r[o + 1], r[o + 2], r[o + 3]);
            }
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
