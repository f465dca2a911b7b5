//! The shape of a `[[wall]]`: the fields each shape takes, each checked with a one-line error,
//! and the engine's wall.
//!
//! | shape | takes | |
//! |---|---|---|
//! | `plane` (default) | `normal` | the infinite plane through `point` |
//! | `rectangle` | `normal`, `edge`, `size` | centred on `point`; both faces, its edges and corners |
//! | `cylinder` | `axis`, `radius`, `span` (optional) | about the axis through `point`; both sides |
//!
//! Only the kinds `collision` and `bulk` take the shapes other than the plane: the others measure
//! against planes (a box's faces, a stress-controlled wall). In 2D (discs in the x–z plane) a plane's and a rectangle's normal and a rectangle's edge lie
//! in that plane, and a cylinder's axis is y: a circle.

use super::{finite3, positive};
use crate::case::load::{Case, CaseError};
use crate::case::schema::{CaseKind, WallShapeKind, WallSpec};
use engine::dimension::Dimension;
use engine::wall::Wall;
use engine::Vec3;

/// The engine's wall k of `spec` at `point`.
pub(super) fn wall(
    case: &Case,
    k: usize,
    spec: &WallSpec,
    point: Vec3,
    partner: usize,
    dimension: Dimension,
) -> Result<Wall, CaseError> {
    let field = |name: &str| format!("wall[{k}].{name}");
    let err = |name: &str, says: String| CaseError::new(&case.path, field(name), says);
    let shape = spec.shape;
    let word = match shape {
        WallShapeKind::Plane => "plane",
        WallShapeKind::Rectangle => "rectangle",
        WallShapeKind::Cylinder => "cylinder",
    };
    let given = [
        (
            "normal",
            spec.normal.is_some(),
            shape != WallShapeKind::Cylinder,
        ),
        (
            "edge",
            spec.edge.is_some(),
            shape == WallShapeKind::Rectangle,
        ),
        (
            "size",
            spec.size.is_some(),
            shape == WallShapeKind::Rectangle,
        ),
        (
            "axis",
            spec.axis.is_some(),
            shape == WallShapeKind::Cylinder,
        ),
        (
            "radius",
            spec.radius.is_some(),
            shape == WallShapeKind::Cylinder,
        ),
        (
            "span",
            spec.span.is_some(),
            shape == WallShapeKind::Cylinder,
        ),
    ];
    let kind = case.file.case.kind;
    if shape != WallShapeKind::Plane && !matches!(kind, CaseKind::Collision | CaseKind::Bulk) {
        return Err(err(
            "shape",
            format!(
                "a {word} wall is taken by kind = \"collision\" or \"bulk\" (the other kinds \
                 measure against planes)"
            ),
        ));
    }
    for (name, is_given, belongs) in given {
        if is_given && !belongs {
            return Err(err(
                name,
                format!("`{name}` does not belong to shape = \"{word}\""),
            ));
        }
    }
    let vector = |name: &str, v: Option<&[f64; 3]>, what: &str| -> Result<Vec3, CaseError> {
        let v = v.ok_or_else(|| {
            err(
                name,
                format!("missing: shape = \"{word}\" needs its {what}"),
            )
        })?;
        let v = finite3(case, &field(name), v)?;
        if v.norm() > 0.0 {
            Ok(v)
        } else {
            Err(err(name, format!("expected a non-zero {what}")))
        }
    };
    let in_plane_2d = |name: &str, v: &Vec3| {
        if dimension == Dimension::Two && v.y != 0.0 {
            Err(err(
                name,
                "expected a direction in the x–z plane in 2D".into(),
            ))
        } else {
            Ok(())
        }
    };
    let wall = match shape {
        WallShapeKind::Plane | WallShapeKind::Rectangle => {
            let normal = vector("normal", spec.normal.as_ref(), "normal")?;
            in_plane_2d("normal", &normal)?;
            if shape == WallShapeKind::Plane {
                Wall::new(&spec.name, point, normal, partner)
            } else {
                let edge = vector("edge", spec.edge.as_ref(), "edge direction")?;
                in_plane_2d("edge", &edge)?;
                let size = spec.size.ok_or_else(|| {
                    err(
                        "size",
                        "missing: a rectangle needs its two side lengths in m".into(),
                    )
                })?;
                for (i, s) in size.iter().enumerate() {
                    positive(case, &field(&format!("size[{i}]")), *s, "side length in m")?;
                }
                let half = [0.5 * size[0], 0.5 * size[1]];
                let wall = Wall::rectangle(&spec.name, point, normal, edge, half, partner);
                if wall.is_none() {
                    return Err(err("edge", "expected an edge not along the normal".into()));
                }
                wall
            }
        }
        WallShapeKind::Cylinder => {
            let axis = vector("axis", spec.axis.as_ref(), "axis direction")?;
            if dimension == Dimension::Two && (axis.x != 0.0 || axis.z != 0.0) {
                return Err(err(
                    "axis",
                    "expected the y axis in 2D (a cylinder across the discs' x–z plane)".into(),
                ));
            }
            let radius = spec
                .radius
                .ok_or_else(|| err("radius", "missing: a cylinder needs its radius in m".into()))?;
            positive(case, &field("radius"), radius, "radius in m")?;
            let span = spec.span.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
            if spec.span.is_some() && !(span.iter().all(|s| s.is_finite()) && span[0] < span[1]) {
                return Err(err(
                    "span",
                    format!("expected [from, to] in m along the axis with from < to, got {span:?}"),
                ));
            }
            Wall::cylinder(&spec.name, point, axis, radius, span, partner)
        }
    };
    wall.ok_or_else(|| err("normal", "expected a non-zero normal".into()))
}
