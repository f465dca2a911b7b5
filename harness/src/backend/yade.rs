//! YADE 2023.02a (Debian `yade`): a generated Python script run as `yade -n -x script.py`.
//!
//! - linear: `ViscElMat(kn = 2k, cn = 2γ, ks = 2k_t, cs = 0)`: YADE combines two materials in
//!   series, so each carries twice the contact value (yade.md §1); the wall gets the same
//!   material, so sphere–wall contacts get k too. γ is the case's pair value (calibrated for
//!   the case's one contact type); a mesh's facets among many spheres get the cn whose series
//!   with the spheres' gives the sphere–facet γ of m* = m;
//! - Hertz: `FrictMat(young = E, poisson = ν)` with `Ip2_FrictMat_FrictMat_MindlinPhys`,
//!   `betan` = c/2 for the damped law (c_n = 2β_n·√(m*·S_n) is the engine's c·√(m*·S_n)) and
//!   `betas` = 0; rigid walls get E = 1e30;
//! - Luding: `LudingMat(k1, kp = k̂2, kc, PhiF = φ_f, G0 = γ0, ks = 0)`; the harmonic-mean
//!   combination keeps the values of identical materials;
//! - friction: `frictionAngle = atan μ`;
//! - rolling and torsion resistance: `CohFrictMat(young = k/r, poisson = k_t/k,
//!   momentRotationLaw = True)` with `Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm
//!   = True, always_use_moment_law = True)`, walls as boxes (YADE's walls have no ScGeom6D), see
//!   [`cohfrict`]. Its moments, like its forces, have no dashpot, so it maps only undamped laws.
//!
//! Both ViscEl and Mindlin clip the normal force at zero, so a damped law maps only with
//! `limit_force = true`. YADE integrates with leapfrog: the recorder sits before
//! `NewtonIntegrator`, so each row has x_n, the force at x_n and v_{n−½}, the velocity the
//! dashpot used; the trajectory is the engine's velocity Verlet trajectory.

use super::dump::{self, Atom, Frame};
use super::yade_cohfrict::cohfrict_maps;
pub use super::yade_cohfrict::{cohfrict, CohFrict};
use super::yade_rows::{periodic_offset, position_frames};
pub use super::yade_rows::{read_rows, Rows};
use super::{lammps_family as family, CaseWriter, ExternalCode};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::series::Series;
use crate::translate;
use engine::contact::friction::MindlinHistory;
use engine::contact::normal::{HertzParams, LinearDamping, LudingParams};
use engine::contact::{NormalModel, TangentialModel};
use engine::material::reduced_mass;
use engine::simulation::Scene;
use engine::Vec3;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The YADE backend.
pub struct Yade;

/// The contact damping γ [kg/s] of a linear law for the scene's first contact type.
pub(super) fn pair_damping(scene: &Scene, stiffness: f64, damping: LinearDamping) -> f64 {
    let s = &scene.particles;
    let m = if scene.walls.is_empty() && s.len() >= 2 {
        reduced_mass(s.mass[0], s.mass[1])
    } else {
        s.mass[0]
    };
    match damping {
        LinearDamping::None => 0.0,
        LinearDamping::Absolute(g) => g,
        LinearDamping::Calibrated(c) => c * (m * stiffness).sqrt(),
    }
}

