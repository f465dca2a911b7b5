//! The checks of a `[pile]` and its moving mesh.

use super::{non_negative, positive};
use crate::case::load::{Case, CaseError};
use crate::case::pile;
use crate::case::schema::{PileSpec, Tip};
use engine::state::ParticleState;
use engine::wall::TriangleMesh;
use engine::Vec3;

/// The pile's mesh, its tip `start` above the bed's surface and moving down at `speed`, after
/// the spec's checks.
pub fn mesh(
    case: &Case,
    spec: &PileSpec,
    bed: &ParticleState,
    partner: usize,
) -> Result<TriangleMesh, CaseError> {
    let err =
        |name: &str, message: String| CaseError::new(&case.path, format!("pile.{name}"), message);
    for (name, value, what) in [
        ("width", spec.width, "the box's inner side [m]"),
        ("height", spec.height, "the box's side walls [m]"),
        ("diameter", spec.diameter, "the pile's diameter [m]"),
        ("length", spec.length, "the cylinder's length [m]"),
        ("speed", spec.speed, "the pile's downward speed [m/s]"),
    ] {
        positive(case, &format!("pile.{name}"), value, what)?;
    }
    non_negative(
        case,
        "pile.start",
        spec.start,
        "the tip's height above the bed [m]",
    )?;
    if spec.diameter >= spec.width {
        return Err(err(
            "diameter",
            format!(
                "expected a pile narrower than the box (width {:?} m), got {:?} m",
                spec.width, spec.diameter
            ),
        ));
    }
    if spec.segments < 8 {
        return Err(err(
            "segments",
            format!("expected at least 8, got {}", spec.segments),
        ));
    }
    if spec.tip == Tip::Cone && !(spec.tip_angle > 0.0 && spec.tip_angle < 180.0) {
        return Err(err(
            "tip_angle",
            format!(
                "expected a cone's full apex angle in (0, 180) degrees, got {:?}",
                spec.tip_angle
            ),
        ));
    }
    if bed.is_empty() {
        return Err(err(
            "fill",
            "expected a bed: a [packing] (dembench prepare pours [pile.fill]) or particles".into(),
        ));
    }
    let rows = pile::rows(bed);
    let surface = pile::surface(&rows, spec.width);
    let d = 2.0 * bed.radius.iter().fold(0.0f64, |a, r| a.max(*r));
    let duration = case.file.time.duration;
    let deepest = pile::depth(spec, duration);
    let above_floor = surface - deepest;
    if above_floor < 2.0 * d {
        return Err(err(
            "speed",
            format!(
                "at the run's end ({duration:?} s) the tip would be {above_floor:.3e} m above the floor (bed surface {surface:.4e} m, depth {deepest:.3e} m); expected at least two particle diameters ({:.3e} m): a slower pile or a shorter run",
                2.0 * d
            ),
        ));
    }
    if !(0.0..deepest).contains(&spec.fit_from()) {
        return Err(err(
            "fit_from",
            format!(
                "expected a depth in [0, {deepest:.4e}) m, the tip's depth at the run's end, got {:?} m",
                spec.fit_from()
            ),
        ));
    }
    let tip_z = surface + spec.start;
    let highest = pile::footprint_top(spec, &rows);
    if tip_z <= highest {
        return Err(err(
            "start",
            format!(
                "the tip would start inside the bed: a sphere under it reaches {:.3e} m above the surface ({surface:.4e} m); expected a start above {:.3e} m",
                highest - surface,
                highest - surface
            ),
        ));
    }
    let top = tip_z + pile::tip_height(spec) + spec.length;
    if top - deepest - spec.start < surface + d {
        return Err(err(
            "length",
            format!(
                "the pile would sink into the bed (its top ends {:.3e} m above the surface); expected a length of at least {:.3e} m",
                top - deepest - spec.start - surface,
                deepest + d - pile::tip_height(spec)
            ),
        ));
    }
    if surface + d > spec.height {
        return Err(err(
            "height",
            format!(
                "expected side walls above the bed's surface ({surface:.4e} m) by a particle diameter, got {:?} m",
                spec.height
            ),
        ));
    }
    let mut mesh = TriangleMesh::new("pile", &pile::triangles(spec, tip_z), partner)
        .map_err(|e| err("diameter", e.to_string()))?;
    mesh.velocity = Vec3::new(0.0, 0.0, -spec.speed);
    mesh.frictionless = spec.frictionless;
    Ok(mesh)
}
