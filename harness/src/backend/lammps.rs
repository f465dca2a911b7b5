//! LAMMPS (Debian `lammps`, 29 Sep 2021, GRANULAR): `pair_style granular` decks.
//!
//! - linear: `hooke k γ/m* damping mass_velocity` (or `hooke k γ damping velocity`); never the
//!   default viscoelastic damping (liggghts-lammps.md §8);
//! - Hertz: `hertz (4/3)E* e' damping tsuji` with e' from
//!   [`crate::translate::lammps_tsuji_restitution`], which applies LIGGGHTS's Hertz damping, or
//!   `hertz (4/3)E* 0 damping viscoelastic` for the elastic law; E* per type pair;
//! - `limit_damping` for `limit_force`; `tangential linear_history k_t 0 μ` when sliding is on;
//!   Hertz–Mindlin as `tangential mindlin 8G* 0 μ` (k_t = 8G*·a, a = √(R*δ); the displacement
//!   rule) or `mindlin/force` (the force rule), G* per type pair, no tangential dashpot;
//! - the tangential dashpot as `linear_history k_t x_γt μ` with x_γt = γ_t/γ_n (LAMMPS's is a
//!   multiple of the normal one); Luding's rolling and torsion springs as `rolling sds k_r γ_r μ_r`
//!   and `twisting sds k_o·R*² γ_o·R*² μ_o·R*` (both act at the arm R*, contact-mappings.md §3.6);
//!   motion cases (one sphere on a wall) run with the same deck;
//! - walls: `fix wall/gran granular … xplane|yplane|zplane lo hi` with the contact's own
//!   coefficients (m* = m, R* = r, E* of the particle against the wall).
//!
//! LAMMPS puts the contact point at r, not r − δ/2 (liggghts-lammps.md §6.3): spins after an
//! oblique impact differ from the engine's by about δ/(2r).

use super::deck_walls::{deck_wall, lammps_cylinder_region, DeckWall};
use super::{lammps_family as family, CaseWriter, ExternalCode};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::series::Series;
use crate::translate;
use engine::contact::friction::MindlinHistory;
use engine::contact::normal::LinearDamping;
use engine::contact::{NormalModel, TangentialModel};
use engine::simulation::Scene;
use std::fmt::Write;
use std::path::Path;
use std::process::Command;

/// The LAMMPS backend.
pub struct Lammps;

/// The `pair_coeff`/`wall/gran` model words for the contact between atom types a and b.
fn model(scene: &Scene, a: usize, b: usize) -> String {
    let law = &scene.law;
    let mut m = match law.normal {
        NormalModel::Linear(p) => {
            let (stiffness, damping) = (p.stiffness, p.damping_kind());
            let kind = if matches!(damping, LinearDamping::Absolute(_)) {
                "velocity"
            } else {
                "mass_velocity"
            };
            let g = family::linear_damping(scene, stiffness, damping, a, b);
            format!("hooke {stiffness:?} {g:?} damping {kind}")
        }
        NormalModel::Hertz(hertz) => {
            // Wall–wall type pairs have no atoms; they only need a finite number.
            let kn = Some(4.0 / 3.0 * family::type_modulus(scene, a, b))
                .filter(|k| k.is_finite())
                .unwrap_or(1.0);
            match hertz.liggghts_restitution() {
                Some(e) if e < 1.0 => format!(
                    "hertz {kn:?} {:?} damping tsuji",
                    translate::lammps_tsuji_restitution(e)
                ),
                _ => format!("hertz {kn:?} 0.0 damping viscoelastic"),
            }
        }
        // Rejected by `Deck::supports`.
        _ => "unsupported".into(),
    };
    match (law.sliding(), law.mindlin()) {
        (Some(t), _) => {
            // LAMMPS's tangential dashpot is x_γt times the normal one: x_γt = γ_t/γ_n.
            let ratio = match law.normal {
                NormalModel::Linear(p) if t.damping != 0.0 => {
                    let g = family::linear_damping(scene, p.stiffness, p.damping_kind(), a, b);
                    let gamma_n = match p.damping_kind() {
                        LinearDamping::Absolute(_) => g,
                        _ => {
                            let mass = family::one_mass_per_type(scene).unwrap_or_default();
                            g * family::type_reduced_mass(&mass, a, b)
                        }
                    };
                    t.damping / gamma_n
                }
                _ => 0.0,
            };
            let _ = write!(
                m,
                " tangential linear_history {:?} {ratio:?} {:?}",
                t.stiffness, t.mu_static
            );
        }
        (_, Some(p)) => {
            // k_t = kt·a with a = √(R*·δ): kt = 8·G* of the type pair; no tangential dashpot.
            let variant = match p.history {
                MindlinHistory::Displacement => "mindlin",
                MindlinHistory::Force => "mindlin/force",
            };
            let kt = 8.0 * family::type_shear_modulus(scene, a, b);
            let _ = write!(m, " tangential {variant} {kt:?} 0.0 {:?}", p.mu_static);
        }
        _ => m.push_str(" tangential linear_nohistory 0.0 0.0"),
    }
    // The engine's rolling and torsion springs act at the arm R* of the pair (README, "The
    // contact model"); LAMMPS's `rolling sds` takes the same R*, so its coefficients are the
    // engine's, and `twisting sds` works on the twist angle: k·R*², γ·R*² and a limit μ·R*
    // (a length) (contact-mappings.md §3.6 with ℓ = R*).
    let radius = family::one_radius_per_type(scene).unwrap_or_default();
    let arm = family::type_reduced_radius(&radius, a, b);
    if let Some(r) = law.rolling {
        let _ = write!(
            m,
            " rolling sds {:?} {:?} {:?}",
            r.stiffness, r.damping, r.mu_static
        );
    }
    if let Some(o) = law.torsion {
        let _ = write!(
            m,
            " twisting sds {:?} {:?} {:?}",
            o.stiffness * arm * arm,
            o.damping * arm * arm,
            o.mu_static * arm
        );
    }
    if law.normal.limit_force() {
        m.push_str(" limit_damping");
    }
    m
}

