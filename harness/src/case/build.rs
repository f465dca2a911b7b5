//! Validation of a case and its translation into an engine scene.
//!
//! Every check names the field it rejects, in the same dotted form the parser uses
//! (`particle[1].radius`), and says what was expected.

use super::lattice;
use super::load::{Case, CaseError};
use super::packing::Packing;
use super::schema::{
    CaseKind, Integrator, MotionKind, NormalSpec, SpringSpec, StrainProfile, UnstableDt,
    WallControlSpec,
};
use engine::contact::tangential_spring::CoulombSpring;
use engine::dimension::Dimension;
use engine::integrate::IntegratorKind;
use engine::neighbor::NeighborList;
use engine::simulation::{LawSpec, LinearDamping, NormalSpec as EngineNormal, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::timestep::{self, TimeStepAdvice};
use engine::wall::PlaneWall;
use engine::wall_control::{Pressure, StressControl, WallArea, WallControl, WallMotion};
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
        ],
        CaseKind::Bulk => &["momentum_balance", "energy_drift_per_step"],
        CaseKind::Loop => &["loop_force_error"],
        CaseKind::Biaxial => &["wall_stress_balance", "lateral_pressure"],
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

/// Validates a Coulomb spring and converts it for the engine.
fn coulomb_spring(case: &Case, field: &str, s: &SpringSpec) -> Result<CoulombSpring, CaseError> {
    positive(
        case,
        &format!("{field}.stiffness"),
        s.stiffness,
        "stiffness in N/m",
    )?;
    non_negative(
        case,
        &format!("{field}.damping"),
        s.damping,
        "damping in kg/s",
    )?;
    non_negative(
        case,
        &format!("{field}.mu_static"),
        s.mu_static,
        "friction coefficient",
    )?;
    let mu_d = s.mu_dynamic();
    non_negative(
        case,
        &format!("{field}.mu_dynamic"),
        mu_d,
        "friction coefficient",
    )?;
    if mu_d > s.mu_static {
        return Err(CaseError::new(
            &case.path,
            format!("{field}.mu_dynamic"),
            format!(
                "expected mu_dynamic ≤ mu_static = {}, got {mu_d}",
                s.mu_static
            ),
        ));
    }
    Ok(CoulombSpring {
        stiffness: s.stiffness,
        damping: s.damping,
        mu_static: s.mu_static,
        mu_dynamic: mu_d,
    })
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

/// A validated case, ready to run.
#[derive(Clone, Debug)]
pub struct BuiltCase {
    pub scene: Scene,
    /// Where each particle came from, for messages: `particle[3]` or `lattice[0] sphere 17`.
    pub origins: Vec<String>,
    pub advice: Option<TimeStepAdvice>,
    /// Also write VTK files of the engine run (`--vtk`).
    pub vtk: bool,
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

fn restitution_ok(case: &Case, e: Option<f64>) -> Result<(), CaseError> {
    match e {
        Some(e) if !(e > 0.0 && e <= 1.0) => Err(CaseError::new(
            &case.path,
            "contact.normal.restitution",
            format!("expected a restitution in (0, 1], got {e}"),
        )),
        _ => Ok(()),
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
    if dimension == Dimension::Two {
        if gravity.y != 0.0 {
            return Err(CaseError::new(
                path,
                "scene.gravity",
                "expected no y component in 2D (the discs move in the x–z plane)",
            ));
        }
        if matches!(f.contact.normal, NormalSpec::Hertz { .. }) {
            return Err(CaseError::new(
                path,
                "contact.normal.model",
                "the Hertz law is for spheres; in 2D use `linear` or `luding`",
            ));
        }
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

    // Materials.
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
    let lookup = |field: String, name: &str| {
        material_index.get(name).copied().ok_or_else(|| {
            CaseError::new(
                path,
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
    };

    // Contact law.
    let law = match &f.contact.normal {
        NormalSpec::Linear {
            stiffness,
            damping,
            restitution,
            limit_force,
        } => {
            positive(
                case,
                "contact.normal.stiffness",
                *stiffness,
                "stiffness in N/m",
            )?;
            restitution_ok(case, *restitution)?;
            let damping = match (damping, restitution) {
                (Some(_), Some(_)) => {
                    return Err(CaseError::new(
                        path,
                        "contact.normal.damping",
                        "expected either `damping` or `restitution`, not both",
                    ))
                }
                (Some(g), None) if !(*g >= 0.0 && g.is_finite()) => {
                    return Err(CaseError::new(
                        path,
                        "contact.normal.damping",
                        format!("expected a non-negative damping in kg/s, got {g}"),
                    ))
                }
                (Some(g), None) => LinearDamping::Absolute(*g),
                (None, Some(e)) => LinearDamping::Restitution(*e),
                (None, None) => LinearDamping::None,
            };
            LawSpec::normal(
                EngineNormal::Linear {
                    stiffness: *stiffness,
                    damping,
                },
                *limit_force,
            )
        }
        NormalSpec::Hertz {
            restitution,
            limit_force,
        } => {
            restitution_ok(case, *restitution)?;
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
                                "missing: the Hertz law needs `{name}` for material `{}`",
                                m.name
                            ),
                        ));
                    }
                }
            }
            LawSpec::normal(
                EngineNormal::Hertz {
                    restitution: *restitution,
                },
                *limit_force,
            )
        }
        NormalSpec::Luding {
            k1,
            k2_max,
            kc,
            phi_f,
            damping,
            constant_k2,
            limit_force,
        } => {
            positive(case, "contact.normal.k1", *k1, "stiffness in N/m")?;
            if !(k2_max > k1) || !k2_max.is_finite() {
                return Err(CaseError::new(
                    path,
                    "contact.normal.k2_max",
                    format!("expected a stiffness above k1 = {k1} N/m, got {k2_max}"),
                ));
            }
            non_negative(case, "contact.normal.kc", *kc, "stiffness in N/m")?;
            if !(*phi_f > 0.0 && *phi_f <= 1.0) {
                return Err(CaseError::new(
                    path,
                    "contact.normal.phi_f",
                    format!("expected a plastic-flow fraction in (0, 1], got {phi_f}"),
                ));
            }
            non_negative(case, "contact.normal.damping", *damping, "damping in kg/s")?;
            LawSpec::normal(
                EngineNormal::Luding {
                    k1: *k1,
                    k2_max: *k2_max,
                    kc: *kc,
                    phi_f: *phi_f,
                    damping: *damping,
                    constant_k2: *constant_k2,
                },
                *limit_force,
            )
        }
    };
    let mut law = law;
    if let Some(t) = &f.contact.tangential {
        law.sliding = Some(coulomb_spring(case, "contact.tangential", &t.spring())?);
    }
    if let Some(r) = &f.contact.rolling {
        law.rolling = Some(coulomb_spring(case, "contact.rolling", r)?);
    }
    if let Some(o) = &f.contact.torsion {
        law.torsion = Some(coulomb_spring(case, "contact.torsion", o)?);
    }

    // Particles.
    let mut particles = ParticleState::default();
    let mut origins = Vec::new();
    let push = |particles: &mut ParticleState, p: ParticleInit| match dimension {
        Dimension::Two => particles.push_disc(p),
        Dimension::Three => particles.push_sphere(p),
    };
    let packing = match &f.packing {
        None => None,
        Some(spec) => {
            let material = lookup("packing.material".into(), &spec.material)?;
            let file = packing_path(case, &spec.file);
            let packing =
                Packing::read(&file).map_err(|e| CaseError::new(path, "packing.file", e))?;
            if packing.dimension as usize != dimension.count() {
                return Err(CaseError::new(
                    path,
                    "packing.file",
                    format!(
                        "the packing {} is {}D, expected {}D as scene.dimension",
                        file.display(),
                        packing.dimension,
                        dimension.count()
                    ),
                ));
            }
            for (n, q) in packing.particles.iter().enumerate() {
                if !q.iter().all(|c| c.is_finite()) || !(q[3] > 0.0) {
                    return Err(CaseError::new(
                        path,
                        "packing.file",
                        format!("particle {n} of {} is not [x, y, z, r > 0]", file.display()),
                    ));
                }
                push(
                    &mut particles,
                    ParticleInit {
                        position: Vec3::new(q[0], q[1], q[2]),
                        velocity: Vec3::zeros(),
                        angular_velocity: Vec3::zeros(),
                        radius: q[3],
                        density: f.materials[material].density,
                        material,
                    },
                );
                origins.push(format!("packing particle {n}"));
            }
            Some(packing)
        }
    };
    for (k, p) in f.particles.iter().enumerate() {
        let material = lookup(format!("particle[{k}].material"), &p.material)?;
        positive(
            case,
            &format!("particle[{k}].radius"),
            p.radius,
            "radius in m",
        )?;
        push(
            &mut particles,
            ParticleInit {
                position: finite3(case, &format!("particle[{k}].position"), &p.position)?,
                velocity: finite3(case, &format!("particle[{k}].velocity"), &p.velocity)?,
                angular_velocity: finite3(
                    case,
                    &format!("particle[{k}].angular_velocity"),
                    &p.angular_velocity,
                )?,
                radius: p.radius,
                density: f.materials[material].density,
                material,
            },
        );
        origins.push(format!("particle[{k}]"));
    }
    for (k, l) in f.lattices.iter().enumerate() {
        let material = lookup(format!("lattice[{k}].material"), &l.material)?;
        positive(
            case,
            &format!("lattice[{k}].radius"),
            l.radius,
            "radius in m",
        )?;
        positive(
            case,
            &format!("lattice[{k}].spacing"),
            l.spacing,
            "spacing in m",
        )?;
        if l.count.contains(&0) {
            return Err(CaseError::new(
                path,
                format!("lattice[{k}].count"),
                format!("expected three positive counts, got {:?}", l.count),
            ));
        }
        finite3(case, &format!("lattice[{k}].origin"), &l.origin)?;
        if !(l.velocity_jitter >= 0.0 && l.velocity_jitter.is_finite()) {
            return Err(CaseError::new(
                path,
                format!("lattice[{k}].velocity_jitter"),
                "expected a non-negative speed in m/s",
            ));
        }
        for (n, s) in lattice::generate(l).into_iter().enumerate() {
            push(
                &mut particles,
                ParticleInit {
                    position: Vec3::from(s.position),
                    velocity: Vec3::from(s.velocity),
                    angular_velocity: Vec3::zeros(),
                    radius: l.radius,
                    density: f.materials[material].density,
                    material,
                },
            );
            origins.push(format!("lattice[{k}] sphere {n}"));
        }
    }
    if particles.is_empty() {
        return Err(CaseError::new(
            path,
            "particle",
            "expected at least one [[particle]] or [[lattice]]",
        ));
    }

    // Walls: contact partners after the materials.
    let mut walls = Vec::new();
    let mut compliances: Vec<Option<f64>> = f
        .materials
        .iter()
        .map(|m| {
            engine::material::Material {
                name: m.name.clone(),
                density: m.density,
                youngs_modulus: m.youngs_modulus,
                poisson_ratio: m.poisson_ratio,
            }
            .compliance()
        })
        .collect();
    if dimension == Dimension::Two {
        for (i, origin) in origins.iter().enumerate() {
            let (x, v, w) = (
                particles.position[i],
                particles.velocity[i],
                particles.angular_velocity[i],
            );
            if x.y != 0.0 || v.y != 0.0 || w.x != 0.0 || w.z != 0.0 {
                return Err(CaseError::new(
                    path,
                    origin.clone(),
                    "expected a disc in the x–z plane: y = 0, no y velocity, and spin about y only",
                ));
            }
        }
    }
    for (k, w) in f.walls.iter().enumerate() {
        let point = match (&w.point, &packing) {
            (Some(p), _) => finite3(case, &format!("wall[{k}].point"), p)?,
            (None, Some(packing)) => match packing.walls.iter().find(|p| p.name == w.name) {
                Some(p) => Vec3::from(p.point),
                None => {
                    return Err(CaseError::new(
                        path,
                        format!("wall[{k}].point"),
                        format!("missing, and the packing has no wall named `{}`", w.name),
                    ))
                }
            },
            (None, None) => {
                return Err(CaseError::new(
                    path,
                    format!("wall[{k}].point"),
                    "missing: expected a point on the plane in m (or a [packing] that has it)",
                ))
            }
        };
        let normal = finite3(case, &format!("wall[{k}].normal"), &w.normal)?;
        let partner = f.materials.len() + k;
        let mut wall = PlaneWall::new(&w.name, point, normal, partner).ok_or_else(|| {
            CaseError::new(
                path,
                format!("wall[{k}].normal"),
                "expected a non-zero normal",
            )
        })?;
        compliances.push(match &w.material {
            None => Some(0.0),
            Some(name) => compliances[lookup(format!("wall[{k}].material"), name)?],
        });
        if dimension == Dimension::Two && wall.normal.y != 0.0 {
            return Err(CaseError::new(
                path,
                format!("wall[{k}].normal"),
                "expected a normal in the x–z plane in 2D",
            ));
        }
        wall.frictionless = w.frictionless;
        walls.push(wall);
    }
    let wall_controls = wall_controls(case, &walls, dimension)?;

    let bodies = (particles.len(), walls.len());
    let bodies_ok = match f.case.kind {
        CaseKind::Collision => bodies == (2, 0) || bodies == (1, 1),
        CaseKind::Loop => bodies == (2, 0),
        CaseKind::Motion => bodies == (1, 1),
        CaseKind::Bulk | CaseKind::Biaxial => true,
    };
    if !bodies_ok {
        let expected = match f.case.kind {
            CaseKind::Collision => "two particles, or one particle and one wall",
            CaseKind::Loop => "two particles and no wall",
            _ => "one particle and one wall",
        };
        return Err(CaseError::new(
            path,
            "case.kind",
            format!(
                "a {} case needs {expected}; got {} particles and {} walls",
                f.case.kind.as_str(),
                bodies.0,
                bodies.1
            ),
        ));
    }
    match (f.case.kind, &f.overlap_loop, &f.motion) {
        (CaseKind::Loop, None, _) => {
            return Err(CaseError::new(
                path,
                "loop",
                "a loop case needs a [loop] path",
            ))
        }
        (CaseKind::Motion, _, None) => {
            return Err(CaseError::new(
                path,
                "motion",
                "a motion case needs [motion] expect",
            ))
        }
        (k, Some(_), _) if k != CaseKind::Loop => {
            return Err(CaseError::new(
                path,
                "loop",
                "only a loop case takes a [loop] path",
            ))
        }
        (k, _, Some(_)) if k != CaseKind::Motion => {
            return Err(CaseError::new(
                path,
                "motion",
                "only a motion case takes [motion]",
            ))
        }
        _ => {}
    }
    if let Some(l) = &f.overlap_loop {
        if l.path.len() < 2 {
            return Err(CaseError::new(
                path,
                "loop.path",
                "expected at least two [t, δ] points",
            ));
        }
        for (k, w) in l.path.windows(2).enumerate() {
            if !(w[1][0] > w[0][0]) || w.iter().any(|p| !p[1].is_finite()) {
                return Err(CaseError::new(
                    path,
                    format!("loop.path[{}]", k + 1),
                    "expected finite points with strictly increasing times",
                ));
            }
        }
    }

    check_initial_overlaps(case, &particles, &walls, &origins)?;

    if f.case.kind == CaseKind::Biaxial {
        check_biaxial_box(case, &walls, &wall_controls, dimension)?;
    }

    let steps = (f.time.duration / f.time.dt).round() as u64;
    let scene = Scene {
        particles,
        walls,
        wall_controls,
        dimension,
        compliances,
        gravity,
        dt: f.time.dt,
        steps,
        law,
        skin: f.scene.skin,
        max_overlap_fraction: f.scene.max_overlap_fraction,
        integrator: match f.time.integrator {
            Integrator::VelocityVerlet => IntegratorKind::VelocityVerlet,
            Integrator::SymplecticEuler => IntegratorKind::SymplecticEuler,
            Integrator::Gear => IntegratorKind::Gear,
        },
        precision: match f.time.precision {
            super::schema::PrecisionSpec::F64 => engine::real::Precision::F64,
            super::schema::PrecisionSpec::F32 => engine::real::Precision::F32,
        },
    };
    let advice =
        timestep::advise(&scene).map_err(|e| CaseError::new(path, "contact", e.to_string()))?;
    if let Some(a) = advice {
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
    })
}

