//! The walls of a case: planes and the simple shapes ([`super::wall_shapes`]), their
//! materials, how they move (planes only), and the closed box of a biaxial case.

use super::{finite3, non_negative, positive, Materials};
use crate::case::load::{Case, CaseError};
use crate::case::packing::Packing;
use crate::case::schema::{StrainProfile, WallControlSpec, WaveSpec};
use engine::dimension::Dimension;
use engine::material::Elastic;
use engine::wall::{Pressure, StressControl, Wall, WallArea, WallControl, WallMotion};
use engine::Vec3;

/// The walls, and the elastic constants of every contact partner: the materials, then one
/// per wall (rigid, or the wall's material).
pub(super) fn build(
    case: &Case,
    materials: &Materials<'_>,
    packing: Option<&Packing>,
    dimension: Dimension,
) -> Result<(Vec<Wall>, Vec<Option<Elastic>>), CaseError> {
    let f = &case.file;
    let path = &case.path;
    let lookup = |field: String, name: &str| materials.lookup(field, name);
    let mut walls = Vec::new();
    let mut elastic = materials.elastic();
    for (k, w) in f.walls.iter().enumerate() {
        let point = match (&w.point, packing) {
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
        let partner = f.materials.len() + k;
        let mut wall = super::wall_shapes::wall(case, k, w, point, partner, dimension)?;
        elastic.push(match &w.material {
            None => Some(Elastic::RIGID),
            Some(name) => elastic[lookup(format!("wall[{k}].material"), name)?],
        });
        wall.frictionless = w.frictionless;
        wall.reduced_radius_factor = f.scene.wall_reduced_radius.factor();
        walls.push(wall);
    }
    Ok((walls, elastic))
}

/// The index of the plane opposite wall k: the one whose normal is antiparallel to k's.
pub fn opposite_wall(walls: &[Wall], k: usize) -> Option<usize> {
    walls
        .iter()
        .position(|w| w.is_plane() && (w.normal + walls[k].normal).norm() < 1e-9)
}

/// The pairs of opposite walls across the box's other in-plane axes: what the area of a face
/// normal to `axis` spans.
pub fn face_spans(walls: &[Wall], axis: usize, dimension: Dimension) -> Option<Vec<[usize; 2]>> {
    let mut pairs = Vec::new();
    for other in 0..3 {
        if other == axis || (dimension == Dimension::Two && other == 1) {
            continue;
        }
        let low = walls
            .iter()
            .position(|w| w.is_plane() && w.axis() == Some(other) && w.normal[other] > 0.0)?;
        let high = walls
            .iter()
            .position(|w| w.is_plane() && w.axis() == Some(other) && w.normal[other] < 0.0)?;
        pairs.push([low, high]);
    }
    Some(pairs)
}

/// The engine's wall controls from the case's `control` tables.
pub(super) fn controls(
    case: &Case,
    walls: &[Wall],
    dimension: Dimension,
) -> Result<Vec<WallControl>, CaseError> {
    let f = &case.file;
    f.walls
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let field = format!("wall[{k}].control");
            control(
                case,
                walls,
                dimension,
                k,
                &w.control,
                field,
                f.time.duration,
            )
        })
        .collect()
}

