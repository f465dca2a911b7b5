//! The particles of a case: a packing file, single particles and lattices, and the check of
//! their initial overlaps.

use super::{finite3, positive, Materials};
use crate::case::lattice;
use crate::case::load::{Case, CaseError};
use crate::case::packing::Packing;
use engine::boundary::PeriodicBox;
use engine::dimension::Dimension;
use engine::neighbor::CellList;
use engine::state::{ParticleInit, ParticleState};
use engine::wall::Wall;
use engine::Vec3;

/// The particles of a case, where each came from (`particle[3]`, `lattice[0] sphere 17`), and
/// the packing they were read from.
pub(super) struct Particles {
    pub state: ParticleState,
    pub origins: Vec<String>,
    pub packing: Option<Packing>,
}

/// Reads and checks every particle of the case.
pub(super) fn build(
    case: &Case,
    materials: &Materials<'_>,
    dimension: Dimension,
    domain: Option<&PeriodicBox>,
) -> Result<Particles, CaseError> {
    let f = &case.file;
    let path = &case.path;
    let lookup = |field: String, name: &str| materials.lookup(field, name);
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
        let in_lattice = l
            .count
            .iter()
            .try_fold(1u64, |n, c| n.checked_mul(*c as u64));
        let total = in_lattice.and_then(|n| n.checked_add(particles.len() as u64));
        if total.is_none_or(|n| n > f.scene.max_particles) {
            return Err(CaseError::new(
                path,
                format!("lattice[{k}].count"),
                format!(
                    "expected at most {} particles in all (scene.max_particles), got {} from {:?}; \
                     raise [scene] max_particles if you mean it",
                    f.scene.max_particles,
                    in_lattice.map_or("2^64 or more".to_string(), |n| n.to_string()),
                    l.count
                ),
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
            let mut velocity = Vec3::from(s.velocity);
            // A lattice of discs moves in their plane: the jitter's y component is dropped.
            if dimension == Dimension::Two {
                velocity.y = 0.0;
            }
            push(
                &mut particles,
                ParticleInit {
                    position: Vec3::from(s.position),
                    velocity,
                    angular_velocity: Vec3::zeros(),
                    radius: l.radius,
                    density: f.materials[material].density,
                    material,
                },
            );
            origins.push(format!("lattice[{k}] sphere {n}"));
        }
    }
    if let Some(g) = &f.gas {
        super::periodic::check_gas(case)?;
        let material = lookup("gas.material".into(), &g.material)?;
        let small = match &g.small_material {
            Some(name) => lookup("gas.small_material".into(), name)?,
            None => material,
        };
        let domain = super::periodic::gas_domain(case, domain, dimension)?;
        let total = (particles.len() as u64).saturating_add(g.count as u64);
        if total > f.scene.max_particles {
            return Err(CaseError::new(
                path,
                "gas.count",
                format!(
                    "expected at most {} particles in all (scene.max_particles), got {total}",
                    f.scene.max_particles
                ),
            ));
        }
        let inertia_per_mass = match dimension {
            Dimension::Two => 0.5 * g.radius * g.radius,
            Dimension::Three => 0.4 * g.radius * g.radius,
        };
        let gas = crate::case::gas::generate(g, &domain, dimension, inertia_per_mass)
            .map_err(|e| CaseError::new(path, "gas", e))?;
        for (n, p) in gas.into_iter().enumerate() {
            let kind = if n % 2 == 1 { small } else { material };
            push(
                &mut particles,
                ParticleInit {
                    position: p.position,
                    velocity: p.velocity,
                    // r/r_n times the large particles' spin: the same spin temperature.
                    angular_velocity: p.angular_velocity * (g.radius / g.radius_of(n)),
                    radius: g.radius_of(n),
                    density: f.materials[kind].density,
                    material: kind,
                },
            );
            origins.push(format!("gas particle {n}"));
        }
    }
    if particles.is_empty() {
        return Err(CaseError::new(
            path,
            "particle",
            "expected at least one [[particle]], [[lattice]] or [gas]",
        ));
    }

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
    Ok(Particles {
        state: particles,
        origins,
        packing,
    })
}

/// Rejects initial overlaps beyond the tolerance, between particles (through the cell list)
/// and against walls.
pub(super) fn check_initial_overlaps(
    case: &Case,
    particles: &ParticleState,
    walls: &[Wall],
    origins: &[String],
    domain: Option<&PeriodicBox>,
) -> Result<(), CaseError> {
    let tol = case.file.scene.initial_overlap_tolerance;
    let (x, r) = (&particles.position, &particles.radius);
    // Cells scanned particle by particle, stopping at the first overlap: a case whose particles
    // all overlap (a radius far past the spacing) fails at once instead of listing n² pairs.
    let mut cells = CellList::default();
    let r_max = r.iter().copied().fold(0.0, f64::max);
    cells.build(x, 2.0 * r_max, domain);
    for b in 0..x.len() {
        let mut first: Option<(usize, f64)> = None;
        cells.for_each_near(&x[b], |items| {
            for &a in items {
                let a = a as usize;
                if a >= b || first.is_some_and(|(f, _)| f < a) {
                    continue;
                }
                let d = domain.map_or(x[b] - x[a], |p| p.separation(&x[a], &x[b]));
                let overlap = r[a] + r[b] - d.norm();
                if overlap > tol * r[a].min(r[b]) {
                    first = Some((a, overlap));
                }
            }
        });
        if let Some((a, overlap)) = first {
            let smaller = r[a].min(r[b]);
            return Err(CaseError::new(
                &case.path,
                origins[b].clone(),
                format!(
                    "initial overlap with {} is {:.4e} m = {} of the smaller radius, expected \
                     at most scene.initial_overlap_tolerance = {tol}",
                    origins[a],
                    overlap,
                    ratio(overlap / smaller)
                ),
            ));
        }
    }
    for (i, xi) in x.iter().enumerate() {
        for (k, w) in walls.iter().enumerate() {
            let overlap = r[i] - w.nearest(xi).distance;
            if overlap > tol * r[i] {
                return Err(CaseError::new(
                    &case.path,
                    origins[i].clone(),
                    format!(
                        "initial overlap with wall[{k}] `{}` is {:.4e} m = {} of the radius, \
                         expected at most scene.initial_overlap_tolerance = {tol}",
                        w.name,
                        overlap,
                        ratio(overlap / r[i])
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

/// A ratio as people write it: 0.0123, 2.5, or 3.1e+12 when it is huge.
fn ratio(x: f64) -> String {
    if x.abs() < 1e6 {
        format!("{x:.4}")
    } else {
        format!("{x:.4e}")
    }
}