/// The material constructor for material (or wall) partner k.
fn material(scene: &Scene, k: usize, density: f64) -> String {
    let law = &scene.law;
    let kt = law.sliding().map_or(0.0, |t| t.stiffness);
    let mu = family::friction_coefficient(law);
    let angle = translate::yade_friction_angle(mu);
    if let Some(c) = cohfrict(scene) {
        return format!(
            "CohFrictMat(young={:?}, poisson={:?}, density={density:?}, frictionAngle={angle:?}, \
             isCohesive=False, momentRotationLaw=True, alphaKr={:?}, alphaKtw={:?}, etaRoll={:?}, \
             etaTwist={:?})",
            c.young, c.poisson, c.alpha_roll, c.alpha_twist, c.eta_roll, c.eta_twist
        );
    }
    match law.normal {
        NormalModel::Linear(p) => {
            let (stiffness, damping) = (p.stiffness, p.damping_kind());
            let (kn, mut cn) = translate::yade_viscel(stiffness, pair_damping(scene, stiffness, damping));
            // A mesh partner: the facets' cn for the sphere–facet γ of m* = m.
            let facet = super::yade_facets::facet_damping(scene, stiffness, damping);
            if let Some(gamma) = facet.filter(|_| k >= scene.materials()) {
                cn = translate::yade_viscel_partner(cn, gamma).unwrap_or(cn);
            }
            format!(
                "ViscElMat(kn={kn:?}, cn={cn:?}, ks={:?}, cs=0.0, density={density:?}, frictionAngle={angle:?})",
                2.0 * kt
            )
        }
        NormalModel::Hertz(_) => {
            let (young, poisson) = family::type_elastic(scene, k);
            format!("FrictMat(young={young:?}, poisson={poisson:?}, density={density:?}, frictionAngle={angle:?})")
        }
        NormalModel::Luding(LudingParams {
            k1,
            k2_max,
            kc,
            phi_f,
            damping,
            ..
        }) => format!(
            "LudingMat(k1={k1:?}, kp={k2_max:?}, kc={kc:?}, PhiF={phi_f:?}, G0={damping:?}, ks=0.0, density={density:?}, frictionAngle=0.0)"
        ),
        // Rejected by `Script::supports`.
        _ => "unsupported".into(),
    }
}

