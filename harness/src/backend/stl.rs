//! Meshes written back as ASCII STL for the external codes (LIGGGHTS reads ASCII only), every
//! coordinate in the shortest form that reads back to the same f64, so that each code meets the
//! engine's triangles exactly.

use engine::simulation::Scene;
use engine::wall::TriangleMesh;
use std::fmt::Write;
use std::path::Path;

/// The file of mesh k in a code's folder.
pub fn file_name(k: usize) -> String {
    format!("mesh{k}.stl")
}

/// Writes every mesh of the scene into `dir`, mesh k as [`file_name`]`(k)`.
pub fn write_files(scene: &Scene, dir: &Path) -> Result<(), String> {
    for (k, m) in scene.meshes.iter().enumerate() {
        let name = file_name(k);
        std::fs::write(dir.join(&name), ascii(m)).map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

/// The mesh at t = 0 as ASCII STL.
pub fn ascii(mesh: &TriangleMesh) -> String {
    let mut s = format!("solid {}\n", mesh.name);
    for t in 0..mesh.triangles.len() {
        let c = mesh.corners(t);
        let n = (c[1] - c[0]).cross(&(c[2] - c[0])).normalize();
        let _ = writeln!(s, "facet normal {:?} {:?} {:?}\nouter loop", n.x, n.y, n.z);
        for v in c {
            let _ = writeln!(s, "vertex {:?} {:?} {:?}", v.x, v.y, v.z);
        }
        s.push_str("endloop\nendfacet\n");
    }
    let _ = writeln!(s, "endsolid {}", mesh.name);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use engine::Vec3;

    #[test]
    fn the_file_reads_back_to_the_same_triangles() {
        let t = [[
            Vec3::new(0.1, -2.5e-3, 1.0 / 3.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 7.0e-4, 0.25),
        ]];
        let mesh = TriangleMesh::new("m", &t, 0).unwrap();
        let text = ascii(&mesh);
        let dir = std::env::temp_dir().join(format!("dembench-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.stl");
        std::fs::write(&path, &text).unwrap();
        // stl_io reads f32: the coordinates come back rounded to f32, no further.
        let back = crate::case::build::read_stl(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(back.len(), 1);
        for (a, b) in back[0].iter().zip(&t[0]) {
            for k in 0..3 {
                assert_eq!(a[k], b[k] as f32 as f64);
            }
        }
        assert!(text.contains("vertex 0.1 -0.0025 0.3333333333333333"));
    }
}
