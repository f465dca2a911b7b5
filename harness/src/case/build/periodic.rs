//! `[scene.periodic]`: the box a scene repeats in, and what its particles must satisfy.

use super::positive;
use crate::case::load::{Case, CaseError};
use engine::boundary::PeriodicBox;
use engine::dimension::Dimension;
use engine::state::ParticleState;
use engine::wall::{Wall, WallShape};
use engine::Vec3;

const AXES: [&str; 3] = ["x", "y", "z"];

/// The periodic box of a case, checked: finite [lo, hi] with lo < hi, and no y in 2D.
pub(super) fn domain(case: &Case, dimension: Dimension) -> Result<Option<PeriodicBox>, CaseError> {
    let Some(spec) = case.file.scene.periodic else {
        return Ok(None);
    };
    let (mut lo, mut hi, mut periodic) = (Vec3::zeros(), Vec3::zeros(), [false; 3]);
    for (k, axis) in spec.axes().into_iter().enumerate() {
        let Some([a, b]) = axis else { continue };
        let field = format!("scene.periodic.{}", AXES[k]);
        if dimension == Dimension::Two && k == 1 {
            return Err(CaseError::new(
                &case.path,
                field,
                "expected no y in 2D: discs move in the x–z plane, so only x and z can repeat",
            ));
        }
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(CaseError::new(
                &case.path,
                field,
                format!("expected [lo, hi] in m with lo < hi, got [{a}, {b}]"),
            ));
        }
        (lo[k], hi[k], periodic[k]) = (a, b, true);
    }
    if !periodic.contains(&true) {
        return Err(CaseError::new(
            &case.path,
            "scene.periodic",
            "expected at least one of x, y, z = [lo, hi]",
        ));
    }
    Ok(Some(PeriodicBox::new(lo, hi, periodic)))
}

/// Every particle inside [lo, hi) along the periodic axes, and a box longer than twice the
/// reach of a pair, 2·(2·r_max + skin), along each.
pub(super) fn check(
    case: &Case,
    domain: &PeriodicBox,
    particles: &ParticleState,
    origins: &[String],
) -> Result<(), CaseError> {
    for (i, x) in particles.position.iter().enumerate() {
        for k in (0..3).filter(|&k| domain.periodic[k]) {
            if !(x[k] >= domain.lo[k] && x[k] < domain.hi[k]) {
                return Err(CaseError::new(
                    &case.path,
                    origins[i].clone(),
                    format!(
                        "{} = {} m is outside the periodic box [{}, {}) of scene.periodic.{}",
                        AXES[k], x[k], domain.lo[k], domain.hi[k], AXES[k]
                    ),
                ));
            }
        }
    }
    let r_max = particles.radius.iter().copied().fold(0.0, f64::max);
    let skin = case.file.scene.skin.unwrap_or(0.4 * r_max);
    domain.check_reach(2.0 * r_max + skin).map_err(|e| {
        let axis = (0..3)
            .find(|&k| domain.periodic[k] && !(domain.length(k) > 2.0 * (2.0 * r_max + skin)))
            .map_or("x", |k| AXES[k]);
        CaseError::new(&case.path, format!("scene.periodic.{axis}"), e)
    })
}

/// What a `[gas]` needs: a box periodic along every axis the particles move in.
pub(super) fn gas_domain(
    case: &Case,
    domain: Option<&PeriodicBox>,
    dimension: Dimension,
) -> Result<PeriodicBox, CaseError> {
    let axes: &[usize] = match dimension {
        Dimension::Three => &[0, 1, 2],
        Dimension::Two => &[0, 2],
    };
    match domain {
        Some(b) if axes.iter().all(|&k| b.periodic[k]) => Ok(*b),
        _ => Err(CaseError::new(
            &case.path,
            "gas",
            format!(
                "a gas fills a box periodic along {}: give each in [scene.periodic]",
                axes.iter().map(|&k| AXES[k]).collect::<Vec<_>>().join(", ")
            ),
        )),
    }
}

/// The checks of a `[gas]` table's numbers.
pub(super) fn check_gas(case: &Case) -> Result<(), CaseError> {
    let Some(g) = &case.file.gas else {
        return Ok(());
    };
    positive(case, "gas.radius", g.radius, "radius in m")?;
    positive(
        case,
        "gas.temperature",
        g.temperature,
        "temperature in m²/s²",
    )?;
    if !(g.spin_temperature >= 0.0 && g.spin_temperature.is_finite()) {
        return Err(CaseError::new(
            &case.path,
            "gas.spin_temperature",
            format!(
                "expected a non-negative temperature in m²/s², got {}",
                g.spin_temperature
            ),
        ));
    }
    if let Some(q) = g.size_ratio {
        if !(q >= 1.0 && q.is_finite()) {
            return Err(CaseError::new(
                &case.path,
                "gas.size_ratio",
                format!("expected r_large/r_small, a finite number at least 1, got {q}"),
            ));
        }
    }
    if g.count == 0 || g.count as u64 > case.file.scene.max_particles {
        return Err(CaseError::new(
            &case.path,
            "gas.count",
            format!(
                "expected 1 to {} particles (scene.max_particles), got {}",
                case.file.scene.max_particles, g.count
            ),
        ));
    }
    Ok(())
}

/// No wall across a periodic direction: a plane whose normal has a component along a periodic
/// axis would cut the box that repeats (a floor under a box periodic in x and y is fine); a
/// rectangle cuts every periodic direction, and a cylinder every one but its axis when it is
/// infinite.
pub(super) fn check_walls(
    case: &Case,
    domain: &PeriodicBox,
    walls: &[Wall],
) -> Result<(), CaseError> {
    for (i, w) in walls.iter().enumerate() {
        // A cylinder along a periodic axis repeats with the box (a pipe); across one it is cut.
        let cuts = |k: usize| match w.shape {
            WallShape::Cylinder { span, .. } => {
                span[0].is_finite() || (w.normal[k].abs() - 1.0).abs() > 1e-12
            }
            WallShape::Rectangle { .. } => true,
            WallShape::Plane => w.normal[k].abs() > 1e-12,
        };
        if let Some(k) = (0..3).find(|&k| domain.periodic[k] && cuts(k)) {
            return Err(CaseError::new(
                &case.path,
                format!("wall[{i}].normal"),
                format!(
                    "wall `{}` cuts {}, which is periodic in [scene.periodic]: expected a \
                     plane with no {} component in its normal, or an infinite cylinder along it \
                     (a wall cannot cut a direction that repeats)",
                    w.name, AXES[k], AXES[k]
                ),
            ));
        }
    }
    Ok(())
}
