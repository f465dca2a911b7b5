//! `[[mesh]]` walls from STL files: bad files are refused in one line naming the file and the
//! field, and a good one builds the triangles it holds.

mod common;

use assert_cmd::Command;
use std::path::Path;

const CASE: &str = include_str!("../../cases/mesh/sliding-to-rolling-seams.toml");

/// `dembench check` on the seams case with its mesh file replaced by `stl` (`None`: no file);
/// returns the exit code and stderr.
fn check_with(stl: Option<&[u8]>, case: &str) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    if let Some(bytes) = stl {
        std::fs::write(dir.path().join("floor-seams.stl"), bytes).unwrap();
    }
    let path = dir.path().join("case.toml");
    std::fs::write(&path, case).unwrap();
    common::check(&path)
}

fn refused(stl: Option<&[u8]>, case: &str, field: &str, says: &str) {
    let (code, e) = check_with(stl, case);
    assert_eq!(code, Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
    assert!(e.contains("case.toml"), "names the case file: {e}");
    assert!(e.contains(&format!("field `{field}`")), "{field}: {e}");
    assert!(e.contains(says), "{says}: {e}");
}

fn ascii(triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut s = String::from("solid t\n");
    for t in triangles {
        s.push_str("facet normal 0 0 1\nouter loop\n");
        for v in t {
            s.push_str(&format!("vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        s.push_str("endloop\nendfacet\n");
    }
    s.push_str("endsolid t\n");
    s.into_bytes()
}

#[test]
fn a_missing_unreadable_or_degenerate_stl_is_refused_in_one_line() {
    refused(
        None,
        CASE,
        "mesh[0].file",
        "floor-seams.stl`: cannot read it",
    );
    refused(
        Some(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2\n"),
        CASE,
        "mesh[0].file",
        "expected an ASCII or binary STL file",
    );
    let good = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 10.0, 0.0]];
    let line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    refused(
        Some(&ascii(&[good, line])),
        CASE,
        "mesh[0].file",
        "triangle 1 is degenerate",
    );
    refused(
        Some(&ascii(&[good])),
        &CASE.replacen("scale = 1.0e-3", "scale = -1.0", 1),
        "mesh[0].scale",
        "expected a positive",
    );
    refused(
        Some(&ascii(&[good])),
        &CASE.replacen("kind = \"motion\"", "kind = \"collision\"", 1),
        "mesh",
        "meshes run in motion and bulk cases",
    );
}

#[test]
fn the_shipped_mesh_cases_check() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases/mesh");
    for name in [
        "sliding-to-rolling-seams.toml",
        "sliding-to-rolling-one-triangle.toml",
    ] {
        let out = Command::cargo_bin("dembench")
            .unwrap()
            .arg("check")
            .arg(root.join(name))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // The seams floor holds its 32 × 16 squares of two triangles, welded into one surface.
    let t = harness::case::build::read_stl(&root.join("floor-seams.stl")).unwrap();
    assert_eq!(t.len(), 1024);
    let mesh = engine::wall::TriangleMesh::new("floor", &t, 0).unwrap();
    assert_eq!(mesh.vertices.len(), 33 * 17);
}

/// The LIGGGHTS deck (with the mesh moving, to show `move/mesh`), the YADE script and the STL
/// file written for the one-triangle case.
#[test]
fn decks_of_a_mesh_case() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases/mesh");
    let case = harness::case::load(&root.join("sliding-to-rolling-one-triangle.toml")).unwrap();
    let built = harness::case::build::build(&case).unwrap();
    let mut scene = built.scene.clone();
    scene.meshes[0].velocity = engine::Vec3::new(0.0, 0.0, -0.01);
    insta::assert_snapshot!(
        "liggghts_mesh_deck",
        harness::backend::liggghts::deck(&case, &scene)
    );
    insta::assert_snapshot!(
        "yade_facet_script",
        harness::backend::yade::script(&case, &scene)
    );
    insta::assert_snapshot!(
        "one_triangle_stl",
        harness::backend::stl::ascii(&built.scene.meshes[0])
    );
}
