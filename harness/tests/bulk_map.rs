//! The bulk stability map (`dembench sweep map`) on a small bidisperse 2D gas: Δt follows the
//! stiffest pair of each value's scene, Verlet's limit shows as unstable, and bad input gets one
//! line.

use harness::outcome::{BulkMapReport, StabilityClass};

/// 80 discs cooling at ν = 0.1 over 0.02 s: a few collisions each.
const GAS: &str = r#"
[case]
name = "test/map-gas-2d"
description = "a small 2D gas for the stability map"
kind = "cooling"

[time]
dt = 1.0e-6
duration = 0.02

[scene]
dimension = 2

[scene.periodic]
x = [0.0, 0.0251]
z = [0.0, 0.0251]

[[material]]
name = "glass"
density = 2000.0

[contact.normal]
model = "linear"
stiffness = 5.0e6
restitution = 0.9
limit_force = true

[gas]
material = "glass"
radius = 5.0e-4
count = 80
temperature = 1.0
seed = 7

[output]
every = 200
"#;

fn dembench() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("dembench").unwrap()
}

#[test]
fn a_size_ratio_map_follows_the_smallest_pair_and_finds_verlets_limit() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("gas.toml");
    std::fs::write(&case, GAS).unwrap();
    let out = dir.path().join("map");
    dembench()
        .args(["sweep", "map"])
        .arg(&case)
        .args(["--parameter", "size_ratio", "--values", "1,3"])
        .args(["--dt-omega", "0.2,1,2.5", "--codes", "engine", "--out"])
        .arg(&out)
        .assert()
        .success();
    let json = std::fs::read_to_string(out.join("map.json")).unwrap();
    let r: BulkMapReport = serde_json::from_str(&json).unwrap();
    let run = |value: f64, d: f64| {
        r.runs
            .iter()
            .find(|x| x.value == value && x.dt_omega == d && x.nudged.is_none())
            .unwrap()
    };
    // Discs of unit thickness: m ∝ r², so the two small discs of ratio 3 have m* 9 times
    // smaller, ω_max 3 times larger, and every Δt of the map a third.
    for d in [0.2, 1.0, 2.5] {
        let q = run(3.0, d).dt / run(1.0, d).dt;
        assert!((q - 1.0 / 3.0).abs() < 1e-12, "Δt ratio {q} at Δt·ω = {d}");
    }
    for value in [1.0, 3.0] {
        // The reference is stable and its own errors are zero.
        let reference = run(value, 0.2);
        assert_eq!(reference.class, StabilityClass::Stable, "{reference:?}");
        assert!(
            reference.errors.values().all(|e| *e < 1e-12),
            "{reference:?}"
        );
        let overlap = reference.largest_overlap.unwrap();
        assert!(overlap > 0.0 && overlap < 0.2, "{overlap}");
        // Past Δt·ω = 2 velocity Verlet amplifies every contact's oscillation.
        assert_eq!(run(value, 2.5).class, StabilityClass::Unstable);
        let b = r
            .boundaries
            .iter()
            .find(|b| b.value == value && b.code == "engine")
            .unwrap();
        assert_eq!(b.unstable_from, Some(2.5), "{b:?}");
        assert!(b.stable_up_to.is_some_and(|s| s >= 0.2), "{b:?}");
        // The floor: the nudged run moved the answer.
        assert!(b.floor.values().any(|f| *f > 0.0), "{b:?}");
    }
    assert!(out.join("plots/stability-map.svg").exists());
    assert!(out.join("index.html").exists());
}

#[test]
fn a_bidisperse_gas_has_every_second_particle_small_and_of_its_own_material() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("gas.toml");
    std::fs::write(&path, GAS).unwrap();
    let base = harness::case::load(&path).unwrap();
    let c =
        harness::study::stability::vary(&base, harness::case::schema::Parameter::SizeRatio, 4.0)
            .unwrap();
    let built = harness::case::build::build(&c).unwrap();
    let p = &built.scene.particles;
    for n in 0..p.len() {
        let (r, m) = match n % 2 {
            0 => (5.0e-4, p.material[0]),
            _ => (1.25e-4, p.material[1]),
        };
        assert_eq!((p.radius[n], p.material[n]), (r, m), "particle {n}");
    }
    assert_ne!(p.material[0], p.material[1]);
    // Ratio 1 is the equal gas, bit for bit.
    let one =
        harness::study::stability::vary(&base, harness::case::schema::Parameter::SizeRatio, 1.0)
            .unwrap();
    let equal = harness::case::build::build(&base).unwrap().scene.particles;
    let same = harness::case::build::build(&one).unwrap().scene.particles;
    assert_eq!(equal.radius, same.radius);
    assert_eq!(equal.position, same.position);
    // A ratio below 1 is refused in one line naming the field.
    let bad = GAS.replace("seed = 7", "seed = 7\nsize_ratio = 0.5");
    std::fs::write(&path, bad).unwrap();
    let e = harness::case::build::build(&harness::case::load(&path).unwrap())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("gas.size_ratio") && !e.contains('\n'), "{e}");
}

#[test]
fn a_map_refuses_bad_input_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("gas.toml");
    std::fs::write(&case, GAS).unwrap();
    let collision = harness::case::load::discover(&common_root().join("cases/collision"))
        .unwrap()
        .remove(0);
    let cases: [(&std::path::Path, &[&str], &str); 4] = [
        (
            &case,
            &["--parameter", "dt_omega", "--values", "1"],
            "--parameter",
        ),
        (
            &case,
            &["--parameter", "speed", "--values", "1", "--dt-omega", "0,1"],
            "--dt-omega",
        ),
        (
            &case,
            &["--parameter", "speed", "--values", "1", "--nudges", "0"],
            "--nudges",
        ),
        (
            &collision,
            &["--parameter", "speed", "--values", "1"],
            "case.kind",
        ),
    ];
    for (path, args, field) in cases {
        let out = dembench()
            .args(["sweep", "map"])
            .arg(path)
            .args(args)
            .args(["--codes", "engine", "--out"])
            .arg(dir.path().join("never"))
            .assert()
            .code(2)
            .get_output()
            .stderr
            .clone();
        let e = String::from_utf8(out).unwrap();
        assert!(
            e.contains(field) && e.trim().lines().count() == 1,
            "{args:?}: {e}"
        );
    }
}

fn common_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}