/// The script text for a scene.
pub fn script(case: &Case, scene: &Scene) -> String {
    let s = &scene.particles;
    let law = &scene.law;
    let mut py = String::from("# generated by dembench for YADE 2023.02a: yade -n -x script.py\n");
    py.push_str("import json, time\nfrom yade import utils\n");
    let n_mat = scene.materials();
    for k in 0..scene.elastic.len() {
        let density = (0..s.len())
            .find(|&i| s.material[i] == k)
            .map_or(1000.0, |i| {
                s.mass[i] / (4.0 / 3.0 * std::f64::consts::PI * s.radius[i].powi(3))
            });
        let _ = writeln!(
            py,
            "m{k} = O.materials.append({})",
            material(scene, k, density)
        );
    }
    // YADE's periodic cell starts at the origin: positions go in shifted by the box's lo.
    let offset = periodic_offset(scene);
    if let Some(p) = &scene.periodic {
        let l = p.hi - p.lo;
        let _ = writeln!(
            py,
            "O.periodic = True\nO.cell.setBox({:?}, {:?}, {:?})",
            l.x, l.y, l.z
        );
    }
    py.push_str("bodies = []\nfor (x, y, z, r, m, vx, vy, vz, wx, wy, wz) in [\n");
    for i in 0..s.len() {
        let (x, v, w) = (s.position[i] - offset, s.velocity[i], s.angular_velocity[i]);
        let _ = writeln!(
            py,
            "  ({:?}, {:?}, {:?}, {:?}, m{}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}),",
            x.x, x.y, x.z, s.radius[i], s.material[i], v.x, v.y, v.z, w.x, w.y, w.z
        );
    }
    py.push_str(
        "]:\n    b = utils.sphere((x, y, z), r, material=m)\n    b.state.vel = Vector3(vx, vy, vz)\n    \
         b.state.angVel = Vector3(wx, wy, wz)\n    bodies.append(O.bodies.append(b))\n",
    );
    let moments = cohfrict(scene).is_some();
    let r_max = s.radius.iter().copied().fold(0.0, f64::max);
    for (k, w) in scene.walls.iter().enumerate() {
        let (axis, c, sign) = family::axis_plane(&w.normal, &w.point).expect("checked by supports");
        if moments {
            // A box whose face is the wall plane, 1 m wide, 10 radii deep.
            let depth = 10.0 * r_max;
            let mut centre = [0.0; 3];
            let mut half = [1.0; 3];
            centre[axis] = c - sign * depth;
            half[axis] = depth;
            let _ = writeln!(
                py,
                "O.bodies.append(utils.box(({:?}, {:?}, {:?}), ({:?}, {:?}, {:?}), fixed=True, material=m{}))",
                centre[0], centre[1], centre[2], half[0], half[1], half[2], n_mat + k
            );
        } else {
            let _ = writeln!(
                py,
                "O.bodies.append(utils.wall({c:?}, axis={axis}, sense={}, material=m{}))",
                if sign > 0.0 { 1 } else { -1 },
                n_mat + k
            );
        }
    }
    py += &super::yade_facets::bodies(scene);
    let (facet_bound, facet_geometry, facets_apart) = super::yade_facets::functors(scene);
    let (ip2, law2) = match law.normal {
        _ if moments => (
            "Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()".to_string(),
            "Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)",
        ),
        NormalModel::Linear(_) => (
            "Ip2_ViscElMat_ViscElMat_ViscElPhys()".to_string(),
            "Law2_ScGeom_ViscElPhys_Basic()",
        ),
        // c_n = 2β_n·√(m*·k_n) with the tangent stiffness k_n = S_n: β_n = c/2 gives the engine's
        // dashpot exactly (YADE's `en` goes through Thornton's fit instead, measured 6e-4 off
        // at e = 0.3), and β_s = 0 keeps the shear undamped (it defaults to β_n).
        NormalModel::Hertz(hertz) => (
            match hertz.damping_factor() {
                c if c > 0.0 => format!(
                    "Ip2_FrictMat_FrictMat_MindlinPhys(betan=MatchMaker(algo='val', val={:?}), betas=MatchMaker(algo='val', val=0.0))",
                    0.5 * c
                ),
                _ => "Ip2_FrictMat_FrictMat_MindlinPhys()".to_string(),
            },
            "Law2_ScGeom_MindlinPhys_Mindlin()",
        ),
        NormalModel::Luding(_) => (
            "Ip2_LudingMat_LudingMat_LudingPhys()".to_string(),
            "Law2_ScGeom_LudingPhys_Basic()",
        ),
        // Rejected by `Script::supports`.
        _ => ("unsupported".to_string(), "unsupported"),
    };
    let g = scene.gravity;
    let (every, record) = match case.file.case.kind {
        CaseKind::Bulk => ((scene.steps / 20).max(1), "bulk"),
        CaseKind::Cooling => (case.series_every(scene.steps), "cooling"),
        CaseKind::Agglomeration => (case.series_every(scene.steps), "agglomeration"),
        k @ (CaseKind::Silo | CaseKind::Pile) => (case.series_every(scene.steps), k.as_str()),
        _ => (case.series_every(scene.steps), "bodies"),
    };
    let _ = write!(
        py,
        "rows = []\nframes = []\n\
         def record():\n    \
             if '{record}' in ('silo', 'pile'):\n        \
                 if '{record}' == 'pile': first = sum(O.forces.f(i)[2] for i in facets[-1])\n        \
                 else: first = sum(O.bodies[i].state.mass for i in bodies if O.bodies[i].state.pos[2] < 0.0)\n        \
                 ke = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in bodies)\n        \
                 rows.append([O.iter, first, ke])\n        \
                 return\n    \
             if '{record}' == 'agglomeration':\n        \
                 frames.append([c for i in bodies for c in O.bodies[i].state.pos])\n    \
             if '{record}' in ('bulk', 'cooling', 'agglomeration'):\n        \
                 ke = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in bodies)\n        \
                 rke = sum(0.5 * O.bodies[i].state.inertia[0] * O.bodies[i].state.angVel.squaredNorm() for i in bodies)\n        \
                 p = sum((O.bodies[i].state.mass * O.bodies[i].state.vel for i in bodies), Vector3.Zero)\n        \
                 rows.append([O.iter, ke, rke, p[0], p[1], p[2]])\n        \
                 return\n    \
             for i in bodies:\n        \
                 b = O.bodies[i]; f = O.forces.f(i); p = b.state.pos; v = b.state.vel; w = b.state.angVel\n        \
                 rows.append([O.iter, i + 1, p[0], p[1], p[2], v[0], v[1], v[2], f[0], f[1], f[2], w[0], w[1], w[2]])\n\
         O.engines = [\n    ForceResetter(),\n    \
             InsertionSortCollider([Bo1_Sphere_Aabb(), {bo1}{facet_bound}], verletDist={skin:?}{facets_apart}),\n    \
             InteractionLoop([{ig2}{facet_geometry}], [{ip2}], [{law2}]),\n    \
             PyRunner(command='record()', iterPeriod={every}, initRun=True),\n    \
             NewtonIntegrator(damping=0.0, gravity=({:?}, {:?}, {:?})),\n]\n\
         O.dt = {:?}\n\
         start = time.time()\n\
         O.run({}, True)\n\
         seconds = time.time() - start\n\
         with open('rows.json', 'w') as out:\n    json.dump({{'kind': '{record}', 'rows': rows, 'frames': frames, 'loop_seconds': seconds}}, out)\n\
         print('RESULT done', seconds)\n",
        g.x,
        g.y,
        g.z,
        scene.dt,
        scene.steps,
        skin = scene.skin.unwrap_or(0.4 * r_max),
        bo1 = if moments { "Bo1_Box_Aabb()" } else { "Bo1_Wall_Aabb()" },
        ig2 = if moments {
            "Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Box_Sphere_ScGeom6D()"
        } else {
            "Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()"
        },
    );
    py
}

