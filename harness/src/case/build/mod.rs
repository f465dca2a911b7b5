//! Validation of a case and its translation into an engine scene.
//!
//! Every check names the field it rejects, in the same dotted form the parser uses
//! (`particle[1].radius`), and says what was expected. The contact law checks itself
//! ([`engine::contact::LawSpec::validate`]); the errors it returns name their field within
//! `[contact]`.
//!
//! - [`particles`]: the packing, the particles and lattices, their initial overlaps.
//! - [`walls`]: the walls, their controls and the biaxial box.
//! - [`stages`]: the stages of a staged case, and the programs they make.
//! - [`meshes`]: the mesh walls, from STL files.
//! - [`kind`]: the bodies and tables each kind of case needs.

mod checkpoints;
mod kind;
mod meshes;
mod particles;
mod periodic;
mod pile;
mod stages;
mod sweep_spec;
mod wall_shapes;
mod walls;

pub use checkpoints::Checkpoints;
pub use meshes::{facing_normal, mesh_path, read_stl};
pub use particles::packing_path;
pub use stages::Stage;
pub use walls::{face_spans, opposite_wall};

use super::load::{Case, CaseError};
use super::schema::{CaseKind, MotionKind, UnstableDt};
use engine::dimension::Dimension;
use engine::simulation::Scene;
use engine::timestep::{self, TimeStepAdvice};
use engine::Vec3;
use std::collections::HashMap;

/// The quantities a `[verify]` table may set tolerances for, by kind.
pub fn known_quantities(kind: CaseKind) -> &'static [&'static str] {
    match kind {
        CaseKind::Collision => &[
            "restitution",
            "contact_duration",
            "force_duration",
            "max_overlap",
            "max_normal_force",
            "kinetic_energy_ratio",
            "tangential_speed_after",
            "spin_after",
            "angular_momentum_balance",
        ],
        CaseKind::Bulk => &["momentum_balance", "energy_drift_per_step", "heap_growth"],
        CaseKind::Loop => &["loop_force_error"],
        CaseKind::Biaxial => &["wall_stress_balance", "lateral_pressure"],
        CaseKind::Cyclic => &["wall_stress_balance", "lateral_pressure"],
        CaseKind::Staged => &["pressure_held", "wall_stress_balance"],
        CaseKind::Cooling => &["cooling_time", "momentum_balance", "leaves_haff"],
        CaseKind::Agglomeration => &["momentum_balance"],
        CaseKind::Silo => &["flow_rate"],
        CaseKind::Pile => &["force_linearity"],
        CaseKind::Motion => &[
            "slip_deceleration",
            "slip_duration",
            "rolling_speed",
            "acceleration",
            "angular_acceleration",
            "deceleration",
            "angular_deceleration",
        ],
    }
}

/// The quantities a motion case measures.
pub fn motion_quantities(kind: MotionKind) -> &'static [&'static str] {
    match kind {
        MotionKind::SlidingToRolling => &["slip_deceleration", "slip_duration", "rolling_speed"],
        MotionKind::Incline => &["acceleration", "angular_acceleration"],
        MotionKind::RollingResistance => &["deceleration"],
        MotionKind::TorsionResistance => &["angular_deceleration"],
    }
}

/// A validated case, ready to run.
#[derive(Clone, Debug)]
pub struct BuiltCase {
    pub scene: Scene,
    /// Where each particle came from, for messages: `particle[3]` or `lattice[0] sphere 17`.
    pub origins: Vec<String>,
    pub advice: Option<TimeStepAdvice>,
    /// Also write VTK files of the engine run (`--vtk`).
    pub vtk: bool,
    /// Write this many frames of every particle (`--particles N`; the harness's particles
    /// module).
    pub particle_frames: Option<u64>,
    /// The stages of a staged case, in order; empty otherwise.
    pub stages: Vec<Stage>,
    /// Checkpoints of the engine run (`dembench run --checkpoint-every`, `--resume`).
    pub checkpoints: Checkpoints,
}

