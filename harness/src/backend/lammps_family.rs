//! What LIGGGHTS and LAMMPS share: the capability checks, the per-type-pair parameters, the
//! deck skeleton, and reading their output back.
//!
//! Both read the same data file ([`super::data_file`]) with one atom type per material and one
//! per wall, print the same `dump custom` columns every output step, and report their main loop
//! as `Loop time of …`.

use super::dump;
pub use super::thermo::{cooling_series, silo_series, thermo_series};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::series::Series;
use engine::contact::friction::{CoulombParams, MindlinParams};
use engine::contact::normal::LinearDamping;
use engine::contact::{FrictionLoad, LawSpec, NormalModel, TangentialModel};
use engine::simulation::Scene;
use engine::Vec3;
use std::fmt::Write;
use std::path::Path;

/// The axis (0, 1, 2) and the plane coordinate of an axis-aligned wall, with the sign of its
/// normal.
pub fn axis_plane(normal: &Vec3, point: &Vec3) -> Option<(usize, f64, f64)> {
    (0..3).find_map(|k| {
        let others = (0..3).filter(|&j| j != k).all(|j| normal[j].abs() < 1e-12);
        (others && (normal[k].abs() - 1.0).abs() < 1e-12).then(|| (k, point[k], normal[k].signum()))
    })
}

/// Why no peer runs the sintering law.
pub const SINTERING_ENGINE_ONLY: &str =
    "no peer code has a time- and temperature-dependent stiffness: sintering is engine-only";

/// Why a code runs no loop case: the overlap path is prescribed, not integrated.
pub const LOOPS_ENGINE_ONLY: &str = "prescribed-overlap loops are engine-only";

/// What every peer's Hertz–Mindlin mapping needs: one μ, and the Hertz normal law.
pub fn mindlin_maps(law: &LawSpec, m: &MindlinParams) -> Result<(), String> {
    if m.mu_static != m.mu_dynamic() {
        return Err("the code has one friction coefficient; μ_s ≠ μ_d".into());
    }
    if !matches!(law.normal, NormalModel::Hertz(_)) {
        return Err("Hertz–Mindlin friction is mapped with the Hertz normal law only".into());
    }
    Ok(())
}

/// Why a code cannot load friction with the compressive normal force only.
pub const COMPRESSIVE_LOAD: &str =
    "the code loads friction with |f_n|, also while an unclamped dashpot pulls \
     (friction_load = \"compressive\" needs limit_force = true here)";

/// Whether the law's friction load maps onto |f_n|: it does unless the load is compressive-only
/// and the force may turn negative (with the force clamped the two are the same).
pub fn compressive_load_maps(law: &LawSpec) -> bool {
    let friction = law.tangential.is_some() || law.rolling.is_some() || law.torsion.is_some();
    law.friction_load == FrictionLoad::Magnitude || law.normal.limit_force() || !friction
}

/// Why LIGGGHTS runs no tangential dashpot: its `tangential history` adds γ_t·v_t only while
/// the spring k_t·|ξ| is below μ|f_n|, and does not count it against that limit. Its first force
/// (at set-up) does not advance the spring, so a contact that slides at the start gets the
/// whole γ_t·v_t: in friction/sliding-to-rolling-one-mu with γ_t = 0.04 kg/s the sphere spins
/// up to 4.8 rad/s in its first ten steps and slides 3.4 % shorter (measured on 2026-12-15).
pub const LIGGGHTS_TANGENTIAL_DASHPOT: &str =
    "the code adds the tangential dashpot only while the spring sticks, unlimited by Coulomb (a \
     sliding start gets the whole γ_t·v_t); set the tangential damping to 0";

/// What of the friction parts a code maps beyond the shared ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Friction {
    /// A tangential spring without a dashpot, no rolling or torsion (the biaxial decks).
    Plain,
    /// LIGGGHTS: also one of rolling or torsion resistance as `rolling_friction epsd3` (the
    /// linear law), whose dashpot acts only below the limit (contact-mappings.md §2.2, §2.4).
    /// The tangential spring stays undamped: see [`LIGGGHTS_TANGENTIAL_DASHPOT`].
    Liggghts,
    /// Also the tangential dashpot (as a ratio of the normal one) and rolling and torsion
    /// springs (`rolling sds`, `twisting sds`): LAMMPS.
    WithSpin,
}