/// Why Luding's law with walls maps to YADE only with elastic wall contacts.
pub const LUDING_WALLS: &str =
    "YADE's Luding law takes a12 = 0 against a wall (its radii come from \
     Sphere shapes), so its wall contacts are elastic with k̂2 and not adhesive; the case maps \
     with [contact.normal] wall_contacts = \"elastic\"";

/// Whether a Luding law's wall contacts are YADE's: elastic.
pub fn luding_walls_map(normal: &NormalModel) -> bool {
    matches!(
        normal,
        NormalModel::Luding(LudingParams {
            wall_contacts: engine::contact::normal::luding::WallContacts::Elastic,
            ..
        })
    )
}

/// What every YADE script needs of the case: spheres, one friction coefficient, axis-aligned
/// walls.
pub fn supports_friction(built: &BuiltCase) -> Result<(), String> {
    let scene = &built.scene;
    let law = &scene.law;
    if scene.dimension == engine::dimension::Dimension::Two {
        return Err("YADE has no discs: 2D cases are engine-only".into());
    }
    if scene.periodic.is_some_and(|p| p.periodic != [true; 3]) {
        return Err("YADE's periodic cell repeats along x, y and z at once".into());
    }
    if law.rolling.is_some() || law.torsion.is_some() {
        cohfrict_maps(scene)?;
    }
    if !family::compressive_load_maps(law) {
        return Err(family::COMPRESSIVE_LOAD.into());
    }
    match law.tangential {
        None => {}
        Some(TangentialModel::Sliding(t)) if t.mu_static != t.mu_dynamic() || t.damping != 0.0 => {
            return Err("YADE friction has one coefficient and no tangential dashpot here".into());
        }
        Some(TangentialModel::Sliding(_)) => {}
        Some(TangentialModel::Mindlin(m)) => {
            family::mindlin_maps(law, &m)?;
            if m.history != MindlinHistory::Force {
                return Err(
                    "YADE's Mindlin law increments the tangential force (history = \"force\")"
                        .into(),
                );
            }
        }
        Some(other) => {
            return Err(format!(
                "the {} tangential model is not mapped to YADE",
                other.name()
            ))
        }
    }
    crate::backend::deck_walls::axis_planes_only(&scene.walls)
}

/// The script of a collision or bulk case.
pub struct Script;

impl CaseWriter for Script {
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String> {
        supports_friction(built)?;
        let scene = &built.scene;
        let law = &scene.law;
        let bulk = case.file.case.kind == CaseKind::Bulk;
        match law.normal {
            NormalModel::Linear(p) => {
                let (stiffness, damping) = (p.stiffness, p.damping_kind());
                if pair_damping(scene, stiffness, damping) != 0.0
                    && !law.normal.limit_force()
                    && !bulk
                {
                    return Err(
                        "YADE's ViscElPhys clips the normal force at zero; the case allows \
                         attractive forces (set limit_force = true)"
                            .into(),
                    );
                }
            }
            NormalModel::Hertz(HertzParams { restitution, .. }) => {
                if restitution.is_some_and(|e| e < 1.0) && !law.normal.limit_force() {
                    return Err(
                        "YADE's Mindlin law clips the damped normal force at zero; the case \
                         allows attractive forces (set limit_force = true)"
                            .into(),
                    );
                }
                if law.sliding().is_some() {
                    return Err("YADE's Mindlin tangential stiffness is not a constant k_t".into());
                }
                if scene.walls.iter().any(|w| w.reduced_radius_factor != 0.5) {
                    // Measured: a sphere on a YADE wall gives exactly the sphere–sphere δ_max,
                    // F_max and t_c, i.e. R* = r/2 with E* of a rigid wall.
                    return Err(
                        "YADE's Mindlin law takes R* = r/2 against a wall (the engine, LIGGGHTS \
                         and LAMMPS take r; [scene] wall_reduced_radius = \"half_radius\" \
                         takes YADE's)"
                            .into(),
                    );
                }
            }
            NormalModel::Luding(LudingParams { constant_k2, .. }) => {
                if constant_k2 {
                    return Err("YADE's Luding law always grows k2 with δ_max".into());
                }
                if law.sliding().is_some() {
                    return Err("friction with YADE's Luding law is not mapped".into());
                }
                if !scene.walls.is_empty() && !luding_walls_map(&law.normal) {
                    return Err(LUDING_WALLS.into());
                }
            }
            NormalModel::Sintering(_) => return Err(family::SINTERING_ENGINE_ONLY.into()),
            other => return Err(format!("the {} law is not mapped to YADE", other.name())),
        }
        Ok(())
    }

