//! The YADE script of a staged case: the saved packing between six `utils.wall` planes, Luding's
//! law (`LudingMat`, with kc), and a stage table that a `PyRunner` walks through.
//!
//! - Particles and walls take one `LudingMat(k1, kp = k̂2, kc, PhiF, G0 = γ0, ks = 1e-30,
//!   frictionAngle = 0)`: frictionless, as YADE's Luding law loads its Coulomb limit with |f_n|
//!   where the engine takes f_n + kc·δ (no exact friction mapping for an adhesive contact). The
//!   law adds a shear dashpot G0·v_s to a contact that does not slide; with ks = 0 and a zero
//!   angle every contact "sticks" (|F_s| = 0 is not above tan φ·|f_n| = 0) and gets it. A tiny
//!   ks makes |F_s| > 0 at any shear velocity, so every contact slides, F_s is scaled to 0 and
//!   no dashpot acts: the contact is frictionless, as the engine's.
//! - YADE's Luding law takes the radii of a contact from the bodies' `Sphere` shapes, so against
//!   a wall a12 = 0: δ*_max = 0 and the wall contact is elastic with k̂2 from its first touch,
//!   and not adhesive (measured: a 3D box pressed at 100 kPa came out 1.4 % less dense in
//!   YADE than in the engine with Luding wall contacts). The case maps only with
//!   `[contact.normal] wall_contacts = "elastic"`, the engine's same wall contact. (YADE's law
//!   also gives such a contact no force at its first step, where δ_max/δ*_max = 0/0.)
//! - Each stage's controls, from its start step on: a stress-controlled wall is dynamic with its
//!   mass and every degree of freedom but its own axis blocked, and gets p(t − t_s)·A − γ·ṡ
//!   along its normal, A from the opposite walls' current positions (the engine's wall equation
//!   of motion, integrated by YADE's leapfrog); a strain-controlled wall is kinematic with the
//!   velocity ṡ(t + Δt/2 − t_s) of its profile; a fixed wall is kinematic at rest. A wall that
//!   turns kinematic stops; one that turns (or stays) stress-controlled keeps its velocity, as in
//!   the engine.
//! - `dynamic = True` clears a body's blocked degrees of freedom, so a wall is made dynamic
//!   before they are set.
//! - The runner records `[t, the six walls' coordinates along their axes, the six walls' forces
//!   (x, y, z)]` every `every` steps before it adds the loads, so F is the particles' force
//!   only; the series is then made with the engine's own [`BiaxialBox::row`].

use super::CaseWriter;
use crate::case::build::BuiltCase;
use crate::case::Case;
use crate::measure::biaxial;
use crate::measure::staged::{self, staged_box};
use crate::series::Series;
use engine::contact::NormalModel;
use engine::wall::{Pressure, WallControl, WallMotion};
use engine::Vec3;
use std::fmt::Write;
use std::path::Path;

/// The YADE writer of a staged case.
pub struct Script;

impl CaseWriter for Script {
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String> {
        script(built, case.series_every(built.scene.steps)).map(|_| ())
    }

    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String> {
        let text = script(built, case.series_every(built.scene.steps))?;
        std::fs::write(dir.join("script.py"), text).map_err(|e| format!("script.py: {e}"))
    }

    fn parse(&self, _case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String> {
        series(built, &super::yade::read_rows(dir)?.rows)
    }
}

/// The columns of the series made from YADE's rows.
fn columns() -> Vec<&'static str> {
    biaxial::COLUMNS
        .iter()
        .copied()
        .chain(["stage", "solid_fraction"])
        .collect()
}

/// The staged series from the script's rows.
pub fn series(built: &BuiltCase, rows: &[Vec<f64>]) -> Result<Series, String> {
    let scene = &built.scene;
    let g = staged_box(scene)?;
    let n = scene.walls.len();
    let mut walls = scene.walls.clone();
    let spans0 = g.spans(&scene.walls);
    let solid = staged::solid_volume(scene);
    let mut series = Series::new(&columns());
    let mut forces = vec![Vec3::zeros(); n];
    for r in rows {
        if r.len() != 1 + 4 * n {
            return Err(format!(
                "a wall row has {} numbers, expected {}",
                r.len(),
                1 + 4 * n
            ));
        }
        for (k, w) in walls.iter_mut().enumerate() {
            let axis = w.axis().ok_or("box walls must be axis-aligned")?;
            w.point[axis] = r[1 + k];
            forces[k] = Vec3::new(r[1 + n + 3 * k], r[2 + n + 3 * k], r[3 + n + 3 * k]);
        }
        let mut row = g.row(r[0], &walls, &forces, &spans0);
        let step = (r[0] / scene.dt).round() as u64;
        let stage = crate::case::build::Stage::index_at(&built.stages, step);
        let volume: f64 = g.spans(&walls).iter().product();
        row.extend([stage as f64, solid / volume]);
        series.rows.push(row);
    }
    if series.rows.is_empty() {
        return Err("no wall rows".into());
    }
    Ok(series)
}