/// The representability checks LIGGGHTS and LAMMPS share (YADE too, but for its friction).
pub fn supports(case: &Case, built: &BuiltCase) -> Result<(), String> {
    supports_with(case, built, Friction::Plain)
}

/// The representability checks, with the friction a code maps.
pub fn supports_with(_case: &Case, built: &BuiltCase, friction: Friction) -> Result<(), String> {
    let law = &built.scene.law;
    if built.scene.dimension == engine::dimension::Dimension::Two {
        return Err("2D discs are engine-only here (not mapped to a 2D deck)".into());
    }
    if built
        .scene
        .walls
        .iter()
        .any(|w| w.reduced_radius_factor != 1.0)
    {
        return Err(
            "the code takes R* = r against a wall; the case asks for [scene] \
             wall_reduced_radius = \"half_radius\" (YADE's walls)"
                .into(),
        );
    }
    let spin = law.rolling.is_some() || law.torsion.is_some();
    if spin && friction == Friction::Plain {
        return Err("Luding's rolling and torsion springs are not mapped to this code".into());
    }
    for p in [law.rolling, law.torsion].into_iter().flatten() {
        if p.mu_static != p.mu_dynamic() {
            return Err("the code has one rolling and one twisting coefficient; μ_s ≠ μ_d".into());
        }
    }
    if spin {
        one_radius_per_type(&built.scene)?;
    }
    if spin && friction == Friction::Liggghts {
        epsd3_maps(&built.scene)?;
    }
    if !compressive_load_maps(law) {
        return Err(COMPRESSIVE_LOAD.into());
    }
    match law.tangential {
        None | Some(TangentialModel::Sliding(_)) => {}
        Some(TangentialModel::Mindlin(m)) => mindlin_maps(law, &m)?,
        Some(other) => {
            return Err(format!(
                "the {} tangential model is not mapped to this code",
                other.name()
            ))
        }
    }
    if let Some(t) = law.sliding() {
        if t.mu_static != t.mu_dynamic() {
            return Err("the code has one friction coefficient; μ_s ≠ μ_d".into());
        }
        let normal_dashpot = match law.normal {
            NormalModel::Linear(p) => !matches!(p.damping_kind(), LinearDamping::None),
            _ => false,
        };
        if t.damping != 0.0 && friction != Friction::WithSpin {
            return Err(LIGGGHTS_TANGENTIAL_DASHPOT.into());
        }
        if t.damping != 0.0 && !normal_dashpot && friction == Friction::WithSpin {
            return Err(
                "the code's tangential dashpot is a multiple of the normal one, and the case has \
                 no normal dashpot"
                    .into(),
            );
        }
        // LIGGGHTS also maps it with Luding's law, as `model luding tangential tan_luding`.
        let luding_here =
            friction == Friction::Liggghts && matches!(law.normal, NormalModel::Luding(_));
        if !matches!(law.normal, NormalModel::Linear(_)) && !luding_here {
            return Err("sliding friction is mapped with the linear normal law only".into());
        }
    }
    for w in &built.scene.walls {
        crate::backend::deck_walls::deck_wall(w, &built.scene.particles.position)?;
    }
    if let NormalModel::Linear(p) = law.normal {
        if let LinearDamping::Calibrated(_) = p.damping_kind() {
            one_mass_per_type(&built.scene)?;
        }
    }
    Ok(())
}

/// Whether LIGGGHTS's `rolling_friction epsd3` represents the law's rolling or torsion spring:
/// one of the two (`torsionTorque on` puts the twist into the rolling spring), a constant
/// normal stiffness k_n (its spring is c_k·k_n·μ²·R*², c_k one global scalar ≥ 1) and, with a
/// dashpot, one mass per type (its dashpot scales with the pair's rolling inertia).
fn epsd3_maps(scene: &Scene) -> Result<(), String> {
    let law = &scene.law;
    let part = match (law.rolling, law.torsion) {
        (Some(_), Some(_)) => {
            return Err(
                "LIGGGHTS has one rolling spring (torsionTorque folds the twist into it); \
                        the case has rolling and torsion resistance"
                    .into(),
            )
        }
        (Some(p), None) | (None, Some(p)) => p,
        (None, None) => return Ok(()),
    };
    let NormalModel::Linear(normal) = law.normal else {
        return Err(
            "LIGGGHTS's rolling spring (epsd3) scales with the normal stiffness; it is mapped \
             with the linear law only"
                .into(),
        );
    };
    let c_k = epsd3_stiffness_factor(normal.stiffness, &part);
    if !(c_k >= 1.0) {
        return Err(format!(
            "LIGGGHTS's epsd3 needs k/(k_n·μ²) ≥ 1 (rollingStiffness); the case has {c_k}"
        ));
    }
    if part.damping != 0.0 {
        one_mass_per_type(scene)?;
    }
    Ok(())
}