/// The control of wall k from its table (`field` names it in errors); a strain's profile runs
/// over `default_duration` unless the table gives its own.
pub(super) fn control(
    case: &Case,
    walls: &[Wall],
    dimension: Dimension,
    k: usize,
    spec: &WallControlSpec,
    field: String,
    default_duration: f64,
) -> Result<WallControl, CaseError> {
    let path = &case.path;
    if !walls[k].is_plane() && *spec != WallControlSpec::Fixed {
        return Err(CaseError::new(
            path,
            field,
            format!(
                "wall `{}` is a rectangle or a cylinder, which stay fixed: only a plane wall \
                 moves (a moving shape is a [[mesh]] with a velocity)",
                walls[k].name
            ),
        ));
    }
    let control = match spec {
        WallControlSpec::Fixed => WallControl::Fixed,
        WallControlSpec::Strain {
            profile,
            strain,
            displacement,
            duration,
            amplitude,
            period,
            cycles,
            wave,
        } => {
            if *profile == StrainProfile::Cyclic && duration.is_none() {
                return Err(CaseError::new(
                    path,
                    format!("{field}.duration"),
                    "`profile = \"cyclic\"` needs `duration`, the time of the ramp to the cycles' low point in s",
                ));
            }
            let duration = duration.unwrap_or(default_duration);
            positive(
                case,
                &format!("{field}.duration"),
                duration,
                "duration in s",
            )?;
            let cyclic = [
                amplitude.is_some(),
                period.is_some(),
                cycles.is_some(),
                wave.is_some(),
            ];
            if *profile != StrainProfile::Cyclic {
                if let Some(k) = cyclic.iter().position(|&given| given) {
                    let name = ["amplitude", "period", "cycles", "wave"][k];
                    return Err(CaseError::new(
                        path,
                        format!("{field}.{name}"),
                        format!("`{name}` belongs to `profile = \"cyclic\"` only"),
                    ));
                }
            }
            let mut span = None;
            let displacement = match (strain, displacement) {
                (Some(e), None) => {
                    let Some(o) = opposite_wall(walls, k) else {
                        return Err(CaseError::new(
                            path,
                            format!("{field}.strain"),
                            "a strain needs an opposite wall (antiparallel normal) to measure the distance; give `displacement` in m instead",
                        ));
                    };
                    // A strain of 1 brings the wall onto the opposite one: the particles would
                    // be crushed, and the run then fails blaming the time step.
                    if !(*e < 1.0 && e.is_finite()) {
                        return Err(CaseError::new(
                            path,
                            format!("{field}.strain"),
                            format!(
                                "expected a strain below 1 (1 brings the wall onto the opposite \
                                 one), got {e}"
                            ),
                        ));
                    }
                    let d = (walls[o].point - walls[k].point).dot(&walls[k].normal);
                    span = Some(d);
                    e * d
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
                StrainProfile::Cyclic => WallMotion::Cyclic(cycles_of(
                    case,
                    &field,
                    true,
                    displacement,
                    span,
                    duration,
                    amplitude,
                    period,
                    cycles,
                    wave,
                )?),
            })
        }
        WallControlSpec::Stress {
            pressure,
            pressure_end,
            ramp,
            mass,
            damping,
            amplitude,
            period,
            cycles,
            wave,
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
            let cyclic = [amplitude.is_some(), period.is_some(), cycles.is_some()];
            let pressure = match (pressure_end, ramp) {
                _ if cyclic.contains(&true) => {
                    let mean = pressure_end.ok_or_else(|| {
                        CaseError::new(
                            path,
                            format!("{field}.pressure_end"),
                            "cyclic pressure needs `pressure_end`, the cycles' mean pressure in Pa",
                        )
                    })?;
                    let ramp = ramp.ok_or_else(|| {
                        CaseError::new(
                            path,
                            format!("{field}.ramp"),
                            "cyclic pressure needs `ramp`, the time of the ramp to the cycles' low point in s",
                        )
                    })?;
                    positive(case, &format!("{field}.ramp"), ramp, "ramp time in s")?;
                    let mut c = cycles_of(
                        case, &field, false, mean, None, ramp, amplitude, period, cycles, wave,
                    )?;
                    if c.low <= 0.0 {
                        return Err(CaseError::new(
                            path,
                            format!("{field}.amplitude"),
                            format!(
                                "expected `amplitude` below `pressure_end` (at the low point the \
                                 wall would let go of the particles), got {} >= {mean}",
                                c.amplitude
                            ),
                        ));
                    }
                    // The program runs from the start pressure.
                    c.low -= *pressure;
                    Pressure::Cyclic {
                        from: *pressure,
                        cycles: c,
                    }
                }
                _ if wave.is_some() => {
                    return Err(CaseError::new(
                        path,
                        format!("{field}.wave"),
                        "`wave` belongs to a cyclic pressure (with `amplitude`, `period`, `cycles`) only",
                    ))
                }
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
                        "a stress-controlled wall needs an axis-aligned normal and a pair of opposite axis-aligned walls across each other box axis, to measure the area the pressure acts on",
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
    Ok(control)
}

/// A biaxial case needs a closed axis-aligned box (4 walls in 2D, 6 in 3D) with one
/// strain-controlled wall and at least one stress-controlled wall on another axis.
pub(super) fn check_biaxial_box(
    case: &Case,
    walls: &[Wall],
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
    let count = |want: fn(&WallControl) -> bool| controls.iter().filter(|c| want(c)).count();
    let strain = count(|c| matches!(c, WallControl::Prescribed(_)));
    let stress = count(|c| matches!(c, WallControl::Stress(_)));
    let cycled = count(WallControl::cycles_pressure);
    let strain_axial = strain == 1 && stress > 0 && cycled == 0;
    let stress_axial = strain == 0 && cycled == 1 && stress > 1;
    if !(strain_axial || stress_axial) {
        return Err(CaseError::new(
            &case.path,
            "wall",
            format!(
                "a biaxial case needs one strain-controlled wall (the axial one) and at least one stress-controlled wall, or (a cyclic case) one wall of cycled pressure (the axial one) and at least one other stress-controlled wall; got {strain} strain- and {stress} stress-controlled walls, {cycled} of cycled pressure"
            ),
        ));
    }
    Ok(())
}

/// A cyclic case's axial wall is cycled, and only a cyclic case's.
pub(super) fn check_cyclic(case: &Case, controls: &[WallControl]) -> Result<(), CaseError> {
    let cyclic = case.file.case.kind == crate::case::CaseKind::Cyclic;
    for (k, c) in controls.iter().enumerate() {
        if c.cycles_pressure() && !cyclic {
            return Err(CaseError::new(
                &case.path,
                format!("wall[{k}].control.amplitude"),
                "a cyclic pressure needs `kind = \"cyclic\"` (a biaxial case measures one monotonic loading)",
            ));
        }
        if let WallControl::Prescribed(m) = c {
            let cycled = matches!(m, WallMotion::Cyclic(_));
            if cycled != cyclic {
                let what = if cyclic {
                    "expected `profile = \"cyclic\"` on the strain-controlled wall of a cyclic case"
                } else {
                    "`profile = \"cyclic\"` needs `kind = \"cyclic\"` (a biaxial case measures one monotonic loading)"
                };
                return Err(CaseError::new(
                    &case.path,
                    format!("wall[{k}].control.profile"),
                    what,
                ));
            }
        }
    }
    Ok(())
}

/// The cycles of a strain-controlled wall (`mean_is_strain`): the mean `displacement` [m] (a
/// strain times `span` when the case gave a strain, so the amplitude is of the same unit), the
/// ramp's `duration`, and the cycles' amplitude, period, count and wave; or of a cycled
/// pressure, the mean in Pa.
#[allow(clippy::too_many_arguments)]
fn cycles_of(
    case: &Case,
    field: &str,
    mean_is_strain: bool,
    mean: f64,
    span: Option<f64>,
    ramp: f64,
    amplitude: &Option<f64>,
    period: &Option<f64>,
    cycles: &Option<u32>,
    wave: &Option<WaveSpec>,
) -> Result<engine::wall::Cycles, CaseError> {
    // A strain's cycles come from its profile, a pressure's from its cycle fields.
    let label = if mean_is_strain {
        "`profile = \"cyclic\"`"
    } else {
        "a cyclic pressure"
    };
    let need = |name: &str, what: &str| {
        CaseError::new(
            &case.path,
            format!("{field}.{name}"),
            format!("{label} needs `{name}`, {what}"),
        )
    };
    let amplitude = amplitude.ok_or_else(|| need("amplitude", "the half swing about the mean"))?;
    let period = period.ok_or_else(|| need("period", "the length of one cycle in s"))?;
    let cycles = cycles.ok_or_else(|| need("cycles", "the number of cycles (1 or more)"))?;
    positive(
        case,
        &format!("{field}.amplitude"),
        amplitude,
        "amplitude, in the mean's unit",
    )?;
    positive(case, &format!("{field}.period"), period, "period in s")?;
    if cycles == 0 {
        return Err(CaseError::new(
            &case.path,
            format!("{field}.cycles"),
            "expected 1 or more cycles, got 0",
        ));
    }
    let scale = span.unwrap_or(1.0);
    let amplitude = amplitude * scale;
    if let Some(d) = span {
        // The wall's farthest point must stay short of the opposite wall.
        if (mean.abs() + amplitude) / d >= 1.0 {
            return Err(CaseError::new(
                &case.path,
                format!("{field}.amplitude"),
                format!(
                    "expected |strain| + amplitude below 1 (the wall would reach the opposite \
                     one), got {}",
                    (mean.abs() + amplitude) / d
                ),
            ));
        }
    }
    Ok(engine::wall::Cycles {
        low: mean - amplitude,
        ramp,
        amplitude,
        period,
        cycles,
        wave: match wave.unwrap_or_default() {
            WaveSpec::Cosine => engine::wall::Wave::Cosine,
            WaveSpec::Triangle => engine::wall::Wave::Triangle,
        },
    })
}
