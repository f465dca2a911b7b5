//! Mesh walls in YADE: each mesh's triangles as facets (`ymport.stl` of the ASCII STL that
//! `prepare` writes, the same triangles as the engine's), fixed, or moving at the mesh's velocity
//! (NewtonIntegrator moves a non-dynamic body with its velocity). Spheres meet them through
//! `Ig2_Facet_Sphere_ScGeom` with the law of the sphere–sphere contacts.

use crate::case::CaseKind;
use engine::contact::normal::LinearDamping;
use engine::simulation::Scene;
use std::fmt::Write;

/// Why a mesh whose triangles meet is not compared in YADE: each facet pushes on a sphere that
/// touches it, its edges and corners included, so a sphere on a seam or a shared corner is
/// pushed once per facet. Measured on `cases/mesh/sliding-to-rolling-seams.toml`, a sphere at
/// rest on the seam x = 0: YADE's normal force is 3.0819e-5 N, three times the weight
/// (1.0273e-5 N) that the engine and LIGGGHTS carry, and the sphere bounces (v_z up to 8.6e-6
/// m/s against the engine's 1e-13).
pub const FACETS_MEET: &str = "YADE's facets each push on a sphere that touches them (edges \
     and corners included), so a sphere on a seam of this mesh is pushed once per facet (measured: \
     3 × its weight on a seam); a mesh is compared in YADE only where no two triangles meet";

/// The sphere–facet damping γ of a calibrated dashpot (m* = m) where it is not the pair value
/// that [`super::yade::pair_damping`] gives every material: in a scene of meshes (no plane
/// walls) and several spheres, whose pairs have m* = m/2. The facets' material then carries the
/// `cn` whose series with the spheres' gives this γ.
pub fn facet_damping(scene: &Scene, stiffness: f64, damping: LinearDamping) -> Option<f64> {
    let s = &scene.particles;
    match damping {
        LinearDamping::Calibrated(c)
            if !scene.meshes.is_empty() && scene.walls.is_empty() && s.len() >= 2 =>
        {
            Some(c * (s.mass[0] * stiffness).sqrt())
        }
        _ => None,
    }
}

/// Whether YADE's facets represent the scene's meshes: when no two triangles of a mesh meet,
/// and without rolling and twisting moments (`Ig2_Facet_Sphere_ScGeom` makes no ScGeom6D).
///
/// A silo's mesh is the exception. Its seams push twice only on a sphere whose centre lies
/// within √(2rδ) of a seam (the second facet's edge is then within reach): at the fill's
/// overlaps, δ/r ≈ 1e-4, a band of 0.014 r either side of each seam. The flowing fill's
/// discharge rate is compared against the spread of the engine's own nudged reruns, which
/// measures whether that band matters.
pub fn maps(kind: CaseKind, scene: &Scene) -> Result<(), String> {
    if !matches!(kind, CaseKind::Silo | CaseKind::Pile)
        && scene.meshes.iter().any(|m| m.shared_vertices() > 0)
    {
        return Err(FACETS_MEET.into());
    }
    if super::yade_cohfrict::cohfrict(scene).is_some() {
        return Err(
            "YADE's facets meet spheres without rolling and twisting moments here \
                    (Ig2_Facet_Sphere_ScGeom, no ScGeom6D)"
                .into(),
        );
    }
    Ok(())
}

/// The lines that add every mesh's facets to `O.bodies`.
pub fn bodies(scene: &Scene) -> String {
    let mut py = String::new();
    if scene.meshes.is_empty() {
        return py;
    }
    // The facets' ids by mesh, `facets[k]`: a moving mesh's force is their sum.
    py.push_str("from yade import ymport\nfacets = []\n");
    for (k, m) in scene.meshes.iter().enumerate() {
        let v = m.velocity;
        let _ = writeln!(
            py,
            "facets.append([])\nfor f in ymport.stl('{}', material=m{}):\n    f.groupMask = 3\n    f.state.vel = Vector3({:?}, {:?}, {:?})\n    facets[-1].append(O.bodies.append(f))",
            super::stl::file_name(k),
            m.partner,
            v.x,
            v.y,
            v.z
        );
    }
    py
}

/// The bound and geometry functors the facets add, and the collider's option that keeps
/// facets from pairing with facets, each with its leading ", ".
///
/// The facets' `groupMask` is 3 and the spheres' 1: a pair interacts when its masks share a
/// bit, and `avoidSelfInteractionMask = 2` drops a pair whose masks both hold bit 2, which only
/// two facets do. Without it the collider keeps every two facets whose boxes touch as a pair
/// with no functor that the interaction loop visits each step: 33 908 of the silo's 105 601
/// (`silo/box-d6`, 200 steps), and 26 % of its loop's time.
pub fn functors(scene: &Scene) -> (&'static str, &'static str, &'static str) {
    if scene.meshes.is_empty() {
        ("", "", "")
    } else {
        (
            ", Bo1_Facet_Aabb()",
            ", Ig2_Facet_Sphere_ScGeom()",
            ", avoidSelfInteractionMask=2",
        )
    }
}
