//! The LAMMPS-style data file that LIGGGHTS (`atom_style granular`) and LAMMPS
//! (`atom_style sphere`) both read: `id type diameter density x y z`, then velocities
//! `id vx vy vz ωx ωy ωz`. Numbers are written with round-trip precision.
//!
//! Atom types are the case's materials (type k + 1 for material k); the walls get the types
//! after them, so that their contact parameters can be set per type pair.

use engine::simulation::Scene;
use std::fmt::Write;

/// The simulation box: the particles' extent, the wall points (a cylinder's axis point ± its
/// radius along x, y and z), the meshes (where they start and end), and a margin of ten radii;
/// the
/// periodic box itself along its periodic axes.
pub fn bounding_box(scene: &Scene, margin_radii: f64) -> [(f64, f64); 3] {
    let s = &scene.particles;
    let r_max = s.radius.iter().copied().fold(0.0, f64::max);
    let mut b = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    for x in s
        .position
        .iter()
        .chain(scene.walls.iter().map(|w| &w.point))
        .copied()
        .chain(cylinder_reach(scene))
        .chain(mesh_reach(scene))
    {
        for k in 0..3 {
            b[k].0 = b[k].0.min(x[k]);
            b[k].1 = b[k].1.max(x[k]);
        }
    }
    let m = margin_radii * r_max;
    let mut b = b.map(|(lo, hi)| (lo - m, hi + m));
    if let Some(p) = &scene.periodic {
        for k in (0..3).filter(|&k| p.periodic[k]) {
            b[k] = (p.lo[k], p.hi[k]);
        }
    }
    b
}

/// Each cylinder's axis point moved by ± its radius along x, y and z.
fn cylinder_reach(scene: &Scene) -> impl Iterator<Item = engine::Vec3> + '_ {
    let cylinders = scene.walls.iter().filter_map(|w| match w.shape {
        engine::wall::WallShape::Cylinder { radius, .. } => Some((w.point, radius)),
        _ => None,
    });
    cylinders.flat_map(|(point, r)| {
        (0..6).map(move |k| {
            let mut p = point;
            p[k / 2] += if k % 2 == 0 { r } else { -r };
            p
        })
    })
}

/// The corners of every mesh's box at the start and at the end of the run.
fn mesh_reach(scene: &Scene) -> impl Iterator<Item = engine::Vec3> + '_ {
    let end = scene.steps as f64 * scene.dt;
    scene.meshes.iter().flat_map(move |m| {
        let (lo, hi) = m.bounds();
        let d = m.displacement(end);
        [lo, hi, lo + d, hi + d]
    })
}

/// The deck's `boundary` line: `p` along the periodic axes, `f` along the others.
pub fn boundary_line(scene: &Scene) -> String {
    let flag = |k: usize| match &scene.periodic {
        Some(p) if p.periodic[k] => "p",
        _ => "f",
    };
    format!("boundary        {} {} {}\n", flag(0), flag(1), flag(2))
}

/// The number of atom types: one per material and one per wall.
pub fn atom_types(scene: &Scene) -> usize {
    scene.elastic.len()
}

/// Writes the data file text.
pub fn write(scene: &Scene) -> String {
    write_with_margin(scene, 10.0)
}

/// Writes the data file text with a box margin of this many largest radii.
pub fn write_with_margin(scene: &Scene, margin_radii: f64) -> String {
    let s = &scene.particles;
    let b = bounding_box(scene, margin_radii);
    let mut out = String::from(
        "dembench data file (LIGGGHTS atom_style granular, LAMMPS atom_style sphere)\n\n",
    );
    let _ = writeln!(out, "{} atoms", s.len());
    let _ = writeln!(out, "{} atom types\n", atom_types(scene));
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(out, "{:?} {:?} {axis}lo {axis}hi", b[k].0, b[k].1);
    }
    out.push_str("\nAtoms\n\n");
    for i in 0..s.len() {
        let density = s.mass[i] / (4.0 / 3.0 * std::f64::consts::PI * s.radius[i].powi(3));
        let x = s.position[i];
        let _ = writeln!(
            out,
            "{} {} {:?} {:?} {:?} {:?} {:?}",
            i + 1,
            s.material[i] + 1,
            2.0 * s.radius[i],
            density,
            x.x,
            x.y,
            x.z
        );
    }
    out.push_str("\nVelocities\n\n");
    for i in 0..s.len() {
        let (v, w) = (s.velocity[i], s.angular_velocity[i]);
        let _ = writeln!(
            out,
            "{} {:?} {:?} {:?} {:?} {:?} {:?}",
            i + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        );
    }
    out
}