/// One wall's control as a Python tuple.
fn control(c: &WallControl) -> Result<String, String> {
    Ok(match c {
        WallControl::Fixed => "('fixed',)".into(),
        WallControl::Prescribed(WallMotion::Cosine {
            displacement,
            duration,
        }) => format!("('cosine', {displacement:?}, {duration:?})"),
        WallControl::Prescribed(WallMotion::Ramp { velocity, duration }) => {
            format!("('ramp', {velocity:?}, {duration:?})")
        }
        WallControl::Prescribed(m @ WallMotion::Cyclic(_)) => format!(
            "('motion', lambda t: {})",
            super::motion_expr::speed(m, "t")
        ),
        WallControl::Stress(s) => {
            let (from, to, ramp) = match s.pressure {
                Pressure::Constant(p) => (p, p, 0.0),
                Pressure::Ramp { from, to, duration } => (from, to, duration),
                Pressure::Cyclic { .. } => {
                    return Err("the staged script takes a constant or ramped pressure".into())
                }
            };
            let pairs = match &s.area {
                engine::wall::WallArea::Spans { pairs, .. } => pairs.clone(),
                _ => return Err("the script takes a box-face area only".into()),
            };
            let pairs: Vec<String> = pairs.iter().map(|[a, b]| format!("({a}, {b})")).collect();
            format!(
                "('stress', {from:?}, {to:?}, {ramp:?}, {:?}, {:?}, [{}])",
                s.mass,
                s.damping,
                pairs.join(", ")
            )
        }
    })
}

