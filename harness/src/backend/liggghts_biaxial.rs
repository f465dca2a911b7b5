//! The LIGGGHTS deck of a biaxial case: the saved packing between primitive walls (the fixed
//! ones) and mesh plates (the moving ones).
//!
//! - contact law as in [`super::liggghts`] (`hooke/stiffness`, `absolute_damping on`,
//!   `limitForce on`); a frictionless wall's atom type gets `coefficientFriction` 0;
//! - the strain-controlled wall is a `fix mesh/surface/stress` plate moved by `fix move/mesh
//!   linear/variable` at ṡ((step − ½)·Δt), the mid-step speed of the engine's s(t) (written by
//!   [`super::motion_expr`], cycles included);
//! - each stress-controlled wall (one under plane strain, two in a triaxial box, and the axial
//!   one of a load-controlled cyclic box, whose target p(t)·A(t) cycles) is a `fix
//!   mesh/surface/stress/servo` plate. LIGGGHTS has no wall with mass: its servo is a PID
//!   controller on the force (src/mesh_module_stress_servo.cpp),
//!   v = v_max·(k_p·e + k_i·∫e dt)/F_target along the wall normal, e = F − F_target (F_target
//!   the target's current value, re-evaluated every step), capped at
//!   `vel_max`. The target F_target = p·A(t) is an equal-style variable (the servo evaluates
//!   `target_val v_…` every step), A from the prescribed axial motion and the other servos'
//!   reference points. This is the one place where the codes differ by design: the lateral
//!   stress is held by a controller, not by Newton's law for a wall of mass M; the gains are in
//!   [`servo_gains`];
//! - `fix print` writes the rows of [`MovingWalls::series`] every `every` steps to
//!   `walls.txt`: F_ID[1..3] is a plate's force, F_ID[7..9] its reference point, which moves
//!   with the plate (mesh module stress) and is the servo's centre of mass;
//! - a cyclic case also dumps the positions every [`MovingWalls::frame_every`] steps to
//!   `frames.txt`, from which the harness takes the coordination number and the fabric
//!   ([`crate::measure::fabric`]), as from every code's.

use super::biaxial_walls::absolute_linear;
use super::biaxial_walls::{Axial, Lateral, MovingWalls};
use super::data_file;
use super::CaseWriter;
use crate::case::build::BuiltCase;
use crate::case::Case;
use crate::series::Series;
use std::fmt::Write;
use std::path::Path;

/// The dump of a cyclic case's positions, for the fabric.
const FRAMES: &str = "frames.txt";

/// The servo's `vel_max` [m/s].
const VEL_MAX: f64 = 1.0;

/// The servo's k_p and k_i for a target force F. The servo sets the wall's velocity from the
/// force error, v = G·e (G = v_max·k_p/F), and the wall's velocity feeds straight back into the
/// force through the contacts' dashpots (Γ = n_c·γ for n_c contacts on the wall) and, within a
/// step, through their springs (n_c·k·Δt): the loop is stable and smooth only for
/// G·n_c·max(γ, k·Δt) ≪ 1. Measured here: G = 1 m/(s·N) (loop gain 1.4) made the wall chatter at
/// ~0.5 m/s, and the clamped dashpots then pushed 77 % more than p·A. So G = 0.05/(n_c·max(γ,
/// k·Δt)); an integral time of 10⁻³ s (≈ 3 % of the run) removes the steady error a moving wall
/// needs under a proportional controller alone.
fn servo_gains(force: f64, contacts: usize, stiffness: f64, gamma: f64, dt: f64) -> (f64, f64) {
    let g = 0.5 / (contacts.max(1) as f64 * gamma.max(stiffness * dt));
    let kp = g * force / VEL_MAX;
    (kp, kp / 2.0e-4)
}