    fn meshes(&self, case: &Case, scene: &Scene) -> Result<(), String> {
        super::yade_facets::maps(case.file.case.kind, scene)
    }

    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String> {
        super::stl::write_files(&built.scene, dir)?;
        std::fs::write(dir.join("script.py"), script(case, &built.scene))
            .map_err(|e| format!("script.py: {e}"))
    }

    fn parse(&self, _case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String> {
        let rows = read_rows(dir)?;
        let dt = built.scene.dt;
        if rows.kind == "cooling" || rows.kind == "agglomeration" {
            let mass: f64 = built.scene.particles.mass.iter().sum();
            let mut s = Series::new(&crate::measure::cooling::COLUMNS);
            s.rows = rows
                .rows
                .iter()
                .map(|r| {
                    let p = Vec3::new(r[3], r[4], r[5]);
                    let peculiar = r[1] - 0.5 * p.norm_squared() / mass;
                    vec![
                        r[0] * dt,
                        2.0 * peculiar / (3.0 * mass),
                        2.0 * r[2] / (3.0 * mass),
                        r[1],
                        r[2],
                    ]
                })
                .collect();
            if rows.kind == "agglomeration" {
                let frames = position_frames(&rows, &built.scene)?;
                return dump::with_clusters(s, &frames, &built.scene);
            }
            return Ok(s);
        }
        if let Some(s) = super::yade_rows::series(&rows, dt) {
            return Ok(s);
        }
        if rows.kind == "bulk" {
            let mut s = Series::new(&["t", "kinetic_energy", "rotational_energy"]);
            s.rows = rows
                .rows
                .iter()
                .map(|r| vec![r[0] * dt, r[1], r[2]])
                .collect();
            return Ok(s);
        }
        let n = built.scene.particles.len();
        let mut frames: Vec<Frame> = Vec::new();
        for chunk in rows.rows.chunks(n) {
            let atoms = chunk
                .iter()
                .map(|r| Atom {
                    id: r[1] as usize,
                    x: Vec3::new(r[2], r[3], r[4]) + periodic_offset(&built.scene),
                    v: Vec3::new(r[5], r[6], r[7]),
                    f: Vec3::new(r[8], r[9], r[10]),
                    w: Vec3::new(r[11], r[12], r[13]),
                })
                .collect();
            frames.push(Frame {
                step: chunk[0][0] as u64,
                atoms,
            });
        }
        dump::two_body_series(&frames, &built.scene)
    }
}

impl ExternalCode for Yade {
    fn name(&self) -> &'static str {
        "yade"
    }

    fn package(&self) -> &'static str {
        "yade"
    }

    fn binary(&self) -> &'static str {
        "yade"
    }

    fn version(&self) -> Option<String> {
        family::version_line("yade", &["--version"], "Yade")
    }

    fn writer(&self, kind: CaseKind) -> Result<&'static dyn CaseWriter, &'static str> {
        match kind {
            CaseKind::Collision | CaseKind::Bulk | CaseKind::Cooling => Ok(&Script),
            CaseKind::Agglomeration | CaseKind::Silo | CaseKind::Pile => Ok(&Script),
            CaseKind::Biaxial | CaseKind::Cyclic => Ok(&super::yade_biaxial::Script),
            CaseKind::Loop => Err(family::LOOPS_ENGINE_ONLY),
            CaseKind::Motion => Ok(&Script),
            CaseKind::Staged => Ok(&super::yade_staged::Script),
        }
    }

    fn parallel(&self) -> super::parallel::Parallel {
        super::parallel::Parallel::Threads("-j")
    }

    fn command(&self) -> Command {
        let mut c = Command::new("yade");
        c.args(["-n", "-x", "script.py"]);
        c
    }

    fn log(&self, dir: &Path) -> PathBuf {
        dir.join("stderr.txt")
    }

    fn loop_seconds(&self, dir: &Path) -> Option<f64> {
        read_rows(dir).ok().map(|r| r.loop_seconds)
    }
}