/// The script text, or why the case cannot be written for YADE.
pub fn script(built: &BuiltCase, every: u64) -> Result<String, String> {
    let scene = &built.scene;
    if scene.dimension == engine::dimension::Dimension::Two {
        return Err("YADE has no discs: 2D cases are engine-only".into());
    }
    let law = &scene.law;
    let NormalModel::Luding(p) = law.normal else {
        return Err(match law.normal {
            NormalModel::Sintering(_) => super::lammps_family::SINTERING_ENGINE_ONLY.into(),
            _ => "the YADE stage script maps Luding's law (LudingMat) only".into(),
        });
    };
    if p.constant_k2 {
        return Err("YADE's Luding law always grows k2 with δ_max".into());
    }
    if p.limit_force {
        return Err("YADE's Luding law has no clamp of the normal force at zero".into());
    }
    if law.tangential.is_some() || law.rolling.is_some() || law.torsion.is_some() {
        return Err(
            "friction with YADE's Luding law is not mapped: it loads the Coulomb limit with \
             |f_n|, the engine with f_n + kc·δ"
                .into(),
        );
    }
    if !super::yade::luding_walls_map(&law.normal) {
        return Err(super::yade::LUDING_WALLS.into());
    }
    // A closed axis-aligned box, as the series needs.
    staged_box(scene)?;
    let s = &scene.particles;
    let density = s.mass[0] / engine::dimension::Dimension::Three.particle_volume(s.radius[0]);
    let mut py = format!(
        "# generated by dembench for YADE 2023.02a: yade -n -x script.py (staged box)\n\
         import json, time, math\nfrom yade import utils\n{}\n",
        super::motion_expr::PYTHON_IMPORT
    );
    let _ = writeln!(
        py,
        "mat = O.materials.append(LudingMat(k1={:?}, kp={:?}, kc={:?}, PhiF={:?}, G0={:?}, ks=1e-30, \
         density={density:?}, frictionAngle=0.0))",
        p.k1, p.k2_max, p.kc, p.phi_f, p.damping
    );
    super::yade_biaxial::append_spheres(&mut py, s, "mat");
    py.push_str("walls = []  # (body, axis, sense)\n");
    for w in &scene.walls {
        let (axis, c, sign) = super::lammps_family::axis_plane(&w.normal, &w.point)
            .ok_or_else(|| format!("wall '{}' is not axis-aligned", w.name))?;
        let sense = if sign > 0.0 { 1 } else { -1 };
        let _ = writeln!(
            py,
            "walls.append((O.bodies[O.bodies.append(utils.wall({c:?}, axis={axis}, sense={sense}, \
             material=mat))], {axis}, {sense}))"
        );
    }
    // The stage table: [start step, [control per wall]].
    let mut stages = vec![(0u64, scene.wall_controls.clone())];
    stages.extend(
        scene
            .wall_stages
            .iter()
            .map(|w| (w.start_step, w.controls.clone())),
    );
    py.push_str("stages = [\n");
    for (start, controls) in &stages {
        let mut c = controls.clone();
        c.resize(scene.walls.len(), WallControl::Fixed);
        let items: Vec<String> = c.iter().map(control).collect::<Result<_, _>>()?;
        let _ = writeln!(py, "  ({start}, [{}]),", items.join(", "));
    }
    py.push_str("]\n");
    let _ = write!(
        py,
        "AXES = 'xyz'\n\
         state = {{'stage': -1, 'start': 0.0}}\n\
         def begin(k):\n    \
             state['stage'] = k; state['start'] = stages[k][0] * O.dt\n    \
             for (b, axis, sense), c in zip(walls, stages[k][1]):\n        \
                 if c[0] == 'stress':\n            \
                     b.dynamic = True\n            \
                     b.state.blockedDOFs = ''.join(a for j, a in enumerate(AXES) if j != axis) + 'XYZ'\n            \
                     b.state.mass = c[4]\n        \
                 else:\n            \
                     b.dynamic = False\n            \
                     b.state.vel = Vector3(0, 0, 0)\n\
         def speed(c, t):\n    \
             if c[0] == 'cosine':\n        \
                 if t < 0.0 or t > c[2]:\n            \
                     return 0.0\n        \
                 w = math.pi / c[2]\n        \
                 return 0.5 * c[1] * w * math.sin(w * t)\n    \
             if c[0] == 'ramp':\n        \
                 return c[1] if 0.0 <= t < c[2] else 0.0\n    \
             if c[0] == 'motion':\n        \
                 return c[1](t)\n    \
             return 0.0\n\
         def pressure(c, t):\n    \
             if c[3] <= 0.0:\n        \
                 return c[1]\n    \
             return c[1] + (c[2] - c[1]) * min(max(t / c[3], 0.0), 1.0)\n\
         rows = []\n\
         def drive():\n    \
             k = state['stage']\n    \
             if k + 1 < len(stages) and O.iter >= stages[k + 1][0]:\n        \
                 begin(k + 1); k += 1\n    \
             t = O.iter * O.dt\n    \
             if O.iter % {every} == 0:\n        \
                 row = [t] + [b.state.pos[axis] for (b, axis, sense) in walls]\n        \
                 for (b, axis, sense) in walls:\n            \
                     f = O.forces.f(b.id); row += [f[0], f[1], f[2]]\n        \
                 rows.append(row)\n    \
             ts = t - state['start']\n    \
             for (b, axis, sense), c in zip(walls, stages[k][1]):\n        \
                 if c[0] == 'stress':\n            \
                     area = 1.0\n            \
                     for (lo, hi) in c[6]:\n                \
                         a = walls[lo][1]\n                \
                         area *= walls[hi][0].state.pos[a] - walls[lo][0].state.pos[a]\n            \
                     sdot = sense * b.state.vel[axis]\n            \
                     load = Vector3(0, 0, 0); load[axis] = sense * (pressure(c, ts) * area - c[5] * sdot)\n            \
                     O.forces.addF(b.id, load)\n        \
                 else:\n            \
                     v = Vector3(0, 0, 0); v[axis] = sense * speed(c, ts + 0.5 * O.dt)\n            \
                     b.state.vel = v\n\
         begin(0)\n\
         O.engines = [\n    ForceResetter(),\n    \
             InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist={skin:?}),\n    \
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_LudingMat_LudingMat_LudingPhys()], [Law2_ScGeom_LudingPhys_Basic()]),\n    \
             PyRunner(command='drive()', iterPeriod=1, initRun=True),\n    \
             NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),\n]\n\
         O.dt = {dt:?}\n\
         start = time.time()\n\
         O.run({steps} + 1, True)\n\
         seconds = time.time() - start\n\
         with open('rows.json', 'w') as out:\n    json.dump({{'kind': 'staged', 'rows': rows, 'loop_seconds': seconds}}, out)\n\
         print('RESULT done', seconds)\n",
        skin = scene
            .skin
            .unwrap_or(0.4 * s.radius.iter().copied().fold(0.0, f64::max)),
        dt = scene.dt,
        steps = scene.steps,
    );
    Ok(py)
}
