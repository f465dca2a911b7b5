//! LIGGGHTS 3.8.0's documented `model hooke/hysteresis` as a code of its own,
//! `liggghts-hysteresis`: the same binary as [`super::liggghts`], which carries Luding's law
//! through the undocumented `model luding` instead. It runs Luding's law only, so that every
//! verify shows how far the documented model is from the engine (contact-mappings.md §1.1–1.6,
//! read from normal_model_hooke_hysteresis.h).
//!
//! - k1 is not an input: the model computes the "Hooke from Hertz" stiffness of each contact,
//!   k1 = (16/15)·√R*·Y*·(15·m*·V²/(16·√R*·Y*))^(1/5), from Y and ν per type and a
//!   `characteristicVelocity` V. So Y* = (15/16)·k1^(5/4)·R*^(−1/2)·m*^(−1/4)·V^(−1/2) for the
//!   engine's k1, and Y = 2(1 − ν²)·Y* for identical particles (V = 1 m/s, ν = 0.3). This holds
//!   for one contact type: one particle size of one material, and against a wall (R* = r,
//!   m* = m) the wall type's Y solves 1/Y* = (1 − ν²)/Y_p + (1 − ν²)/Y_w.
//! - k̂2/k1, kc/k1 and φ_f are `coefficientMaxElasticStiffness`, `coefficientAdhesionStiffness`
//!   and `coefficientPlasticityDepth`; the dashpot is √(4m*k1/(1 + (π/ln e)²)), as in
//!   `model luding`, with e per type pair from γ0.
//! - Where it differs from the engine's law: on the adhesive branch it solves exactly for the
//!   δ_max whose k2(δ_max) line passes through (δ, −kc·δ), where the engine (like MercuryDPM,
//!   YADE and `model luding`) keeps the old k2: δ_max = (k2 + kc)/(k2 − k1)·δ. The forces are
//!   the same while the contact unloads along −kc·δ, and differ once it reloads from there.
//! - It ignores `limitForce` and forces k_t = k1, so only unclamped, frictionless cases map.

use super::liggghts::{deck_with, luding_restitution, per_pair, per_type, scene_of, LudingModel};
use super::{lammps_family as family, CaseWriter, ExternalCode};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::reference::luding::AdhesiveUpdate;
use crate::series::Series;
use engine::contact::normal::LudingParams;
use engine::contact::NormalModel;
use engine::simulation::Scene;
use std::fmt::Write;
use std::path::Path;
use std::process::Command;

/// The `characteristicVelocity` V [m/s] the Young's moduli are chosen for.
const SPEED: f64 = 1.0;
/// The Poisson ratio of every type (any value would do: Y is chosen for it).
const POISSON: f64 = 0.3;

/// Y* whose Hooke-from-Hertz stiffness is k1 for reduced radius and mass (R*, m*).
pub fn effective_modulus(k1: f64, reduced_radius: f64, reduced_mass: f64, speed: f64) -> f64 {
    15.0 / 16.0 * k1.powf(1.25) / (reduced_radius.sqrt() * reduced_mass.powf(0.25) * speed.sqrt())
}

/// The stiffness hooke/hysteresis computes from Y*, R*, m* and V (normal_model_hooke_hysteresis.h).
pub fn hooke_from_hertz(modulus: f64, reduced_radius: f64, reduced_mass: f64, speed: f64) -> f64 {
    let s = reduced_radius.sqrt();
    16.0 / 15.0
        * s
        * modulus
        * (15.0 * reduced_mass * speed * speed / (16.0 * s * modulus)).powf(0.2)
}

/// Y of the particle type and of each wall type, for the scene's one particle size.
fn moduli(scene: &Scene, k1: f64) -> (f64, f64) {
    let (r, m) = (scene.particles.radius[0], scene.particles.mass[0]);
    let c = 1.0 - POISSON * POISSON;
    let particle = 2.0 * c * effective_modulus(k1, 0.5 * r, 0.5 * m, SPEED);
    let wall_contact = effective_modulus(k1, r, m, SPEED);
    let wall = c / (1.0 / wall_contact - c / particle);
    (particle, wall)
}

/// The `fix property/global` lines of Luding's law for `model hooke/hysteresis`.
pub fn properties(scene: &Scene, p: &LudingParams, n: usize) -> String {
    let (particle, wall) = moduli(scene, p.k1);
    let n_particle_types = n - scene.walls.len();
    let youngs: Vec<f64> = (0..n)
        .map(|k| if k < n_particle_types { particle } else { wall })
        .collect();
    let mut d = String::new();
    let (lo, hi) = youngs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &y| {
        (lo.min(y), hi.max(y))
    });
    // LIGGGHTS checks 5e6 ≤ Y ≤ 1e9 in SI units unless told otherwise.
    if lo < 5.0e6 {
        d.push_str("soft_particles  yes\n");
    }
    if hi > 1.0e9 {
        d.push_str("hard_particles  yes\n");
    }
    d += &per_type("p5", "youngsModulus", &youngs);
    d += &per_type("p6", "poissonsRatio", &vec![POISSON; n]);
    let _ = writeln!(
        d,
        "fix             p7 all property/global characteristicVelocity scalar {SPEED:?}"
    );
    d += &per_pair("p8", "coefficientMaxElasticStiffness", n, |_, _| {
        p.k2_max / p.k1
    });
    d += &per_pair("p10", "coefficientAdhesionStiffness", n, |_, _| p.kc / p.k1);
    d += &per_pair("p11", "coefficientPlasticityDepth", n, |_, _| p.phi_f);
    let mass = family::one_mass_per_type(scene).unwrap_or_default();
    d += &per_pair("p12", "coefficientRestitution", n, |a, b| {
        luding_restitution(p.damping, p.k1, family::type_reduced_mass(&mass, a, b))
    });
    d
}