#[cfg(test)]
mod tests {
    use super::{cohfrict, cohfrict_maps, position_frames, script, Rows, Scene};
    use crate::case::{build::build, load::load};

    /// An agglomeration script records the positions with every row, and its frames must match
    /// the rows and the bodies.
    #[test]
    fn an_agglomeration_script_records_positions_and_reads_them_back() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../cases/agglomeration/luding-3d.toml");
        let case = load(&path).unwrap();
        let scene = build(&case).unwrap().scene;
        let py = script(&case, &scene);
        assert!(py.contains("frames.append([c for i in bodies for c in O.bodies[i].state.pos])"));
        assert!(py.contains("'frames': frames"));
        assert!(py.contains("LudingMat(k1=10000.0, kp=50000.0, kc=50000.0, PhiF=0.005"));
        assert!(py.contains("O.periodic = True"));
        let n = scene.particles.len();
        let rows = |frames: usize, coordinates: usize| Rows {
            kind: "agglomeration".into(),
            rows: vec![vec![0.0; 6], vec![2500.0; 6]],
            frames: vec![vec![0.001; coordinates]; frames],
            frame_steps: Vec::new(),
            loop_seconds: 1.0,
        };
        assert_eq!(position_frames(&rows(2, 3 * n), &scene).unwrap().len(), 2);
        let e = position_frames(&rows(1, 3 * n), &scene).unwrap_err();
        assert!(e.contains("1 frames of positions for 2 rows"), "{e}");
        let e = position_frames(&rows(2, 3 * n - 3), &scene).unwrap_err();
        assert!(
            e.contains(&format!("coordinates, expected {}", 3 * n)),
            "{e}"
        );
        // A cyclic box's frames carry their own steps, sparser than the rows.
        let mut stepped = rows(2, 3 * n);
        stepped.frame_steps = vec![1250, 625];
        let frames = position_frames(&stepped, &scene).unwrap();
        assert_eq!(frames.iter().map(|f| f.0).collect::<Vec<_>>(), [625, 1250]);
        stepped.frame_steps.pop();
        let e = position_frames(&stepped, &scene).unwrap_err();
        assert!(e.contains("2 frames of positions for 1 frame steps"), "{e}");
    }

    fn scene(name: &str) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../cases")
            .join(name);
        build(&load(&path).unwrap()).unwrap().scene
    }

    /// YADE's moments: k_n = E·r, k_s = ν·k_n, rotational stiffness α·k_s·R1·R2 and limit
    /// η·min(R1, R2)·|f_n| with R1 = R2 = r on a box (measured). For a sphere on a wall they
    /// must give the engine's k·r² and μ·r·|f_n| (the arm is R* = r).
    #[test]
    fn cohfrict_moments_give_the_engines_spring_and_limit_on_a_wall() {
        for (name, rolling) in [
            ("friction/rolling-resistance-undamped.toml", true),
            ("friction/torsion-resistance-undamped.toml", false),
        ] {
            let s = scene(name);
            cohfrict_maps(&s).unwrap();
            let c = cohfrict(&s).unwrap();
            let r = s.particles.radius[0];
            let part = if rolling {
                s.law.rolling
            } else {
                s.law.torsion
            }
            .unwrap();
            let (alpha, eta, other) = if rolling {
                (c.alpha_roll, c.eta_roll, c.alpha_twist)
            } else {
                (c.alpha_twist, c.eta_twist, c.alpha_roll)
            };
            let kn = c.young * r;
            let ks = c.poisson * kn;
            let spring = alpha * ks * r * r;
            assert!(
                (spring / (part.stiffness * r * r) - 1.0).abs() < 1e-14,
                "{name}"
            );
            assert!(
                (eta * r / (part.mu_static * r) - 1.0).abs() < 1e-15,
                "{name}"
            );
            assert_eq!(other, 0.0, "{name}: the other moment is off");
        }
        // With dashpots (normal and rolling) the law does not map.
        assert!(cohfrict_maps(&scene("friction/rolling-resistance.toml")).is_err());
    }
}