/// c_k = k/(k_n·μ²): epsd3's `rollingStiffness`, whose spring c_k·k_n·μ²·R*² is the engine's
/// K = k·R*² at the arm R*.
pub fn epsd3_stiffness_factor(normal_stiffness: f64, part: &CoulombParams) -> f64 {
    part.stiffness / (normal_stiffness * part.mu_static * part.mu_static)
}

/// The mass of each material's particles, when each material has one size: the per-type-pair
/// damping of a restitution-calibrated law is exact only then.
pub fn one_mass_per_type(scene: &Scene) -> Result<Vec<f64>, String> {
    one_value_per_type(scene, &scene.particles.mass).map_err(|_| {
        "a restitution-calibrated damping maps to a per-type constant only when every material \
         has one particle size"
            .into()
    })
}

/// The radius of each material's particles, when each material has one size (a rolling or
/// twisting spring maps with the type pair's R*).
pub fn one_radius_per_type(scene: &Scene) -> Result<Vec<f64>, String> {
    one_value_per_type(scene, &scene.particles.radius).map_err(|_| {
        "rolling and twisting springs map per type pair only when every material has one \
         particle size"
            .into()
    })
}

/// The per-particle `values` as one per material, when every particle of a material has the
/// same (to 1e-12); NaN for a material without particles.
fn one_value_per_type(scene: &Scene, values: &[f64]) -> Result<Vec<f64>, ()> {
    let n_mat = scene.materials();
    let mut per_type = vec![f64::NAN; n_mat];
    for (&m, &v) in scene.particles.material.iter().zip(values) {
        let slot = &mut per_type[m];
        if slot.is_nan() {
            *slot = v;
        } else if (*slot - v).abs() > 1e-12 * *slot {
            return Err(());
        }
    }
    Ok(per_type)
}

/// R* of atom types a and b (0-based; a wall type counts as flat: R* = r of the other).
pub fn type_reduced_radius(radius: &[f64], a: usize, b: usize) -> f64 {
    match (radius.get(a), radius.get(b)) {
        (Some(ra), Some(rb)) if ra.is_finite() && rb.is_finite() => ra * rb / (ra + rb),
        (Some(r), _) | (_, Some(r)) if r.is_finite() => *r,
        _ => 1.0,
    }
}

/// The reduced mass of atom types a and b (0-based; wall types count as infinitely heavy).
pub fn type_reduced_mass(mass: &[f64], a: usize, b: usize) -> f64 {
    match (mass.get(a), mass.get(b)) {
        (Some(ma), Some(mb)) if ma.is_finite() && mb.is_finite() => ma * mb / (ma + mb),
        (Some(m), _) | (_, Some(m)) if m.is_finite() => *m,
        _ => 1.0,
    }
}

/// E* between atom types a and b from the scene's elastic constants (rigid walls add nothing).
pub fn type_modulus(scene: &Scene, a: usize, b: usize) -> f64 {
    let c = |k: usize| scene.elastic[k].map_or(0.0, |e| e.compliance());
    1.0 / (c(a) + c(b))
}

/// G* between atom types a and b (rigid walls add nothing): 1/G* = s_a + s_b with the shear
/// compliances s = (2 − ν)/G; a finite stand-in for a pair of rigid types, which never touch.
pub fn type_shear_modulus(scene: &Scene, a: usize, b: usize) -> f64 {
    let s = |k: usize| scene.elastic[k].map_or(0.0, |e| e.shear_compliance());
    Some(1.0 / (s(a) + s(b)))
        .filter(|g| g.is_finite())
        .unwrap_or(1.0)
}

/// The friction coefficient of the law's tangential part (0 without one).
pub fn friction_coefficient(law: &LawSpec) -> f64 {
    match (law.sliding(), law.mindlin()) {
        (Some(t), _) => t.mu_static,
        (_, Some(m)) => m.mu_static,
        _ => 0.0,
    }
}