/// The deck text for a scene.
pub fn deck(case: &Case, scene: &Scene) -> String {
    let n = super::data_file::atom_types(scene);
    let mut d = String::from("# generated by dembench for LAMMPS (29 Sep 2021, GRANULAR)\n");
    d.push_str("atom_style      sphere\natom_modify     map array\n");
    d += &super::data_file::boundary_line(scene);
    d.push_str(
        "newton          off\ncomm_modify     vel yes\nunits           si\n\
         read_data       particles.data\n",
    );
    let r_max = scene.particles.radius.iter().copied().fold(0.0, f64::max);
    let _ = writeln!(
        d,
        "neighbor        {:?} bin",
        scene.skin.unwrap_or(0.4 * r_max)
    );
    d.push_str("neigh_modify    delay 0 every 1 check yes\npair_style      granular\n");
    for a in 0..n {
        for b in a..n {
            let _ = writeln!(
                d,
                "pair_coeff      {} {} {}",
                a + 1,
                b + 1,
                model(scene, a, b)
            );
        }
    }
    for (k, w) in scene.walls.iter().enumerate() {
        let particle_type = scene.particles.material.first().copied().unwrap_or(0);
        let model = model(scene, particle_type, w.partner);
        match deck_wall(w, &scene.particles.position).expect("checked by supports") {
            DeckWall::Plane { axis, c, sign } => {
                let bounds = if sign > 0.0 {
                    format!("{c:?} NULL")
                } else {
                    format!("NULL {c:?}")
                };
                let _ = writeln!(
                    d,
                    "fix             w{k} all wall/gran granular {model} {}plane {bounds}",
                    ["x", "y", "z"][axis]
                );
            }
            DeckWall::Cylinder {
                axis,
                point,
                radius,
                inside,
            } => {
                let region = lammps_cylinder_region(axis, &point, radius, inside != Some(false));
                let _ = writeln!(
                    d,
                    "region          c{k} {region}\n\
                     fix             w{k} all wall/gran/region granular {model} region c{k}"
                );
            }
        }
    }
    d + &family::tail(case, scene, false)
}

