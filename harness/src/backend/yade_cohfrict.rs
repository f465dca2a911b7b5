//! YADE's rolling and twisting moments (`CohFrictMat`, `CohFrictPhys`): the parameters that map
//! the engine's rolling and torsion springs, and what they cannot map.

use super::lammps_family as family;
use super::yade::pair_damping;
use engine::contact::NormalModel;
use engine::simulation::Scene;

/// The `CohFrictMat` of a law with rolling or torsion resistance (checked by
/// [`supports_friction`]: linear, undamped, one sphere size, and either one sphere on walls or
/// spheres without walls).
///
/// YADE's contact (`Ip2_CohFrictMat_CohFrictMat_CohFrictPhys`, measured on a sphere of radius r
/// on a box): k_n = E·r and k_s = ν·k_n for one material; rolling and twist stiffnesses
/// α·k_s·R1·R2 [N·m/rad] and limits η·min(R1, R2)·|f_n| [N·m], with R1 = R2 = r on a box too.
/// The engine's springs act at the arm a = R* (r on a wall, r/2 between equal spheres):
/// K = k·a² and limit μ·a·|f_n|, so α = k·a²/(k_s·r²) and η = μ·a/r.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CohFrict {
    pub young: f64,
    pub poisson: f64,
    pub alpha_roll: f64,
    pub alpha_twist: f64,
    pub eta_roll: f64,
    pub eta_twist: f64,
}

/// [`CohFrict`] for the scene, or `None` without rolling and torsion resistance.
pub fn cohfrict(scene: &Scene) -> Option<CohFrict> {
    let law = &scene.law;
    if law.rolling.is_none() && law.torsion.is_none() {
        return None;
    }
    let NormalModel::Linear(normal) = law.normal else {
        return None;
    };
    let r = scene.particles.radius.first().copied()?;
    let arm = if scene.walls.is_empty() { 0.5 * r } else { r };
    let k_s = law.sliding().map_or(0.0, |t| t.stiffness);
    let alpha = |p: Option<engine::contact::friction::CoulombParams>| {
        p.map_or(0.0, |p| p.stiffness * arm * arm / (k_s * r * r))
    };
    let eta = |p: Option<engine::contact::friction::CoulombParams>| {
        p.map_or(-1.0, |p| p.mu_static * arm / r)
    };
    Some(CohFrict {
        young: normal.stiffness / r,
        poisson: k_s / normal.stiffness,
        alpha_roll: alpha(law.rolling),
        alpha_twist: alpha(law.torsion),
        eta_roll: eta(law.rolling),
        eta_twist: eta(law.torsion),
    })
}

/// Why YADE's CohFrict moments cannot represent a law, if they cannot.
pub(super) fn cohfrict_maps(scene: &Scene) -> Result<(), String> {
    let law = &scene.law;
    let NormalModel::Linear(normal) = law.normal else {
        return Err(
            "YADE's rolling and twisting moments (CohFrictPhys) are mapped with the \
                    linear law only"
                .into(),
        );
    };
    if pair_damping(scene, normal.stiffness, normal.damping_kind()) != 0.0 {
        return Err(
            "YADE's CohFrictPhys, the law with rolling and twisting moments, has no \
                    normal dashpot"
                .into(),
        );
    }
    for p in [law.rolling, law.torsion].into_iter().flatten() {
        if p.damping != 0.0 {
            return Err("YADE's CohFrictPhys moments have no dashpot".into());
        }
        if p.mu_static != p.mu_dynamic() {
            return Err("the code has one rolling and one twisting coefficient; μ_s ≠ μ_d".into());
        }
    }
    if law.sliding().is_none() {
        return Err(
            "YADE's moment stiffnesses are multiples of the shear stiffness; the case \
                    has no sliding friction"
                .into(),
        );
    }
    family::one_radius_per_type(scene)?;
    let materials: std::collections::BTreeSet<_> = scene.particles.material.iter().collect();
    if materials.len() > 1 {
        return Err("YADE's moment parameters are mapped for one particle material".into());
    }
    if !scene.walls.is_empty() && scene.particles.len() > 1 {
        return Err(
            "YADE's moment parameters scale with R1·R2, not with R*: one material \
                    cannot serve sphere–sphere and sphere–wall contacts at once"
                .into(),
        );
    }
    Ok(())
}