/// E [Pa] and ν of atom type k as a code's material: a rigid wall is E = 1e30 (ν = 0.3), the
/// stiffest the codes take, whose compliances are below round-off against any particle's.
pub fn type_elastic(scene: &Scene, k: usize) -> (f64, f64) {
    match scene.elastic[k] {
        Some(e) if !e.is_rigid() => (e.youngs_modulus, e.poisson_ratio),
        _ => (1.0e30, 0.3),
    }
}

/// The normal damping per unit mass γ/m* [1/s] (or γ [kg/s] when `absolute`) of a linear law
/// between atom types a and b.
pub fn linear_damping(
    scene: &Scene,
    stiffness: f64,
    damping: LinearDamping,
    a: usize,
    b: usize,
) -> f64 {
    match damping {
        LinearDamping::None => 0.0,
        LinearDamping::Absolute(g) => g,
        LinearDamping::Calibrated(c) => {
            let mass = one_mass_per_type(scene).unwrap_or_default();
            c * (stiffness / type_reduced_mass(&mass, a, b)).sqrt()
        }
    }
}

/// The (t, δ) points of a loop case's path.
fn loop_path(case: &Case) -> Vec<(f64, f64)> {
    case.file.overlap_loop.as_ref().map_or(Vec::new(), |l| {
        l.path.iter().map(|p| (p[0], p[1])).collect()
    })
}

/// The line of centres of a loop case's two particles, from the first to the second.
fn loop_axis(scene: &Scene) -> Vec3 {
    let x = &scene.particles.position;
    (x[1] - x[0]).normalize()
}

/// The scene a code runs a loop case from: the second particle placed at the path's first
/// overlap along the line of centres, both at rest (`fix move` drives them).
pub fn loop_scene(case: &Case, scene: &Scene) -> Scene {
    let mut s = scene.clone();
    if let (Some(&(_, d0)), 2) = (loop_path(case).first(), s.particles.len()) {
        let n = loop_axis(scene);
        let reach = s.particles.radius[0] + s.particles.radius[1];
        s.particles.position[1] = s.particles.position[0] + n * (reach - d0);
        for v in s
            .particles
            .velocity
            .iter_mut()
            .chain(&mut s.particles.angular_velocity)
        {
            *v = Vec3::zeros();
        }
    }
    s
}

/// The prescribed path as runs: the first particle held, the second moved along the line of
/// centres at the path's slope, segment by segment (`fix move linear`, positions from the
/// segment's start), a dump every step.
fn loop_tail(case: &Case, scene: &Scene, liggghts: bool) -> String {
    let mut d = String::new();
    let _ = writeln!(d, "timestep        {:?}", scene.dt);
    d.push_str("group           ga id 1\ngroup           gb id 2\n");
    d.push_str("fix             ma ga move linear 0.0 0.0 0.0\n");
    d += &dump::command("d1", 1, "dump.txt", dump::DUMP_COLUMNS, liggghts);
    d.push_str("thermo          1000\n");
    let n = loop_axis(scene);
    for w in loop_path(case).windows(2) {
        let ((t0, d0), (t1, d1)) = (w[0], w[1]);
        let steps = ((t1 - t0) / scene.dt).round() as u64;
        // δ grows as the second particle approaches the first: v = −δ̇·n.
        let v = n * (-(d1 - d0) / (t1 - t0));
        let _ = writeln!(
            d,
            "fix             mb gb move linear {:?} {:?} {:?}\nrun             {steps}\nunfix           mb",
            v.x, v.y, v.z
        );
    }
    d
}

/// A loop case's series from a dump: t, δ from the positions, δ̇ from the velocities and f_n
/// from the force on the first particle, one row per step (a step dumped twice, at the end of
/// one run and the start of the next, counts once).
pub fn loop_series(frames: &[dump::Frame], case: &Case, scene: &Scene) -> Result<Series, String> {
    let t0 = loop_path(case).first().map_or(0.0, |p| p.0);
    let r = &scene.particles.radius;
    let mut series = Series::new(&["t", "overlap", "overlap_rate", "normal_force"]);
    let mut last = None;
    for frame in frames {
        if last == Some(frame.step) {
            continue;
        }
        last = Some(frame.step);
        let [a, b] = frame.atoms.as_slice() else {
            return Err(format!(
                "step {}: expected two atoms in the dump",
                frame.step
            ));
        };
        let gap = b.x - a.x;
        let n = gap.normalize();
        series.rows.push(vec![
            t0 + frame.step as f64 * scene.dt,
            r[0] + r[1] - gap.norm(),
            (a.v - b.v).dot(&n),
            -a.f.dot(&n),
        ]);
    }
    Ok(series)
}

