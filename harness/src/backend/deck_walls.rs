//! How the peers' decks write a case's walls: an axis-aligned plane, or an infinite
//! axis-aligned cylinder; a finite rectangle and a cylinder of finite span are the engine's
//! only.
//!
//! - LIGGGHTS: `primitive type T xplane|yplane|zplane c` and `xcylinder|ycylinder|zcylinder R c1
//!   c2`, two-sided, with R* = r (`cdata.radi`). Its cylinder's centre is given in the
//!   coordinates (axis + 1) mod 3 and (axis + 2) mod 3 (`primitive_wall_definitions.h`): y z for
//!   x, **z x** for y, x y for z.
//! - LAMMPS: `fix wall/gran … xplane|yplane|zplane lo hi`, and a cylinder as `region cylinder dim
//!   c1 c2 R INF INF side in|out` with `fix wall/gran/region`: c1 c2 are y z for x, x z for y,
//!   x y for z, and the side is where every particle starts. Its cylinder's contact radius is
//!   −2R inside and 2R outside, which moves R* of a Hertz contact (see `lammps.rs`).
//! - YADE: planes only (`Wall`, or a box for moments).

use crate::backend::lammps_family::axis_plane;
use engine::wall::{Wall, WallShape};
use engine::Vec3;

/// A wall as a peer's deck writes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DeckWall {
    /// The plane normal to `axis` at coordinate `c`, its normal along `sign`.
    Plane { axis: usize, c: f64, sign: f64 },
    /// The infinite cylinder along `axis` of `radius` through `point`; `inside` when every
    /// particle starts inside it, `Some(false)` when every one starts outside, `None` when both.
    Cylinder {
        axis: usize,
        point: Vec3,
        radius: f64,
        inside: Option<bool>,
    },
}

/// How a deck writes wall `w` with the particles at `positions`, or why it cannot.
pub fn deck_wall(w: &Wall, positions: &[Vec3]) -> Result<DeckWall, String> {
    match w.shape {
        WallShape::Plane => axis_plane(&w.normal, &w.point)
            .map(|(axis, c, sign)| DeckWall::Plane { axis, c, sign })
            .ok_or_else(|| format!("wall '{}' is not axis-aligned", w.name)),
        WallShape::Rectangle { .. } => Err(format!(
            "wall '{}' is a finite rectangle: the code's primitive walls are infinite (a finite \
             plane is a [[mesh]] of two triangles)",
            w.name
        )),
        WallShape::Cylinder { radius, span } => {
            if span[0].is_finite() || span[1].is_finite() {
                return Err(format!(
                    "wall '{}' is a cylinder of finite span: the code's cylinders are infinite",
                    w.name
                ));
            }
            let (axis, _, _) = axis_plane(&w.normal, &w.point).ok_or_else(|| {
                format!("wall '{}' is a cylinder off the x, y and z axes", w.name)
            })?;
            let within = |x: &Vec3| {
                let mut r = x - w.point;
                r[axis] = 0.0;
                r.norm() < radius
            };
            let n_in = positions.iter().filter(|x| within(x)).count();
            let inside = match n_in {
                n if n == positions.len() => Some(true),
                0 => Some(false),
                _ => None,
            };
            Ok(DeckWall::Cylinder {
                axis,
                point: w.point,
                radius,
                inside,
            })
        }
    }
}

/// LIGGGHTS's words for a cylinder: `zcylinder R cx cy` (see the module docs for the order).
pub fn liggghts_cylinder(axis: usize, point: &Vec3, radius: f64) -> String {
    let (c1, c2) = (point[(axis + 1) % 3], point[(axis + 2) % 3]);
    format!("{}cylinder {radius:?} {c1:?} {c2:?}", ["x", "y", "z"][axis])
}

/// LAMMPS's region for a cylinder: `cylinder z cx cy R INF INF side in units box`.
pub fn lammps_cylinder_region(axis: usize, point: &Vec3, radius: f64, inside: bool) -> String {
    let others: Vec<usize> = (0..3).filter(|&a| a != axis).collect();
    format!(
        "cylinder {} {:?} {:?} {radius:?} INF INF side {} units box",
        ["x", "y", "z"][axis],
        point[others[0]],
        point[others[1]],
        if inside { "in" } else { "out" }
    )
}

/// Why a code that maps axis-aligned planes only (YADE) cannot run a case's walls.
pub fn axis_planes_only(walls: &[Wall]) -> Result<(), String> {
    for w in walls {
        let (shape, instead) = match w.shape {
            WallShape::Plane => match axis_plane(&w.normal, &w.point) {
                Some(_) => continue,
                None => return Err(format!("wall '{}' is not axis-aligned", w.name)),
            },
            WallShape::Cylinder { .. } => ("cylinder", "its facets would only approximate one"),
            WallShape::Rectangle { .. } => {
                ("rectangle", "a finite plane is a [[mesh]] of two facets")
            }
        };
        return Err(format!(
            "wall '{}' is a {shape}: YADE's `Wall` is an infinite plane ({instead})",
            w.name
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_of_a_liggghts_ycylinder_is_z_then_x() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(liggghts_cylinder(1, &p, 0.5), "ycylinder 0.5 3.0 1.0");
        assert_eq!(liggghts_cylinder(2, &p, 0.5), "zcylinder 0.5 1.0 2.0");
        assert_eq!(liggghts_cylinder(0, &p, 0.5), "xcylinder 0.5 2.0 3.0");
    }

    #[test]
    fn the_centre_of_a_lammps_cylinder_is_in_axis_order() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(
            lammps_cylinder_region(1, &p, 0.5, true),
            "cylinder y 1.0 3.0 0.5 INF INF side in units box"
        );
    }

    #[test]
    fn a_cylinder_knows_which_side_the_particles_start_on() {
        let inf = [f64::NEG_INFINITY, f64::INFINITY];
        let w = Wall::cylinder("c", Vec3::zeros(), Vec3::z(), 1.0, inf, 0).unwrap();
        let side = |xs: &[Vec3]| match deck_wall(&w, xs).unwrap() {
            DeckWall::Cylinder { inside, .. } => inside,
            other => panic!("{other:?}"),
        };
        assert_eq!(side(&[Vec3::new(0.5, 0.0, 9.0)]), Some(true));
        assert_eq!(side(&[Vec3::new(0.0, 2.0, 0.0)]), Some(false));
        assert_eq!(side(&[Vec3::x() * 0.5, Vec3::x() * 2.0]), None);
        let short = Wall::cylinder("s", Vec3::zeros(), Vec3::z(), 1.0, [0.0, 1.0], 0).unwrap();
        assert!(deck_wall(&short, &[]).unwrap_err().contains("finite span"));
    }
}