/// Whether LAMMPS runs the case's cylinders as the engine does: every particle on one side
/// (its region has one), and a law that R* does not enter, since LAMMPS gives the cylinder a
/// contact radius of ∓2R where the engine and LIGGGHTS take R* = r: the linear normal law with
/// sliding friction only (Hertz's stiffness, Mindlin's and the rolling and twisting springs
/// all scale with R*).
fn cylinders_map(scene: &Scene) -> Result<(), String> {
    for w in &scene.walls {
        let DeckWall::Cylinder { inside, .. } = deck_wall(w, &scene.particles.position)? else {
            continue;
        };
        if inside.is_none() {
            return Err(format!(
                "wall '{}' has particles on both sides: a LAMMPS region cylinder is one-sided",
                w.name
            ));
        }
        let law = &scene.law;
        let sliding = matches!(law.tangential, None | Some(TangentialModel::Sliding(_)));
        if !matches!(law.normal, NormalModel::Linear(_))
            || !sliding
            || law.rolling.is_some()
            || law.torsion.is_some()
        {
            return Err(format!(
                "wall '{}' is a cylinder, whose contact radius in LAMMPS is ∓2R (R* = r against \
                 the engine's and LIGGGHTS's cylinders): only the linear law with sliding \
                 friction, which R* does not enter, is mapped on it",
                w.name
            ));
        }
    }
    Ok(())
}

/// The deck of a collision or bulk case: `pair_style granular` and `fix wall/gran` planes.
pub struct Deck;

impl CaseWriter for Deck {
    fn meshes(&self, _case: &Case, _scene: &Scene) -> Result<(), String> {
        Err("LAMMPS (29 Sep 2021) has no triangle-mesh walls: `fix wall/gran/region` takes region shapes only"
            .into())
    }

    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String> {
        family::supports_with(case, built, family::Friction::WithSpin)?;
        let scene = &built.scene;
        match scene.law.normal {
            NormalModel::Linear(_) | NormalModel::Hertz(_) => {}
            NormalModel::Luding(_) => return Err("LAMMPS has no Luding plastic law".into()),
            NormalModel::Sintering(_) => return Err(family::SINTERING_ENGINE_ONLY.into()),
            other => return Err(format!("the {} law is not mapped to LAMMPS", other.name())),
        }
        let materials: std::collections::BTreeSet<_> = scene.particles.material.iter().collect();
        if !scene.walls.is_empty() && materials.len() > 1 {
            return Err(
                "a LAMMPS wall takes one set of coefficients; the case has several \
                        particle materials"
                    .into(),
            );
        }
        cylinders_map(scene)
    }

    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String> {
        let scene = match case.file.case.kind {
            CaseKind::Loop => family::loop_scene(case, &built.scene),
            _ => built.scene.clone(),
        };
        let every = crate::particles::every_for(built);
        let deck = family::with_particle_dump(deck(case, &scene), every, false);
        family::prepare(&scene, deck, dir)
    }

    fn parse(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String> {
        family::parse(case, built, dir)
    }
}

impl ExternalCode for Lammps {
    fn name(&self) -> &'static str {
        "lammps"
    }

    fn package(&self) -> &'static str {
        "lammps"
    }

    fn binary(&self) -> &'static str {
        "lmp"
    }

    fn version(&self) -> Option<String> {
        family::version_line("lmp", &["-h"], "Large-scale")
            .or_else(|| family::version_line("lmp", &["-h"], "LAMMPS"))
    }

    fn writer(&self, kind: CaseKind) -> Result<&'static dyn CaseWriter, &'static str> {
        match kind {
            CaseKind::Collision | CaseKind::Bulk | CaseKind::Cooling => Ok(&Deck),
            CaseKind::Biaxial | CaseKind::Cyclic => Err(
                "LAMMPS has no stress-controlled wall (fix wall/gran moves walls only by wiggle \
                 or shear)",
            ),
            CaseKind::Loop => Ok(&Deck),
            CaseKind::Motion => Ok(&Deck),
            CaseKind::Silo => Err(
                "LAMMPS 29 Sep 2021 has no triangle-mesh walls, and its region walls cannot cut \
                 an orifice into a flat floor without the convex union edges its manual warns of",
            ),
            CaseKind::Pile => Err(
                "LAMMPS 29 Sep 2021 has no triangle-mesh walls; the pile as a moving region \
                 (wall/gran/region on a cylinder and a cone) is not mapped yet",
            ),
            CaseKind::Staged => Err(
                "LAMMPS has no stress-controlled wall (fix wall/gran moves walls only by wiggle \
                 or shear)",
            ),
            CaseKind::Agglomeration => Err(
                "LAMMPS has no Luding law: pair granular's adhesive normal models (jkr, dmt) \
                 are not elasto-plastic, and none is mapped",
            ),
        }
    }

    fn parallel(&self) -> super::parallel::Parallel {
        super::parallel::Parallel::Mpi
    }

    fn command(&self) -> Command {
        family::command("lmp")
    }

    fn loop_seconds(&self, dir: &Path) -> Option<f64> {
        family::loop_seconds(dir)
    }
}