/// Lines that set gravity, the integrator, the time step, the output and the run.
pub fn tail(case: &Case, scene: &Scene, liggghts: bool) -> String {
    if case.file.case.kind == CaseKind::Loop {
        return loop_tail(case, scene, liggghts);
    }
    let mut d = String::new();
    let g = scene.gravity;
    if g.norm() > 0.0 {
        let u = g / g.norm();
        let _ = writeln!(
            d,
            "fix             grav all gravity {:?} vector {:?} {:?} {:?}",
            g.norm(),
            u.x,
            u.y,
            u.z
        );
    }
    d.push_str("fix             integr all nve/sphere\n");
    let _ = writeln!(d, "timestep        {:?}", scene.dt);
    match case.file.case.kind {
        CaseKind::Bulk => {
            let every = (scene.steps / 20).max(1);
            // `compute ke` is ½Σmv²; the thermo keyword `ke` is the temperature's, which drops
            // the centre-of-mass degrees of freedom (zero for a single sphere).
            d.push_str("compute         tke all ke\ncompute         rke all erotate/sphere\n");
            d.push_str("thermo_style    custom step atoms c_tke c_rke\n");
            let _ = writeln!(d, "thermo          {every}");
            d.push_str("thermo_modify   norm no\n");
        }
        kind @ (CaseKind::Cooling | CaseKind::Agglomeration) => {
            // The energies and the centre-of-mass velocity, from which the harness takes the
            // temperatures (not from the codes' own `temp`, which is in kelvin).
            d.push_str("compute         tke all ke\ncompute         rke all erotate/sphere\n");
            for axis in ["x", "y", "z"] {
                let _ = writeln!(d, "variable        vcm{axis} equal vcm(all,{axis})");
            }
            d.push_str("thermo_style    custom step atoms c_tke c_rke v_vcmx v_vcmy v_vcmz\n");
            let _ = writeln!(d, "thermo          {}", case.series_every(scene.steps));
            d.push_str("thermo_modify   norm no format float %.15g\n");
            if kind == CaseKind::Agglomeration {
                // The positions, from which the harness finds the clusters as for every code.
                let every = case.series_every(scene.steps);
                d += &dump::command("d2", every, "frames.txt", dump::POSITION_COLUMNS, liggghts);
            }
        }
        CaseKind::Silo => d += &super::thermo::silo_tail(case.series_every(scene.steps)),
        CaseKind::Pile => d += &super::thermo::pile_tail(case.series_every(scene.steps), scene),
        _ => {
            // Positions, velocities, forces and spins, from which the two-body series come.
            let every = case.series_every(scene.steps);
            d += &dump::command("d1", every, "dump.txt", dump::DUMP_COLUMNS, liggghts);
            d.push_str("thermo          1000\n");
        }
    }
    let _ = writeln!(d, "run             {}", scene.steps);
    d
}

/// The deck with a dump of every particle's position and velocity every `every` steps
/// (`dembench run --particles`), before its first `run`.
pub fn with_particle_dump(deck: String, every: Option<u64>, liggghts: bool) -> String {
    let Some(every) = every else {
        return deck;
    };
    use crate::particles::{DUMP_COLUMNS, DUMP_FILE};
    let d = dump::command("dp", every, DUMP_FILE, DUMP_COLUMNS, liggghts);
    match deck.find("\nrun ") {
        Some(k) => format!("{}{d}{}", &deck[..k + 1], &deck[k + 1..]),
        None => deck + &d,
    }
}

/// Writes the data file and the deck into `dir`.
pub fn prepare(scene: &Scene, deck: String, dir: &Path) -> Result<(), String> {
    let write = |name: &str, text: String| {
        std::fs::write(dir.join(name), text).map_err(|e| format!("{name}: {e}"))
    };
    write("particles.data", super::data_file::write(scene))?;
    super::stl::write_files(scene, dir)?;
    write("in.deck", deck)
}

