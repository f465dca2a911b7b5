//! The bulk speed–accuracy sweep: its reference, its noise floor, and the thread count and the
//! Verlet skin as cost axes only, on a short 2D biaxial test (Luding's box compressed 50 times faster than the
//! shipped case, so that one run takes about a second).

mod common;

use harness::outcome::{BulkRun, BulkSweepReport};

/// The shipped 1000-disc biaxial box, its packing found from a temporary folder, over 0.02 s.
fn short_biaxial(dir: &std::path::Path) -> std::path::PathBuf {
    let root = common::root();
    let text = std::fs::read_to_string(root.join("cases/biaxial/2d-p100-mu0.1.toml")).unwrap();
    let packing = root.join("cases/packings/biaxial-2d-p100.json");
    let text = text
        .replace(
            "file = \"../packings/biaxial-2d-p100.json\"",
            &format!("file = {:?}", packing.display().to_string()),
        )
        .replace("duration = 1.0", "duration = 0.02");
    assert!(text.contains("duration = 0.02") && text.contains("biaxial-2d-p100.json"));
    let path = dir.join("short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run<'a>(r: &'a BulkSweepReport, axis: &str) -> Vec<&'a BulkRun> {
    r.runs.iter().filter(|x| x.axis == axis).collect()
}

#[test]
fn settings_sweep_measures_a_floor_and_threads_and_skins_change_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_biaxial(dir.path());
    let out = dir.path().join("sweep");
    assert_cmd::Command::cargo_bin("dembench")
        .unwrap()
        .args(["sweep", "settings"])
        .arg(&case)
        .args(["--divisions", "20", "--reference", "60", "--nudges", "2"])
        .args(["--threads", "2", "--skins", "1.5", "--out"])
        .arg(&out)
        .assert()
        .success();
    let json = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    let r: BulkSweepReport = serde_json::from_str(&json).unwrap();
    // The reference is the reference: every error against itself is round-off at most (the
    // curves are interpolated onto their own abscissae).
    let reference = run(&r, "reference");
    assert_eq!(reference.len(), 1);
    assert!(reference[0].errors.values().all(|e| *e < 1e-12), "{r:#?}");
    // Two nudged runs, each moving one particle by 1e-12 m, move every answer of the packing
    // (a sheared packing amplifies the nudge: it is far more than 1e-12 m over a 1 mm disc).
    assert_eq!(run(&r, "floor").len(), 2);
    let floor = &r.floors["engine"];
    assert_eq!(floor.len(), r.quantities.len(), "{floor:?}");
    assert!(floor.values().all(|f| *f > 0.0), "{floor:?}");
    assert!(floor["deviatoric_curve_rms"] > 1e-10, "{floor:?}");
    // On two threads the run is the one-thread run to the bit.
    let (one, two) = (run(&r, "case"), run(&r, "threads"));
    assert_eq!((one.len(), two.len()), (1, 1));
    assert_eq!(two[0].setting.threads, 2);
    assert_eq!(one[0].values, two[0].values);
    assert_eq!(one[0].errors, two[0].errors);
    // Over so short a run the chaos has not grown yet: the error of Δt = t_c/20 against t_c/60
    // is the integrator's, far above the floor, so only the reference is within the floor.
    let worst_floor = floor.values().fold(0.0f64, |a, b| a.max(*b));
    assert!(
        one[0].errors["initial_modulus"] > 10.0 * worst_floor,
        "{r:#?}"
    );
    assert!(!one[0].within_floor && !two[0].within_floor);
    assert_eq!(r.cheapest[0].level, 0.0);
    assert_eq!(
        r.cheapest[0].label.as_deref(),
        Some(reference[0].label.as_str())
    );
    // A larger skin changes the neighbour list, not the physics, and the sums run in a fixed
    // order whatever the list: the run is the case's to the bit.
    let skin = run(&r, "skin");
    assert_eq!((skin.len(), skin[0].setting.skin), (1, 1.5));
    assert_eq!(skin[0].values, one[0].values);
    assert_eq!(r.cheapest.len(), 3);
    for file in [
        "sweep.json",
        "index.html",
        "plots/pareto.svg",
        "plots/error-dt-engine.svg",
    ] {
        assert!(out.join(file).exists(), "{file}");
    }
    let svg = std::fs::read_to_string(out.join("plots/pareto.svg")).unwrap();
    assert!(svg.contains("engine floor") && svg.contains("CPU time [s]"));
}

#[test]
fn bad_axes_get_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_biaxial(dir.path());
    for (flag, value) in [
        ("--skins", "0"),
        ("--threads", "0"),
        ("--divisions", "0.5"),
        ("--nudges", "0"),
        ("--reference", "10"),
    ] {
        let out = assert_cmd::Command::cargo_bin("dembench")
            .unwrap()
            .args(["sweep", "settings"])
            .arg(&case)
            .args([flag, value])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(flag), "{err}");
    }
    // A collision has no macroscopic answer to sweep settings for.
    let out = assert_cmd::Command::cargo_bin("dembench")
        .unwrap()
        .args(["sweep", "settings"])
        .arg(common::root().join("cases/collision/linear-e0.5.toml"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("case.kind"), "{err}");
}