/// Rejects initial overlaps beyond the tolerance, between particles (through the cell list)
/// and against walls.
fn check_initial_overlaps(
    case: &Case,
    particles: &ParticleState,
    walls: &[PlaneWall],
    origins: &[String],
) -> Result<(), CaseError> {
    let tol = case.file.scene.initial_overlap_tolerance;
    let mut list = NeighborList::new(0.0);
    list.build(&particles.position, &particles.radius);
    let (x, r) = (&particles.position, &particles.radius);
    for [a, b] in &list.pairs {
        let (a, b) = (*a as usize, *b as usize);
        let overlap = r[a] + r[b] - (x[b] - x[a]).norm();
        let smaller = r[a].min(r[b]);
        if overlap > tol * smaller {
            return Err(CaseError::new(
                &case.path,
                origins[b].clone(),
                format!(
                    "initial overlap with {} is {:.4e} m = {:.4} of the smaller radius, expected \
                     at most scene.initial_overlap_tolerance = {tol}",
                    origins[a],
                    overlap,
                    overlap / smaller
                ),
            ));
        }
    }
    for (i, xi) in x.iter().enumerate() {
        for (k, w) in walls.iter().enumerate() {
            let overlap = r[i] - w.distance(xi);
            if overlap > tol * r[i] {
                return Err(CaseError::new(
                    &case.path,
                    origins[i].clone(),
                    format!(
                        "initial overlap with wall[{k}] `{}` is {:.4e} m = {:.4} of the radius, \
                         expected at most scene.initial_overlap_tolerance = {tol}",
                        w.name,
                        overlap,
                        overlap / r[i]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A packing file named by a case, relative to the case file's directory.
pub fn packing_path(case: &Case, file: &str) -> std::path::PathBuf {
    case.path
        .parent()
        .unwrap_or(std::path::Path::new("."))
        .join(file)
}

/// The index of the wall opposite wall k: the one whose normal is antiparallel to k's.
pub fn opposite_wall(walls: &[PlaneWall], k: usize) -> Option<usize> {
    walls
        .iter()
        .position(|w| (w.normal + walls[k].normal).norm() < 1e-9)
}

/// The pairs of opposite walls across the box's other in-plane axes: what the area of a face
/// normal to `axis` spans.
pub fn face_spans(
    walls: &[PlaneWall],
    axis: usize,
    dimension: Dimension,
) -> Option<Vec<[usize; 2]>> {
    let mut pairs = Vec::new();
    for other in 0..3 {
        if other == axis || (dimension == Dimension::Two && other == 1) {
            continue;
        }
        let low = walls
            .iter()
            .position(|w| w.axis() == Some(other) && w.normal[other] > 0.0)?;
        let high = walls
            .iter()
            .position(|w| w.axis() == Some(other) && w.normal[other] < 0.0)?;
        pairs.push([low, high]);
    }
    Some(pairs)
}

/// The engine's wall controls from the case's `control` tables.
fn wall_controls(
    case: &Case,
    walls: &[PlaneWall],
    dimension: Dimension,
) -> Result<Vec<WallControl>, CaseError> {
    let f = &case.file;
    let path = &case.path;
    let mut out = Vec::new();
    for (k, w) in f.walls.iter().enumerate() {
        let field = format!("wall[{k}].control");
        let control = match &w.control {
            WallControlSpec::Fixed => WallControl::Fixed,
            WallControlSpec::Strain {
                profile,
                strain,
                displacement,
                duration,
            } => {
                let duration = duration.unwrap_or(f.time.duration);
                positive(
                    case,
                    &format!("{field}.duration"),
                    duration,
                    "duration in s",
                )?;
                let displacement = match (strain, displacement) {
                    (Some(e), None) => {
                        let Some(o) = opposite_wall(walls, k) else {
                            return Err(CaseError::new(
                                path,
                                format!("{field}.strain"),
                                "a strain needs an opposite wall (antiparallel normal) to measure                                  the distance; give `displacement` in m instead",
                            ));
                        };
                        let span = (walls[o].point - walls[k].point).dot(&walls[k].normal);
                        e * span
                    }
                    (None, Some(d)) => *d,
                    _ => {
                        return Err(CaseError::new(
                            path,
                            field,
                            "expected exactly one of `strain` and `displacement`",
                        ))
                    }
                };
                if !displacement.is_finite() {
                    return Err(CaseError::new(
                        path,
                        field,
                        "expected a finite displacement",
                    ));
                }
                WallControl::Prescribed(match profile {
                    StrainProfile::Cosine => WallMotion::Cosine {
                        displacement,
                        duration,
                    },
                    StrainProfile::Ramp => WallMotion::Ramp {
                        velocity: displacement / duration,
                        duration,
                    },
                })
            }
            WallControlSpec::Stress {
                pressure,
                pressure_end,
                ramp,
                mass,
                damping,
            } => {
                non_negative(
                    case,
                    &format!("{field}.pressure"),
                    *pressure,
                    "pressure in Pa",
                )?;
                positive(case, &format!("{field}.mass"), *mass, "wall mass in kg")?;
                non_negative(
                    case,
                    &format!("{field}.damping"),
                    *damping,
                    "damping in kg/s",
                )?;
                let pressure = match (pressure_end, ramp) {
                    (None, None) => Pressure::Constant(*pressure),
                    (Some(to), Some(t)) => {
                        positive(case, &format!("{field}.ramp"), *t, "ramp time in s")?;
                        Pressure::Ramp {
                            from: *pressure,
                            to: *to,
                            duration: *t,
                        }
                    }
                    _ => {
                        return Err(CaseError::new(
                            path,
                            field,
                            "expected both `pressure_end` and `ramp`, or neither",
                        ))
                    }
                };
                let spans = walls[k].axis()
                    .and_then(|a| face_spans(walls, a, dimension))
                    .ok_or_else(|| {
                        CaseError::new(
                            path,
                            field.clone(),
                            "a stress-controlled wall needs an axis-aligned normal and a pair of                              opposite axis-aligned walls across each other box axis, to measure                              the area the pressure acts on",
                        )
                    })?;
                WallControl::Stress(StressControl {
                    pressure,
                    mass: *mass,
                    damping: *damping,
                    area: WallArea::Spans {
                        pairs: spans,
                        depth: 1.0,
                    },
                })
            }
        };
        out.push(control);
    }
    Ok(out)
}

/// A biaxial case needs a closed axis-aligned box (4 walls in 2D, 6 in 3D) with one
/// strain-controlled wall and at least one stress-controlled wall on another axis.
fn check_biaxial_box(
    case: &Case,
    walls: &[PlaneWall],
    controls: &[WallControl],
    dimension: Dimension,
) -> Result<(), CaseError> {
    let wanted = if dimension == Dimension::Two { 4 } else { 6 };
    let closed = walls.len() == wanted
        && (0..walls.len()).all(|k| walls[k].axis().is_some())
        && face_spans(walls, 3, dimension).is_some();
    if !closed {
        return Err(CaseError::new(
            &case.path,
            "wall",
            format!(
                "a biaxial case needs a closed box of {wanted} axis-aligned walls, got {} walls",
                walls.len()
            ),
        ));
    }
    let strain = controls
        .iter()
        .filter(|c| matches!(c, WallControl::Prescribed(_)))
        .count();
    let stress = controls
        .iter()
        .filter(|c| matches!(c, WallControl::Stress(_)))
        .count();
    if strain != 1 || stress == 0 {
        return Err(CaseError::new(
            &case.path,
            "wall",
            format!(
                "a biaxial case needs one strain-controlled wall (the axial one) and at least one                  stress-controlled wall; got {strain} and {stress}"
            ),
        ));
    }
    Ok(())
}