/// The command that runs `in.deck` with a LIGGGHTS or LAMMPS binary.
pub fn command(binary: &str) -> std::process::Command {
    let mut c = std::process::Command::new(binary);
    c.args(["-in", "in.deck", "-log", "log.txt", "-screen", "none"]);
    c
}

/// Reads the output of a LIGGGHTS or LAMMPS run in `dir` (and turns its particle dump, when it
/// wrote one, into `particles.csv`).
pub fn parse(case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String> {
    if built.particle_frames.is_some() && dir.join(crate::particles::DUMP_FILE).is_file() {
        let dump = dir.join(crate::particles::DUMP_FILE);
        let frames = dump::read_table(&dump, crate::particles::DUMP_COLUMNS)?;
        crate::particles::from_dump(dir, frames, built.scene.dt)?;
    }
    match case.file.case.kind {
        CaseKind::Bulk => thermo_series(&dir.join("log.txt"), built.scene.dt),
        CaseKind::Cooling => cooling_series(&dir.join("log.txt"), &built.scene),
        CaseKind::Silo => silo_series(&dir.join("log.txt"), built.scene.dt),
        CaseKind::Pile => super::thermo::pile_series(&dir.join("log.txt"), built.scene.dt),
        CaseKind::Agglomeration => {
            let scene = &built.scene;
            let frames = dump::read_positions(&dir.join("frames.txt"), scene.particles.len())?;
            dump::with_clusters(cooling_series(&dir.join("log.txt"), scene)?, &frames, scene)
        }
        CaseKind::Loop => loop_series(&dump::read(&dir.join("dump.txt"))?, case, &built.scene),
        _ => {
            let frames = dump::read(&dir.join("dump.txt"))?;
            dump::two_body_series(&frames, &built.scene)
        }
    }
}

/// The main-loop seconds from a log.
pub fn loop_seconds(dir: &Path) -> Option<f64> {
    dump::loop_time(&std::fs::read_to_string(dir.join("log.txt")).ok()?)
}

/// How long a version probe may take before it is killed: 20 s, or `DEMBENCH_PROBE_TIMEOUT`
/// seconds.
pub fn probe_timeout() -> std::time::Duration {
    let seconds = std::env::var("DEMBENCH_PROBE_TIMEOUT")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| *s > 0.0)
        .unwrap_or(20.0);
    std::time::Duration::from_secs_f64(seconds)
}

/// How much of a probe's output is read (a version is in its first lines).
const PROBE_BYTES: u64 = 64 * 1024;

/// Runs a version probe in a scratch folder that is removed afterwards, so that a code that
/// writes a log wherever it starts (`liggghts -h` writes `log.liggghts`) leaves nothing behind.
/// The probe writes into files there, is killed after [`probe_timeout`], and only the first
/// 64 KB of what it printed are read: a hanging or chattering binary cannot stall a run.
pub fn probe(binary: &str, args: &[&str]) -> Option<String> {
    use std::io::Read;
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let scratch =
        std::env::temp_dir().join(format!("dembench-probe-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&scratch).ok()?;
    let output = scratch.join("probe.out");
    let result = (|| {
        let file = std::fs::File::create(&output).ok()?;
        let mut child = std::process::Command::new(binary)
            .args(args)
            .current_dir(&scratch)
            .stdin(std::process::Stdio::null())
            .stdout(file.try_clone().ok()?)
            .stderr(file)
            .spawn()
            .ok()?;
        let (start, timeout) = (std::time::Instant::now(), probe_timeout());
        loop {
            match child.try_wait() {
                Ok(Some(_)) => break,
                Ok(None) if start.elapsed() > timeout => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return None;
                }
                Ok(None) => std::thread::sleep(std::time::Duration::from_millis(10)),
                Err(_) => return None,
            }
        }
        let mut text = Vec::new();
        std::fs::File::open(&output)
            .ok()?
            .take(PROBE_BYTES)
            .read_to_end(&mut text)
            .ok()?;
        Some(String::from_utf8_lossy(&text).into_owned())
    })();
    let _ = std::fs::remove_dir_all(&scratch);
    result
}

/// The first line of a probe's output that starts with `starts`.
pub fn version_line(binary: &str, args: &[&str], starts: &str) -> Option<String> {
    probe(binary, args)?
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with(starts))
        .map(str::to_string)
}
