//! Biaxial boxes: the preparation of a packing, the VTK output, and the decks the external codes
//! get for the 3D plane-strain case (snapshots, reviewed).

mod common;

use harness::case::{build, load};
use std::path::Path;

/// A small 2D preparation: 120 discs compressed to p0 = 100 Pa.
fn small_case(dir: &Path) -> std::path::PathBuf {
    let text = r#"
[case]
name = "biaxial/small"
kind = "biaxial"

[time]
dt = 4.0e-6
duration = 0.02

[scene]
dimension = 2
initial_overlap_tolerance = 0.05

[[material]]
name = "disc"
density = 2000.0

[contact.normal]
model = "linear"
stiffness = 1.0e5
damping = 2.0

[contact.tangential]
model = "sliding"
stiffness = 2.0e4
mu_static = 0.5

[packing]
file = "small.json"
material = "disc"

[preparation]
count = 120
radius = [4.0e-4, 6.0e-4]
solid_fraction = 0.45
pressure = 100.0
wall_mass = 0.02
wall_damping = 20.0
duration = 0.3
seed = 3

[[wall]]
name = "left"
normal = [1.0, 0.0, 0.0]
frictionless = true

[[wall]]
name = "right"
normal = [-1.0, 0.0, 0.0]
frictionless = true
control = { mode = "stress", pressure = 100.0, mass = 0.02, damping = 0.5 }

[[wall]]
name = "bottom"
normal = [0.0, 0.0, 1.0]
frictionless = true

[[wall]]
name = "top"
normal = [0.0, 0.0, -1.0]
frictionless = true
control = { mode = "strain", profile = "cosine", strain = 0.05 }

[output]
snapshots = [0.0, 0.05]
vtk_frames = 4
"#;
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The preparation reaches its pressure in both directions, and the same seed writes the same
/// packing byte for byte.
#[test]
fn preparation_reaches_the_pressure_and_is_reproducible() {
    let dir = tempfile::tempdir().unwrap();
    let case = load(&small_case(dir.path())).unwrap();
    let first = harness::prepare::prepare(&case, None).unwrap();
    let s = first.packing.stress;
    assert!((s[0] / 100.0 - 1.0).abs() < 0.03, "σ_xx = {}", s[0]);
    assert!((s[2] / 100.0 - 1.0).abs() < 0.03, "σ_zz = {}", s[2]);
    assert!(
        first.kinetic_to_elastic < 0.05,
        "{}",
        first.kinetic_to_elastic
    );
    let bytes = std::fs::read(&first.path).unwrap();
    let again = dir.path().join("again.json");
    harness::prepare::prepare(&case, Some(&again)).unwrap();
    assert_eq!(bytes, std::fs::read(&again).unwrap());
}

/// `dembench run --vtk` on the small box writes particle and contact files ParaView reads,
/// with one point per particle and two per contact line, and the snapshots for the report.
#[test]
fn run_writes_vtk_files_and_snapshots() {
    let dir = tempfile::tempdir().unwrap();
    let path = small_case(dir.path());
    let case = load(&path).unwrap();
    harness::prepare::prepare(&case, None).unwrap();
    let out = dir.path().join("out");
    let status = assert_cmd::Command::cargo_bin("dembench")
        .unwrap()
        .args([
            "run",
            path.to_str().unwrap(),
            "--codes",
            "engine",
            "--vtk",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    // The run finishes (exit 1 only for its checks: this short box is not in equilibrium, and
    // `run` exits as `verify` does); what is tested here is what it wrote.
    assert!(
        matches!(status.status.code(), Some(0) | Some(1)),
        "{:?}: {}",
        status.status,
        String::from_utf8_lossy(&status.stderr)
    );
    let vtk = out.join("engine/vtk");
    let pvd = std::fs::read_to_string(vtk.join("particles.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 5, "{pvd}");
    let last = std::fs::read_to_string(vtk.join("particles_00005000.vtu")).unwrap();
    assert!(last.contains("NumberOfPoints=\"120\" NumberOfCells=\"120\""));
    for name in ["radius", "velocity", "angular_velocity", "force"] {
        assert!(last.contains(&format!("Name=\"{name}\"")), "{name}");
    }
    // At the start the packing is as prepared (frictionless, isostatic: Z ≈ 4).
    let net = std::fs::read_to_string(vtk.join("contacts_00000000.vtp")).unwrap();
    let lines: usize = net
        .split("NumberOfLines=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(lines > 180, "a packed box has about 2N contacts: {lines}");
    let conn = net.split("Name=\"connectivity\"").nth(1).unwrap();
    let numbers = conn
        .split("</DataArray>")
        .next()
        .unwrap()
        .split_once('>')
        .unwrap()
        .1
        .split_whitespace()
        .count();
    assert_eq!(numbers, 2 * lines);
    for s in ["strain-0.000.json", "strain-0.050.json"] {
        assert!(out.join("engine/snapshots").join(s).exists(), "{s}");
    }
}

/// The LIGGGHTS deck and the YADE script of the 3D plane-strain case (particle lines left out).
#[test]
fn decks_of_the_plane_strain_case() {
    let path = common::root().join("cases/biaxial/3d-plane-strain.toml");
    let case = load(&path).unwrap();
    let built = build::build(&case).unwrap();
    let dir = tempfile::tempdir().unwrap();
    harness::backend::liggghts_biaxial::prepare(&built, 250, dir.path()).unwrap();
    let deck = std::fs::read_to_string(dir.path().join("in.deck")).unwrap();
    insta::assert_snapshot!("liggghts_biaxial_deck", deck);
    let script = harness::backend::yade_biaxial::script(&built, 250).unwrap();
    let kept: Vec<&str> = script.lines().filter(|l| !l.starts_with("  (")).collect();
    insta::assert_snapshot!("yade_biaxial_script", kept.join("\n"));
}

/// The LIGGGHTS deck and the YADE script of the cyclic triaxial case: two stress-controlled
/// walls (two servos in LIGGGHTS, whose targets read each other's position) and the cycled axial
/// wall's profile (particle lines left out).
#[test]
fn decks_of_the_cyclic_triaxial_case() {
    let path = common::root().join("cases/cyclic/triaxial-1728-mu0.3.toml");
    let case = load(&path).unwrap();
    let built = build::build(&case).unwrap();
    let dir = tempfile::tempdir().unwrap();
    harness::backend::liggghts_biaxial::prepare(&built, 25, dir.path()).unwrap();
    let deck = std::fs::read_to_string(dir.path().join("in.deck")).unwrap();
    insta::assert_snapshot!("liggghts_cyclic_deck", deck);
    let script = harness::backend::yade_biaxial::script(&built, 25).unwrap();
    let kept: Vec<&str> = script.lines().filter(|l| !l.starts_with("  (")).collect();
    insta::assert_snapshot!("yade_cyclic_script", kept.join("\n"));
}

/// The load-controlled cyclic box: the axial wall is a servo plate in LIGGGHTS and a dynamic
/// wall in YADE, each under the cycled pressure p(t) (reviewed snapshots).
#[test]
fn decks_of_the_load_controlled_cyclic_case() {
    let path = common::root().join("studies/cyclic/triaxial-1728-mu0.3-load.toml");
    let case = load(&path).unwrap();
    let built = build::build(&case).unwrap();
    let dir = tempfile::tempdir().unwrap();
    harness::backend::liggghts_biaxial::prepare(&built, 25, dir.path()).unwrap();
    let deck = std::fs::read_to_string(dir.path().join("in.deck")).unwrap();
    insta::assert_snapshot!("liggghts_load_cyclic_deck", deck);
    let script = harness::backend::yade_biaxial::script(&built, 25).unwrap();
    let kept: Vec<&str> = script.lines().filter(|l| !l.starts_with("  (")).collect();
    insta::assert_snapshot!("yade_load_cyclic_script", kept.join("\n"));
}

/// The fabric every code's positions give ([`harness::measure::fabric`]) is the engine's own,
/// from its contact list, on the 1728-sphere packing after 200 steps of its cyclic case.
#[test]
fn the_fabric_of_positions_is_the_engines_own() {
    use engine::observe::{stress, Observer, StepView};
    struct Last {
        fabric: nalgebra::Matrix3<f64>,
        coordination: f64,
        positions: Vec<engine::Vec3>,
    }
    impl Observer for Last {
        fn observe(&mut self, v: &StepView<'_>) {
            self.fabric = stress::fabric(v);
            self.coordination = stress::coordination(v);
            let x = &v.state.position;
            self.positions = (0..x.len()).map(|k| x[v.index(k)]).collect();
        }
    }
    let case = common::shipped("cyclic/triaxial-1728-mu0.3");
    let mut scene = build::build(&case).unwrap().scene;
    scene.steps = 200;
    let mut last = Last {
        fabric: nalgebra::Matrix3::zeros(),
        coordination: 0.0,
        positions: Vec::new(),
    };
    engine::simulation::run(&scene, &mut last).unwrap();
    let f = harness::measure::fabric::of_positions(&last.positions, &scene.particles.radius, None);
    assert!(last.coordination > 3.0, "Z = {}", last.coordination);
    assert!((f.coordination() - last.coordination).abs() < 1e-12);
    let d = (f.tensor - last.fabric).abs().max();
    assert!(d < 1e-14, "{d:e}: {} against {}", f.tensor, last.fabric);
    // A packing made by isotropic compression is nearly isotropic.
    let a = harness::measure::fabric::anisotropy(&f.tensor, 2, false);
    assert!(a.abs() < 0.05, "a_F = {a}");
}