fn positive(case: &Case, field: &str, value: f64, what: &str) -> Result<(), CaseError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(CaseError::new(
            &case.path,
            field,
            format!("expected a positive {what}, got {value}"),
        ))
    }
}

fn non_negative(case: &Case, field: &str, value: f64, what: &str) -> Result<(), CaseError> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(CaseError::new(
            &case.path,
            field,
            format!("expected a non-negative {what}, got {value}"),
        ))
    }
}

fn finite3(case: &Case, field: &str, v: &[f64; 3]) -> Result<Vec3, CaseError> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(Vec3::from(*v))
    } else {
        Err(CaseError::new(
            &case.path,
            field,
            format!("expected three finite numbers, got {v:?}"),
        ))
    }
}

/// The case's materials by name, checked.
struct Materials<'a> {
    case: &'a Case,
    index: HashMap<&'a str, usize>,
}

impl<'a> Materials<'a> {
    fn check(case: &'a Case) -> Result<Self, CaseError> {
        let f = &case.file;
        let path = &case.path;
        if f.materials.is_empty() {
            return Err(CaseError::new(
                path,
                "material",
                "expected at least one [[material]]",
            ));
        }
        let mut material_index = HashMap::new();
        for (k, m) in f.materials.iter().enumerate() {
            if material_index.insert(m.name.as_str(), k).is_some() {
                return Err(CaseError::new(
                    path,
                    format!("material[{k}].name"),
                    format!("expected a unique name, `{}` is defined twice", m.name),
                ));
            }
            positive(
                case,
                &format!("material[{k}].density"),
                m.density,
                "density in kg/m³",
            )?;
            if let Some(e) = m.youngs_modulus {
                positive(
                    case,
                    &format!("material[{k}].youngs_modulus"),
                    e,
                    "modulus in Pa",
                )?;
            }
            if let Some(nu) = m.poisson_ratio {
                if !(nu > -1.0 && nu < 0.5) {
                    return Err(CaseError::new(
                        path,
                        format!("material[{k}].poisson_ratio"),
                        format!("expected a Poisson ratio in (−1, 0.5), got {nu}"),
                    ));
                }
            }
        }
        Ok(Materials {
            case,
            index: material_index,
        })
    }