/// An ASCII STL rectangle in the plane `axis = c`, spanning [lo, hi] on the two other axes.
fn plate(name: &str, axis: usize, c: f64, lo: [f64; 3], hi: [f64; 3]) -> String {
    let (u, v) = match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let corner = |a: f64, b: f64| {
        let mut p = [0.0; 3];
        p[axis] = c;
        p[u] = a;
        p[v] = b;
        format!("      vertex {:?} {:?} {:?}\n", p[0], p[1], p[2])
    };
    let mut n = [0.0; 3];
    n[axis] = 1.0;
    let facet = |a: [(f64, f64); 3]| {
        let mut f = format!(
            "  facet normal {:?} {:?} {:?}\n    outer loop\n",
            n[0], n[1], n[2]
        );
        for (x, y) in a {
            f += &corner(x, y);
        }
        f + "    endloop\n  endfacet\n"
    };
    format!(
        "solid {name}\n{}{}endsolid {name}\n",
        facet([(lo[u], lo[v]), (hi[u], lo[v]), (hi[u], hi[v])]),
        facet([(lo[u], lo[v]), (hi[u], hi[v]), (lo[u], hi[v])])
    )
}

/// The LIGGGHTS writer of a biaxial case.
pub struct Deck;

impl CaseWriter for Deck {
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String> {
        super::lammps_family::supports(case, built)?;
        supports(built)
    }

    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String> {
        prepare(built, case.series_every(built.scene.steps), dir)
    }

