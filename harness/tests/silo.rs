//! `[silo]` cases: bad geometry is refused in one line naming the file and the field, the shipped
//! case builds its two meshes, and its LIGGGHTS deck and YADE script are pinned.

mod common;

use assert_cmd::Command;
use std::path::Path;

const CASE: &str = include_str!("../../cases/silo/box-d6.toml");

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases")
}

/// `case` as the text of a case file in a copy of the cases' layout (the packing beside it).
fn layout(case: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    common::layout(case, "silo", "silo-box16-fill.json")
}

/// The shipped case with `case` as its text, refused by `dembench check` in one line.
fn refused(case: &str, field: &str, says: &str) {
    let (_dir, path) = layout(case);
    common::refused_at(&path, field, says);
}

#[test]
fn bad_silo_geometry_is_refused_in_one_line() {
    let with = |from: &str, to: &str| {
        assert!(CASE.contains(from), "{from}");
        CASE.replacen(from, to, 1)
    };
    refused(
        &with("orifice = 0.006", "orifice = 0.001"),
        "silo.orifice",
        "no wider than the largest particle",
    );
    refused(
        &with("orifice = 0.006", "orifice = 0.016"),
        "silo.orifice",
        "expected a diameter in [0, width",
    );
    refused(
        &with("orifice = 0.006", "orifice = 0.006\nsegments = 12"),
        "silo.segments",
        "expected a multiple of 8",
    );
    refused(
        &with("steady_from = 0.25", "steady_from = 1.0"),
        "silo.steady_from",
        "expected a fraction of the run",
    );
    refused(
        &with("catch = 0.03", "catch = -0.01"),
        "silo.catch",
        "depth of the bin",
    );
    // Without the silo's checks, which a bulk case would refuse first.
    let geometry = CASE.split("\n# Beverloo's law").next().unwrap();
    refused(
        &geometry.replacen("kind = \"silo\"", "kind = \"bulk\"", 1),
        "silo",
        "only a silo case takes [silo]",
    );
}

/// The shipped case checks, and builds the silo (floor and walls) and the bin as two meshes
/// whose floor leaves the orifice's area open.
#[test]
fn the_shipped_silo_case_builds() {
    let path = root().join("silo/box-d6.toml");
    let out = Command::cargo_bin("dembench")
        .unwrap()
        .arg("check")
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let case = harness::case::load(&path).unwrap();
    let built = harness::case::build::build(&case).unwrap();
    let names: Vec<&str> = built.scene.meshes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["silo", "bin"]);
    assert_eq!(built.scene.particles.radius.len(), 5880);
    // Every sphere starts above the floor, inside the box.
    let x = &built.scene.particles.position;
    assert!(x.iter().all(|p| p.z > 0.0 && p.x > 0.0 && p.x < 0.016));
}

/// The engine's particle frames are in the scene's order (ids from 1) though it sorts its 5880
/// spheres in space: the first frame is the packing, row by row.
#[test]
fn the_engine_frames_follow_the_scene_order() {
    let short = CASE
        .replacen("duration = 0.25", "duration = 2.0e-4", 1)
        .replacen("every = 250", "every = 10", 1);
    let (dir, path) = layout(&short);
    let out_dir = dir.path().join("run");
    let out = Command::cargo_bin("dembench")
        .unwrap()
        .args([
            "run",
            path.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    // 40 steps discharge nothing: the rate's check fails (exit 1), the run itself does not.
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = harness::particles::read(&out_dir.join("engine/particles.csv")).unwrap();
    let built = harness::case::build::build(&harness::case::load(&path).unwrap()).unwrap();
    let start = &built.scene.particles.position;
    let first: Vec<_> = rows.iter().filter(|r| r.step == 0).collect();
    assert_eq!(first.len(), start.len());
    for (k, r) in first.iter().enumerate() {
        assert_eq!(r.id, k as u64 + 1);
        assert_eq!(
            r.x,
            [start[k].x, start[k].y, start[k].z],
            "particle {}",
            r.id
        );
    }
    // Five frames: steps 0, 10, 20, 30 and 40.
    assert_eq!(rows.len(), 5 * start.len());
}

/// The LIGGGHTS deck and the YADE script of the shipped case (its 5880 sphere rows counted, not
/// listed).
#[test]
fn decks_of_a_silo_case() {
    let case = harness::case::load(&root().join("silo/box-d6.toml")).unwrap();
    let built = harness::case::build::build(&case).unwrap();
    insta::assert_snapshot!(
        "liggghts_silo_deck",
        harness::backend::liggghts::deck(&case, &built.scene)
    );
    let script = harness::backend::yade::script(&case, &built.scene);
    let spheres = script.lines().filter(|l| l.starts_with("  (")).count();
    assert_eq!(spheres, 5880);
    let rest: Vec<&str> = script.lines().filter(|l| !l.starts_with("  (")).collect();
    insta::assert_snapshot!("yade_silo_script", rest.join("\n"));
}
