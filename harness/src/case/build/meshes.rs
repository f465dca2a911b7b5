//! The mesh walls of a case: STL files read (with the `stl_io` crate, ASCII or binary), scaled,
//! shifted and checked.

use super::{finite3, non_negative, positive, Materials};
use crate::case::load::{Case, CaseError};
use engine::dimension::Dimension;
use engine::material::Elastic;
use engine::wall::TriangleMesh;
use engine::Vec3;
use std::path::{Path, PathBuf};

/// The triangles of an STL file, corner by corner, in the file's units.
pub fn read_stl(path: &Path) -> Result<Vec<[Vec3; 3]>, String> {
    let mut file = std::fs::File::open(path).map_err(|e| format!("cannot read it: {e}"))?;
    let reader = stl_io::create_stl_reader(&mut file)
        .map_err(|e| format!("expected an ASCII or binary STL file: {e}"))?;
    let mut triangles = Vec::new();
    for (k, t) in reader.enumerate() {
        let t =
            t.map_err(|e| format!("expected an ASCII or binary STL file: triangle {k}: {e}"))?;
        triangles.push(
            t.vertices
                .map(|v| Vec3::new(v[0] as f64, v[1] as f64, v[2] as f64)),
        );
    }
    Ok(triangles)
}

/// The unit normal of a triangle, turned towards the point `x`: a flat mesh floor's normal as
/// seen from the sphere on it.
pub fn facing_normal(corners: &[Vec3; 3], x: &Vec3) -> Vec3 {
    let [a, b, c] = corners;
    let n = (b - a).cross(&(c - a)).normalize();
    if (x - a).dot(&n) < 0.0 {
        -n
    } else {
        n
    }
}

/// Where a mesh's file is: relative to the case file.
pub fn mesh_path(case: &Case, file: &str) -> PathBuf {
    case.path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(file)
}

/// The meshes, their E* partners appended to `elastic` after the walls'.
pub(super) fn build(
    case: &Case,
    materials: &Materials<'_>,
    elastic: &mut Vec<Option<Elastic>>,
    dimension: Dimension,
    reduced_radius_factor: f64,
    bed: &engine::state::ParticleState,
) -> Result<Vec<TriangleMesh>, CaseError> {
    let f = &case.file;
    let mut meshes = Vec::new();
    for (k, m) in f.meshes.iter().enumerate() {
        let field = |name: &str| format!("mesh[{k}].{name}");
        let err = |name: &str, message: String| CaseError::new(&case.path, field(name), message);
        if dimension == Dimension::Two {
            return Err(err(
                "file",
                "expected a 3D scene: meshes act on spheres, not discs".into(),
            ));
        }
        let scale = m.scale.unwrap_or(1.0);
        positive(case, &field("scale"), scale, "metres per unit of the file")?;
        let shift = match &m.translate {
            Some(t) => finite3(case, &field("translate"), t)?,
            None => Vec3::zeros(),
        };
        let path = mesh_path(case, &m.file);
        let shown = path.display();
        let triangles: Vec<[Vec3; 3]> = read_stl(&path)
            .map_err(|e| err("file", format!("`{shown}`: {e}")))?
            .into_iter()
            .map(|t| t.map(|c| c * scale + shift))
            .collect();
        let partner = elastic.len();
        let mut mesh = TriangleMesh::new(&m.name, &triangles, partner)
            .map_err(|e| err("file", format!("`{shown}`: {e}")))?;
        if let Some(v) = &m.velocity {
            mesh.velocity = finite3(case, &field("velocity"), v)?;
        }
        mesh.frictionless = m.frictionless;
        mesh.reduced_radius_factor = reduced_radius_factor;
        elastic.push(match &m.material {
            None => Some(Elastic::RIGID),
            Some(name) => elastic[materials.lookup(field("material"), name)?],
        });
        meshes.push(mesh);
    }
    let pile_box = f.pile.as_ref().map(crate::case::pile::box_spec);
    if let Some(spec) = f.silo.as_ref().or(pile_box.as_ref()) {
        // A pile's box is a closed silo: its faults are named in [pile].
        let table = if f.silo.is_some() { "silo" } else { "pile" };
        let err = |name: &str, message: String| {
            CaseError::new(&case.path, format!("{table}.{name}"), message)
        };
        if dimension == Dimension::Two {
            return Err(err(
                "width",
                "expected a 3D scene: the silo is a mesh".into(),
            ));
        }
        positive(
            case,
            &format!("{table}.width"),
            spec.width,
            "the box's inner side [m]",
        )?;
        positive(
            case,
            &format!("{table}.height"),
            spec.height,
            "the side walls' height [m]",
        )?;
        if !(spec.orifice >= 0.0 && spec.orifice < spec.width) {
            return Err(err(
                "orifice",
                format!(
                    "expected a diameter in [0, width = {:?}) m (0 closes the floor), got {:?}",
                    spec.width, spec.orifice
                ),
            ));
        }
        if spec.segments < 8 || !spec.segments.is_multiple_of(8) {
            return Err(err(
                "segments",
                format!(
                    "expected a multiple of 8, at least 8, got {}",
                    spec.segments
                ),
            ));
        }
        if !(0.0..1.0).contains(&spec.steady_from) {
            return Err(err(
                "steady_from",
                format!(
                    "expected a fraction of the run in [0, 1), got {:?}",
                    spec.steady_from
                ),
            ));
        }
        non_negative(case, "silo.catch", spec.catch, "depth of the bin [m]")?;
        let bin = crate::case::silo::bin_triangles(spec);
        let main = if f.silo.is_some() { "silo" } else { "box" };
        for (name, triangles) in [(main, crate::case::silo::triangles(spec)), ("bin", bin)] {
            if triangles.is_empty() {
                continue;
            }
            let partner = elastic.len();
            let mut mesh = TriangleMesh::new(name, &triangles, partner)
                .map_err(|e| err("width", e.to_string()))?;
            mesh.frictionless = spec.frictionless;
            mesh.reduced_radius_factor = reduced_radius_factor;
            elastic.push(match &spec.material {
                None => Some(Elastic::RIGID),
                Some(name) => elastic[materials.lookup(format!("{table}.material"), name)?],
            });
            meshes.push(mesh);
        }
    }
    if let Some(spec) = &f.pile {
        let material = match &spec.material {
            None => Some(Elastic::RIGID),
            Some(name) => elastic[materials.lookup("pile.material".into(), name)?],
        };
        let mut mesh = super::pile::mesh(case, spec, bed, elastic.len())?;
        mesh.reduced_radius_factor = reduced_radius_factor;
        elastic.push(material);
        meshes.push(mesh);
    }
    Ok(meshes)
}
