//! `[[wall]] shape`: rectangles and cylinders. A bad shape is refused in one line naming the
//! file and the field; the peers' decks write a cylinder with its centre in their own order;
//! the codes that cannot represent a shape say why.

mod common;

use harness::backend::Code;
use std::path::Path;

const INSIDE: &str = include_str!("../../cases/wall/cylinder-inside-oblique.toml");
const EDGE: &str = include_str!("../../cases/wall/rectangle-edge.toml");

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases")
}

/// `case` with `from` replaced by `to` (which must be there).
fn with(case: &str, from: &str, to: &str) -> String {
    assert!(case.contains(from), "{from}");
    case.replacen(from, to, 1)
}

fn refused(case: &str, field: &str, says: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("case.toml");
    std::fs::write(&path, case).unwrap();
    common::refused_at(&path, field, says);
}

#[test]
fn bad_wall_shapes_are_refused_in_one_line() {
    refused(
        &with(INSIDE, "axis = [0.0, 1.0, 0.0]", "normal = [0.0, 1.0, 0.0]"),
        "wall[0].normal",
        "`normal` does not belong to shape = \"cylinder\"",
    );
    refused(
        &with(INSIDE, "radius = 5.0e-3", "radius = -5.0e-3"),
        "wall[0].radius",
        "expected a positive radius in m",
    );
    refused(
        &with(
            INSIDE,
            "radius = 5.0e-3",
            "radius = 5.0e-3\nspan = [0.01, -0.01]",
        ),
        "wall[0].span",
        "from < to",
    );
    refused(
        &with(INSIDE, "axis = [0.0, 1.0, 0.0]", "axis = [0.0, 0.0, 0.0]"),
        "wall[0].axis",
        "expected a non-zero axis direction",
    );
    refused(
        &with(
            INSIDE,
            "radius = 5.0e-3",
            "radius = 5.0e-3\ncontrol = { mode = \"strain\", displacement = 1.0e-4 }",
        ),
        "wall[0].control",
        "only a plane wall moves",
    );
    refused(
        &with(INSIDE, "kind = \"collision\"", "kind = \"motion\""),
        "wall[0].shape",
        "taken by kind = \"collision\" or \"bulk\"",
    );
    refused(
        &with(EDGE, "size = [4.0e-3, 2.0e-3]\n", ""),
        "wall[0].size",
        "missing: a rectangle needs its two side lengths",
    );
    refused(
        &with(EDGE, "edge = [1.0, 0.0, 0.0]", "edge = [0.0, 0.0, 2.0]"),
        "wall[0].edge",
        "expected an edge not along the normal",
    );
    refused(
        &with(EDGE, "size = [4.0e-3, 2.0e-3]", "size = [4.0e-3, 0.0]"),
        "wall[0].size[1]",
        "expected a positive side length",
    );
    refused(
        &with(EDGE, "shape = \"rectangle\"", "shape = \"disc\""),
        "wall[0].shape",
        "rectangle",
    );
}

/// The wall lines of the peers' decks for the shipped cylinder inside which a sphere bounces:
/// LIGGGHTS gives a ycylinder's centre as (z, x), LAMMPS's region as (x, z).
#[test]
fn the_peers_write_a_cylinder_in_their_own_order() {
    let case = harness::case::load(&root().join("wall/cylinder-inside-oblique.toml")).unwrap();
    let built = harness::case::build::build(&case).unwrap();
    let walls = |deck: String| -> Vec<String> {
        deck.lines()
            .filter(|l| l.contains("wall/gran") || l.starts_with("region          c"))
            .map(String::from)
            .collect()
    };
    let liggghts = walls(harness::backend::liggghts::deck(&case, &built.scene));
    assert_eq!(liggghts.len(), 1, "{liggghts:?}");
    assert!(
        liggghts[0].contains("primitive type 2 ycylinder 0.005 -0.002 0.003"),
        "{liggghts:?}"
    );
    let lammps = walls(harness::backend::lammps::deck(&case, &built.scene));
    assert_eq!(lammps.len(), 2, "{lammps:?}");
    assert_eq!(
        lammps[0],
        "region          c0 cylinder y 0.003 -0.002 0.005 INF INF side in units box"
    );
    assert!(
        lammps[1].starts_with("fix             w0 all wall/gran/region granular hooke"),
        "{lammps:?}"
    );
    assert!(lammps[1].ends_with(" region c0"), "{lammps:?}");
}

/// LAMMPS takes a cylinder's contact radius as ∓2R, so a Hertz law on one is not mapped; YADE
/// has no cylinder and no finite plane; LIGGGHTS and LAMMPS have no finite plane.
#[test]
fn codes_without_the_shape_say_why() {
    let why = |file: &str, code: &dyn Code| {
        let case = harness::case::load(&root().join(file)).unwrap();
        let built = harness::case::build::build(&case).unwrap();
        code.supports(&case, &built).err().unwrap_or_default()
    };
    let post = "wall/cylinder-outside-hertz.toml";
    assert!(
        why(post, &harness::backend::lammps::Lammps).contains("contact radius in LAMMPS is ∓2R")
    );
    assert_eq!(why(post, &harness::backend::liggghts::Liggghts), "");
    assert!(why(post, &harness::backend::yade::Yade).contains("facets would only approximate"));
    let plate = "wall/rectangle-edge.toml";
    for code in [
        &harness::backend::liggghts::Liggghts as &dyn Code,
        &harness::backend::lammps::Lammps,
    ] {
        assert!(
            why(plate, code).contains("is a finite rectangle"),
            "{}",
            code.name()
        );
    }
    assert!(why(plate, &harness::backend::yade::Yade).contains("a finite plane is a [[mesh]]"));
}