    fn parse(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String> {
        let walls = MovingWalls::of(built)?;
        let series = walls.series(built, &rows(dir)?)?;
        if walls
            .frame_every(built, case.series_every(built.scene.steps))
            .is_none()
        {
            return Ok(series);
        }
        let frames = super::dump::read_positions(&dir.join(FRAMES), built.scene.particles.len())?;
        super::dump::with_fabric(series, &frames, &built.scene, &walls.geometry)
    }
}

/// Writes `in.deck`, `particles.data`, `axial.stl` and `lateral.stl` into `dir`.
pub fn prepare(built: &BuiltCase, every: u64, dir: &Path) -> Result<(), String> {
    let deck = deck(built, every, dir)?;
    let write = |name: &str, text: String| {
        std::fs::write(dir.join(name), text).map_err(|e| format!("{name}: {e}"))
    };
    write("in.deck", deck)
}

/// Checks that the case maps; the same checks `prepare` makes.
pub fn supports(built: &BuiltCase) -> Result<(), String> {
    MovingWalls::of(built)?;
    absolute_linear(&built.scene.law, "the LIGGGHTS biaxial deck").map(|_| ())
}

fn deck(built: &BuiltCase, every: u64, dir: &Path) -> Result<String, String> {
    supports(built)?;
    let scene = &built.scene;
    let walls = MovingWalls::of(built)?;
    let (stiffness, gamma) = absolute_linear(&scene.law, "the LIGGGHTS biaxial deck")?;
    let (kt, mu) = scene
        .law
        .sliding()
        .map_or((0.0, 0.0), |t| (t.stiffness, t.mu_static));
    let s = &scene.particles;
    let r_max = s.radius.iter().copied().fold(0.0, f64::max);
    let g = &walls.geometry;
    // Plates reach 40 % of the box beyond it on each side; the data box is made larger still.
    let spans = g.spans(&scene.walls);
    let margin = 0.4 * spans.iter().copied().fold(0.0, f64::max);
    std::fs::write(
        dir.join("particles.data"),
        data_file::write_with_margin(scene, (margin / r_max).ceil() + 4.0),
    )
    .map_err(|e| format!("particles.data: {e}"))?;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for w in &scene.walls {
        for k in 0..3 {
            lo[k] = lo[k].min(w.point[k]);
            hi[k] = hi[k].max(w.point[k]);
        }
    }
    for k in 0..3 {
        lo[k] -= margin;
        hi[k] += margin;
    }
    let aw = &scene.walls[g.axial_wall];
    let ac = aw.point[g.axial_axis];
    std::fs::write(
        dir.join("axial.stl"),
        plate("axial", g.axial_axis, ac, lo, hi),
    )
    .map_err(|e| format!("axial.stl: {e}"))?;
    for (j, l) in walls.laterals.iter().enumerate() {
        let name = format!("lateral{j}");
        let c = scene.walls[l.wall].point[l.axis];
        std::fs::write(
            dir.join(format!("{name}.stl")),
            plate(&name, l.axis, c, lo, hi),
        )
        .map_err(|e| format!("{name}.stl: {e}"))?;
    }

    let n = data_file::atom_types(scene);
    let mut d = String::from("# generated by dembench for LIGGGHTS-PUBLIC 3.8.0 (biaxial box)\n");
    d.push_str(
        "atom_style      granular\natom_modify     map array\nboundary        f f f\n\
         newton          off\ncommunicate     single vel yes\nunits           si\n\
         read_data       particles.data\n",
    );
    let _ = writeln!(
        d,
        "neighbor        {:?} bin\nneigh_modify    delay 0 every 1 check yes",
        scene.skin.unwrap_or(0.4 * r_max)
    );
    let n_mat = scene.materials();
    let rough = |t: usize| t < n_mat || !scene.walls[t - n_mat].frictionless;
    let pair = |name: &str, prop: &str, f: &dyn Fn(usize, usize) -> f64| {
        let mut line =
            format!("fix             {name} all property/global {prop} peratomtypepair {n}");
        for a in 0..n {
            for b in 0..n {
                let _ = write!(line, " {:?}", f(a, b));
            }
        }
        line + "\n"
    };
    d += &pair("p1", "kn", &|_, _| stiffness);
    d += &pair("p2", "kt", &|_, _| kt);
    d += &pair("p3", "gamman_abs", &|_, _| gamma);
    d += &pair("p4", "gammat_abs", &|_, _| 0.0);
    d += &pair("p9", "coefficientFriction", &|a, b| {
        if rough(a) && rough(b) {
            mu
        } else {
            0.0
        }
    });
    let tangential = if scene.law.sliding().is_some() {
        "history"
    } else {
        "no_history"
    };
    let mut options = String::from(" absolute_damping on tangential_damping off");
    if scene.law.normal.limit_force() {
        options.push_str(" limitForce on");
    }
    let model = format!("model hooke/stiffness tangential {tangential}");
    let _ = writeln!(
        d,
        "pair_style      gran {model}{options}\npair_coeff      * *"
    );
    let lateral_of = |k: usize| walls.laterals.iter().position(|l| l.wall == k);
    for (k, w) in scene.walls.iter().enumerate() {
        if k == g.axial_wall || lateral_of(k).is_some() {
            continue;
        }
        let (axis, c, _) = super::lammps_family::axis_plane(&w.normal, &w.point)
            .ok_or_else(|| format!("wall '{}' is not axis-aligned", w.name))?;
        let _ = writeln!(
            d,
            "fix             w{k} all wall/gran {model} primitive type {} {}plane {c:?}{options}",
            w.partner + 1,
            ["x", "y", "z"][axis]
        );
    }
    let dt = scene.dt;
    let time = format!("step*{dt:?}");
    // A wall's coordinate along its axis, as the servos' targets read it: a strain-controlled
    // axial wall's from its prescribed s(t), a servo's from its reference point (the previous
    // step's), a fixed wall's its own.
    let coordinate = |k: usize, axis: usize| -> String {
        match &walls.axial {
            Axial::Motion(m) if k == g.axial_wall => format!(
                "({ac:?}+{:?}*{})",
                walls.axial_sign,
                super::motion_expr::displacement(m, &time)
            ),
            Axial::Load(_) if k == g.axial_wall => format!("f_axial[{}]", 7 + axis),
            _ => match lateral_of(k) {
                Some(j) => format!("f_lateral{j}[{}]", 7 + axis),
                None => format!("{:?}", scene.walls[k].point[axis]),
            },
        }
    };
    let _ = writeln!(d, "variable        PI equal 3.141592653589793");
    // A servo plate `name` with the target F = p(t)·A(t), A the product of the face's current
    // spans, in the variable `target`.
    let servo = |d: &mut String, name: &str, target: &str, l: &Lateral| -> Result<(), String> {
        let area: Vec<String> = l
            .spans
            .iter()
            .map(|&(a, b, axis)| format!("({}-{})", coordinate(b, axis), coordinate(a, axis)))
            .collect();
        let _ = writeln!(
            d,
            "variable        {target} equal {}*{}",
            l.pressure_text(&time)?,
            if area.is_empty() {
                "1.0".to_string()
            } else {
                area.join("*")
            }
        );
        // The servo pushes along the wall normal; LIGGGHTS' target is signed along `axis`.
        let mut axis_vec = [0.0; 3];
        axis_vec[l.axis] = l.sign;
        let lw = &scene.walls[l.wall];
        let mut com = [0.0; 3];
        for k in 0..3 {
            com[k] = 0.5 * (lo[k] + hi[k]);
        }
        com[l.axis] = lw.point[l.axis];
        let on_wall = (0..s.len())
            .filter(|&i| s.radius[i] > lw.distance(&s.position[i]))
            .count();
        let area0: f64 = l
            .spans
            .iter()
            .map(|&(a, b, axis)| scene.walls[b].point[axis] - scene.walls[a].point[axis])
            .product();
        let (kp, ki) = servo_gains(l.typical_pressure() * area0, on_wall, stiffness, gamma, dt);
        let _ = writeln!(
            d,
            "fix             {name} all mesh/surface/stress/servo file {name}.stl type {} com {:?} {:?} {:?} ctrlPV force axis {:?} {:?} {:?} target_val v_{target} vel_max {VEL_MAX:?} kp {kp:?} ki {ki:?}",
            lw.partner + 1,
            com[0],
            com[1],
            com[2],
            axis_vec[0],
            axis_vec[1],
            axis_vec[2],
        );
        Ok(())
    };
    match &walls.axial {
        Axial::Motion(_) => {
            let _ = writeln!(
                d,
                "fix             axial all mesh/surface/stress file axial.stl type {}",
                aw.partner + 1
            );
        }
        Axial::Load(l) => servo(&mut d, "axial", "targeta", l)?,
    }
    let mut meshes = vec!["axial".to_string()];
    for (j, l) in walls.laterals.iter().enumerate() {
        servo(&mut d, &format!("lateral{j}"), &format!("target{j}"), l)?;
        meshes.push(format!("lateral{j}"));
    }
    let _ = writeln!(
        d,
        "fix             moving all wall/gran {model} mesh n_meshes {} meshes {}{options}",
        meshes.len(),
        meshes.join(" "),
    );
    // A strain-controlled axial plate moves at ṡ((step − ½)·Δt); its reference point starts
    // at 0 and carries the displacement. A servo's reference point is its coordinate.
    let (drive, axial_coordinate) = match &walls.axial {
        Axial::Motion(m) => {
            let comp = |k: usize| if k == g.axial_axis { "v_va" } else { "v_zero" };
            (
                format!(
                    "variable        va equal {:?}*{}\n\
                     fix             drive all move/mesh mesh axial linear/variable {} {} {}\n",
                    walls.axial_sign,
                    super::motion_expr::speed(m, &format!("(step-0.5)*{dt:?}")),
                    comp(0),
                    comp(1),
                    comp(2)
                ),
                format!("{ac:?}+f_axial[{}]", 7 + g.axial_axis),
            )
        }
        Axial::Load(_) => (String::new(), format!("f_axial[{}]", 7 + g.axial_axis)),
    };
    let mut print = String::from("${t} ${ca} ${fa1} ${fa2} ${fa3}");
    let mut vars = String::new();
    for (j, l) in walls.laterals.iter().enumerate() {
        let _ = write!(
            vars,
            "variable        c{j} equal f_lateral{j}[{}]\n\
             variable        f{j}x equal f_lateral{j}[1]\nvariable        f{j}y equal f_lateral{j}[2]\nvariable        f{j}z equal f_lateral{j}[3]\n",
            7 + l.axis
        );
        let _ = write!(print, " ${{c{j}}} ${{f{j}x}} ${{f{j}y}} ${{f{j}z}}");
    }
    let _ = writeln!(
        d,
        "variable        zero equal 0.0\n\
         {drive}\
         fix             integr all nve/sphere\n\
         timestep        {dt:?}\n\
         variable        t equal step*{dt:?}\n\
         variable        ca equal {axial_coordinate}\n\
         variable        fa1 equal f_axial[1]\nvariable        fa2 equal f_axial[2]\nvariable        fa3 equal f_axial[3]\n\
         {vars}\
         fix             rows all print {every} \"{print}\" file walls.txt screen no title none\n\
         thermo          {every}",
    );
    if let Some(f) = walls.frame_every(built, every) {
        d += &super::dump::command("frames", f, FRAMES, super::dump::POSITION_COLUMNS, true);
    }
    let _ = writeln!(d, "run             {}", scene.steps);
    Ok(d)
}

/// Reads `walls.txt`.
pub fn rows(dir: &Path) -> Result<Vec<Vec<f64>>, String> {
    let path = dir.join("walls.txt");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let row = line
            .split_whitespace()
            .map(|w| w.parse::<f64>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("{}: `{line}`: {e}", path.display()))?;
        rows.push(row);
    }
    Ok(rows)
}