    /// The index of the material `name`, or an error at `field` that lists the known ones.
    fn lookup(&self, field: String, name: &str) -> Result<usize, CaseError> {
        let f = &self.case.file;
        self.index.get(name).copied().ok_or_else(|| {
            CaseError::new(
                &self.case.path,
                field,
                format!(
                    "unknown material `{name}`, expected one of {}",
                    f.materials
                        .iter()
                        .map(|m| format!("`{}`", m.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// The elastic constants of each material, where it has E and ν.
    fn elastic(&self) -> Vec<Option<engine::material::Elastic>> {
        self.case
            .file
            .materials
            .iter()
            .map(|m| {
                engine::material::Material {
                    name: m.name.clone(),
                    density: m.density,
                    youngs_modulus: m.youngs_modulus,
                    poisson_ratio: m.poisson_ratio,
                }
                .elastic()
            })
            .collect()
    }
}

/// Validates a case and builds its scene.
pub fn build(case: &Case) -> Result<BuiltCase, CaseError> {
    let f = &case.file;
    let path = &case.path;
    if f.case.name.trim().is_empty() {
        return Err(CaseError::new(
            path,
            "case.name",
            "expected a non-empty name",
        ));
    }
    positive(case, "time.dt", f.time.dt, "time step in s")?;
    positive(case, "time.duration", f.time.duration, "duration in s")?;
    let steps = f.time.duration / f.time.dt;
    if !(steps <= f.scene.max_steps as f64) {
        return Err(CaseError::new(
            path,
            "time.duration",
            format!(
                "expected at most {} time steps (scene.max_steps), got {steps:.4e} ({:e} s at dt = \
                 {:e} s); raise [scene] max_steps if you mean it",
                f.scene.max_steps, f.time.duration, f.time.dt
            ),
        ));
    }
    let gravity = finite3(case, "scene.gravity", &f.scene.gravity)?;
    let dimension = match f.scene.dimension {
        2 => Dimension::Two,
        3 => Dimension::Three,
        d => {
            return Err(CaseError::new(
                path,
                "scene.dimension",
                format!("expected 2 or 3, got {d}"),
            ))
        }
    };
    if dimension == Dimension::Two && gravity.y != 0.0 {
        return Err(CaseError::new(
            path,
            "scene.gravity",
            "expected no y component in 2D (the discs move in the x–z plane)",
        ));
    }
    if let Some(skin) = f.scene.skin {
        positive(case, "scene.skin", skin, "skin distance in m")?;
    }
    positive(
        case,
        "scene.max_overlap_fraction",
        f.scene.max_overlap_fraction,
        "fraction of the radius",
    )?;
    if !(f.scene.initial_overlap_tolerance >= 0.0) {
        return Err(CaseError::new(
            path,
            "scene.initial_overlap_tolerance",
            "expected a non-negative fraction of the radius",
        ));
    }
    for key in f.verify.keys() {
        let known = known_quantities(f.case.kind);
        if !known.contains(&key.as_str()) {
            return Err(CaseError::new(
                path,
                format!("verify.{key}"),
                format!(
                    "unknown quantity for a {} case, expected one of {}",
                    f.case.kind.as_str(),
                    known.join(", ")
                ),
            ));
        }
        positive(case, &format!("verify.{key}"), f.verify[key], "tolerance")?;
    }

    let materials = Materials::check(case)?;
    check_law(case, dimension)?;
    let domain = periodic::domain(case, dimension)?;
    let particles::Particles {
        state: particles,
        origins,
        packing,
    } = particles::build(case, &materials, dimension, domain.as_ref())?;
    if let Some(b) = &domain {
        periodic::check(case, b, &particles, &origins)?;
    }
    if f.case.kind.is_gas() {
        periodic::gas_domain(case, domain.as_ref(), dimension)?;
        if gravity != Vec3::zeros() {
            return Err(CaseError::new(
                path,
                "scene.gravity",
                "expected none in a gas (cooling or agglomeration): it cools homogeneously without gravity",
            ));
        }
    }
    // A density and a radius that are each finite can still make an infinite mass, which the
    // time-step advice would then blame (recommended dt ≤ inf).
    if let Some(k) =
        (0..particles.len()).find(|&k| !(particles.mass[k] > 0.0 && particles.mass[k].is_finite()))
    {
        return Err(CaseError::new(
            path,
            origins[k].clone(),
            format!(
                "its mass (density × volume) is {:e} kg, expected a positive, finite mass:                  check the material's density and the radius ({:e} m)",
                particles.mass[k], particles.radius[k]
            ),
        ));
    }
    let (walls, mut elastic) = walls::build(case, &materials, packing.as_ref(), dimension)?;
    let meshes = meshes::build(
        case,
        &materials,
        &mut elastic,
        dimension,
        f.scene.wall_reduced_radius.factor(),
        &particles,
    )?;
    if let Some(b) = &domain {
        periodic::check_walls(case, b, &walls)?;
    }
    let mut wall_controls = walls::controls(case, &walls, dimension)?;
    let staged = stages::build(case, &walls, dimension)?;
    kind::check_kind(case, &particles, &walls, meshes.len())?;
    particles::check_initial_overlaps(case, &particles, &walls, &origins, domain.as_ref())?;
    if matches!(f.case.kind, CaseKind::Biaxial | CaseKind::Cyclic) {
        walls::check_biaxial_box(case, &walls, &wall_controls, dimension)?;
        walls::check_cyclic(case, &wall_controls)?;
    }

    let mut steps = (f.time.duration / f.time.dt).round() as u64;
    let mut law = f.contact;
    let mut wall_stages = Vec::new();
    let mut stage_list = Vec::new();
    if let Some(s) = staged {
        stages::apply_programs(case, &s.stages, &mut law.normal)?;
        wall_controls = s.first;
        wall_stages = s.later;
        steps = s.steps;
        stage_list = s.stages;
    }
    if let Some(sweep) = &f.sweep {
        sweep_spec::check(case, sweep)?;
    }
    if f.output.every == Some(0) {
        return Err(CaseError::new(
            path,
            "output.every",
            "expected a positive number of steps between series rows, got 0",
        ));
    }
    let rows = steps / case.series_every(steps) + 1;
    if rows > f.scene.max_rows {
        return Err(CaseError::new(
            path,
            "output.every",
            format!(
                "the series would have {rows} rows, expected at most {} (scene.max_rows); write \
                 fewer (a larger `every`) or raise [scene] max_rows if you mean it",
                f.scene.max_rows
            ),
        ));
    }
    let scene = Scene {
        particles,
        walls,
        wall_controls,
        meshes,
        wall_stages,
        dimension,
        elastic,
        gravity,
        dt: f.time.dt,
        steps,
        law,
        skin: f.scene.skin,
        max_overlap_fraction: f.scene.max_overlap_fraction,
        integrator: f.time.integrator.into(),
        precision: f.time.precision.into(),
        spatial_sort: Default::default(),
        periodic: domain,
    };
    let advice =
        timestep::advise(&scene).map_err(|e| CaseError::new(path, "contact", e.to_string()))?;
    if let Some(a) = advice {
        // An overflow upstream (a density of 1e300) is not the time step's fault.
        if !(a.reduced_mass.is_finite() && a.stiffness.is_finite() && a.critical > 0.0) {
            return Err(CaseError::new(
                path,
                "material.density",
                format!(
                    "the stiffest contact has m* = {:e} kg and k = {:e} N/m, expected finite \
                     values (an f64 overflow: check the densities, radii and stiffnesses)",
                    a.reduced_mass, a.stiffness
                ),
            ));
        }
        if f.time.dt > a.critical && f.time.unstable_dt == UnstableDt::Error {
            return Err(CaseError::new(
                path,
                "time.dt",
                format!(
                    "expected at most the stability limit 2/ω = {:.4e} s of the stiffest contact \
                     (k = {:.4e} N/m, m* = {:.4e} kg), got {:.4e} s; recommended dt ≤ {:.4e} s \
                     (set time.unstable_dt = \"allow\" to run it anyway)",
                    a.critical, a.stiffness, a.reduced_mass, f.time.dt, a.recommended
                ),
            ));
        }
    }
    Ok(BuiltCase {
        scene,
        origins,
        advice,
        vtk: false,
        // A silo's report draws the flow field from particle frames, a pile's the displaced bed.
        particle_frames: matches!(case.file.case.kind, CaseKind::Silo | CaseKind::Pile)
            .then_some(SILO_FRAMES),
        stages: stage_list,
        checkpoints: Checkpoints::default(),
    })
}

/// The particle frames a silo or a pile case writes in every code that can: its report draws
/// the flow field or the displaced bed from them.
pub const SILO_FRAMES: u64 = 4;

/// The contact law checks its own parameters; what it needs of the scene is checked here.
fn check_law(case: &Case, dimension: Dimension) -> Result<(), CaseError> {
    let f = &case.file;
    let path = &case.path;
    let law = &f.contact;
    law.validate()
        .map_err(|e| CaseError::new(path, format!("contact.{}", e.field), e.message))?;
    law.normal
        .check_dimension(dimension)
        .map_err(|e| CaseError::new(path, "contact.normal.model", e))?;
    if law.needs_moduli() {
        for (k, m) in f.materials.iter().enumerate() {
            for (value, name) in [
                (m.youngs_modulus, "youngs_modulus"),
                (m.poisson_ratio, "poisson_ratio"),
            ] {
                if value.is_none() {
                    return Err(CaseError::new(
                        path,
                        format!("material[{k}].{name}"),
                        format!(
                            "missing: the {} law needs `{name}` for material `{}`",
                            if law.normal.needs_moduli() {
                                law.normal.name()
                            } else {
                                "mindlin"
                            },
                            m.name
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}
