//! `[pile]` cases: bad geometry is refused in one line naming the file and the field, the
//! shipped case builds its box and its moving pile, and its LIGGGHTS deck and YADE script are
//! pinned.

mod common;

use std::path::Path;

const CASE: &str = include_str!("../../cases/pile/cone-d4.toml");

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases")
}

/// The shipped case with `case` as its text, refused by `dembench check` in one line.
fn refused(case: &str, field: &str, says: &str) {
    let (_dir, path) = common::layout(case, "pile", "pile-box16-fill.json");
    common::refused_at(&path, field, says);
}

#[test]
fn bad_pile_geometry_is_refused_in_one_line() {
    let with = |from: &str, to: &str| {
        assert!(CASE.contains(from), "{from}");
        CASE.replacen(from, to, 1)
    };
    refused(
        &with("diameter = 0.004", "diameter = 0.016"),
        "pile.diameter",
        "expected a pile narrower than the box",
    );
    refused(
        &with("speed = 0.1", "speed = 0.3"),
        "pile.speed",
        "above the floor",
    );
    refused(
        &with("start = 5.0e-4", "start = 0.0"),
        "pile.start",
        "the tip would start inside the bed",
    );
    refused(
        &with("length = 0.012", "length = 0.005"),
        "pile.length",
        "would sink into the bed",
    );
    refused(
        &with("tip_angle = 60.0", "tip_angle = 180.0"),
        "pile.tip_angle",
        "apex angle in (0, 180)",
    );
    refused(
        &with("segments = 24", "segments = 6"),
        "pile.segments",
        "at least 8",
    );
    refused(
        &with("fit_from = 0.004", "fit_from = 0.02"),
        "pile.fit_from",
        "expected a depth in [0,",
    );
    // Without the pile's checks, which a bulk case would refuse first.
    let geometry = CASE.split("\n# The force on a pile").next().unwrap();
    refused(
        &geometry.replacen("kind = \"pile\"", "kind = \"bulk\"", 1),
        "pile",
        "only a pile case takes [pile]",
    );
}

/// The shipped case builds the box and the pile, the pile above the bed and moving down at its
/// speed.
#[test]
fn the_shipped_pile_case_builds() {
    let case = harness::case::load(&root().join("pile/cone-d4.toml")).unwrap();
    let built = harness::case::build::build(&case).unwrap();
    let names: Vec<&str> = built.scene.meshes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["box", "pile"]);
    let pile = &built.scene.meshes[1];
    assert_eq!(pile.velocity, engine::Vec3::new(0.0, 0.0, -0.1));
    assert_eq!(built.scene.particles.radius.len(), 5880);
    let x = &built.scene.particles.position;
    let r = &built.scene.particles.radius;
    let top = (0..x.len()).map(|k| x[k].z + r[k]).fold(0.0, f64::max);
    let surface =
        harness::case::pile::surface(&harness::case::pile::rows(&built.scene.particles), 0.016);
    // The surface lies below the highest sphere, within the top layer.
    assert!(surface < top && surface > top - 3e-3, "{surface} {top}");
}

/// The LIGGGHTS deck and the YADE script of the shipped case (its 5880 sphere rows counted, not
/// listed).
#[test]
fn decks_of_a_pile_case() {
    let case = harness::case::load(&root().join("pile/cone-d4.toml")).unwrap();
    let built = harness::case::build::build(&case).unwrap();
    insta::assert_snapshot!(
        "liggghts_pile_deck",
        harness::backend::liggghts::deck(&case, &built.scene)
    );
    let script = harness::backend::yade::script(&case, &built.scene);
    let spheres = script.lines().filter(|l| l.starts_with("  (")).count();
    assert_eq!(spheres, 5880);
    let rest: Vec<&str> = script.lines().filter(|l| !l.starts_with("  (")).collect();
    insta::assert_snapshot!("yade_pile_script", rest.join("\n"));
}