/// What of Luding's law `model hooke/hysteresis` represents.
fn supported(scene: &Scene) -> Result<(), String> {
    if let NormalModel::Sintering(_) = scene.law.normal {
        return Err(family::SINTERING_ENGINE_ONLY.into());
    }
    let NormalModel::Luding(p) = scene.law.normal else {
        return Err(
            "runs Luding's law only (model hooke/hysteresis); the other laws run in \
                    `liggghts`"
                .into(),
        );
    };
    if p.constant_k2 {
        return Err("LIGGGHTS's hooke/hysteresis always grows k2 with δ_max".into());
    }
    if p.limit_force {
        return Err("LIGGGHTS's hooke/hysteresis ignores limitForce".into());
    }
    if scene.law.tangential.is_some() || scene.law.rolling.is_some() || scene.law.torsion.is_some()
    {
        return Err("LIGGGHTS's hooke/hysteresis forces k_t = k1; friction is not mapped".into());
    }
    let materials: std::collections::BTreeSet<_> = scene.particles.material.iter().collect();
    let one_size =
        family::one_radius_per_type(scene).is_ok() && family::one_mass_per_type(scene).is_ok();
    if materials.len() > 1 || !one_size {
        return Err(
            "hooke/hysteresis computes k1 per contact from R* and m*: it matches one k1 \
                    for one particle size of one material only"
                .into(),
        );
    }
    if p.damping > 0.0 {
        let m_pair = 0.5 * scene.particles.mass[0];
        if 4.0 * m_pair * p.k1 <= p.damping * p.damping {
            return Err("the dashpot is overdamped; hooke/hysteresis takes it through e".into());
        }
    }
    Ok(())
}

/// The deck of a Luding collision or loop with `model hooke/hysteresis`.
pub struct Deck;

impl CaseWriter for Deck {
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String> {
        family::supports(case, built)?;
        supported(&built.scene)
    }

    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String> {
        let scene = scene_of(case, built);
        family::prepare(
            &scene,
            deck_with(case, &scene, LudingModel::HookeHysteresis),
            dir,
        )
    }

    fn parse(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String> {
        family::parse(case, built, dir)
    }
}

/// LIGGGHTS with `model hooke/hysteresis` for Luding's law.
pub struct LiggghtsHysteresis;

impl ExternalCode for LiggghtsHysteresis {
    fn name(&self) -> &'static str {
        "liggghts-hysteresis"
    }

    fn package(&self) -> &'static str {
        "liggghts"
    }

    fn binary(&self) -> &'static str {
        "liggghts"
    }

    fn version(&self) -> Option<String> {
        super::liggghts::Liggghts.version()
    }

    fn writer(&self, kind: CaseKind) -> Result<&'static dyn CaseWriter, &'static str> {
        match kind {
            CaseKind::Collision | CaseKind::Loop => Ok(&Deck),
            CaseKind::Agglomeration => Err(
                "model hooke/hysteresis resets δ_max on the tensile branch by its exact \
                 k2(δ_max) line, not Luding's linear rule: the two part when a contact reloads \
                 from tension (contact-mappings.md §1.4), which the bonds of an agglomerate do \
                 all the time; the code `liggghts` runs it with model luding",
            ),
            _ => Err("runs Luding's collisions and loops only (model hooke/hysteresis)"),
        }
    }

    fn parallel(&self) -> super::parallel::Parallel {
        super::parallel::Parallel::Mpi
    }

    fn command(&self) -> Command {
        super::liggghts::Liggghts.command()
    }

    fn loop_seconds(&self, dir: &Path) -> Option<f64> {
        family::loop_seconds(dir)
    }

    fn adhesive_update(&self) -> AdhesiveUpdate {
        AdhesiveUpdate::Exact
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// contact-mappings.md §1.2: d = 1 mm, ρ = 2000 kg/m³, ν = 0.3, V = 1 m/s gives
    /// Y = 2.2559164155559532e7 Pa for k1 = 1000 N/m between two spheres; the inversion gives it
    /// back, and the forward formula gives back k1.
    #[test]
    fn the_youngs_modulus_gives_back_k1() {
        let r = 5e-4;
        let m = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let y_star = effective_modulus(1000.0, 0.5 * r, 0.5 * m, 1.0);
        let y = 2.0 * (1.0 - 0.09) * y_star;
        assert!((y / 2.2559164155559532e7 - 1.0).abs() < 1e-12, "{y}");
        let k1 = hooke_from_hertz(y_star, 0.5 * r, 0.5 * m, 1.0);
        assert!((k1 / 1000.0 - 1.0).abs() < 1e-13, "{k1}");
        // The wall type's modulus gives the same k1 for a sphere on the wall (R* = r, m* = m).
        let c = 1.0 - 0.09;
        let y_wall = c / (1.0 / effective_modulus(1000.0, r, m, 1.0) - c / y);
        let wall_contact = 1.0 / (c / y + c / y_wall);
        let k1_wall = hooke_from_hertz(wall_contact, r, m, 1.0);
        assert!((k1_wall / 1000.0 - 1.0).abs() < 1e-13, "{k1_wall}");
    }
}
