//! Saved packings: the particles and box walls a biaxial case starts from, in every code.
//!
//! A packing is a JSON file written by `dembench prepare`: the dimension, the pressure it was
//! compressed to, the walls (name, point, normal) and one `[x, y, z, r]` row per particle. The
//! particles start at rest.
//!
//! [`loose`] makes the low-density start of a preparation: radii uniform in [r_min, r_max] and
//! centres placed by random sequential addition (a candidate that overlaps an earlier particle or
//! a wall is drawn again), from a seeded SplitMix64 stream, so a seed always gives the same
//! packing.

use super::lattice::SplitMix64;
use super::schema::PreparationSpec;
use engine::dimension::Dimension;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One wall of a packing's box.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct PackedWall {
    pub name: String,
    pub point: [f64; 3],
    pub normal: [f64; 3],
}

/// A packing.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Packing {
    /// The case it was prepared for.
    pub case: String,
    /// 2 or 3.
    pub dimension: u8,
    /// The isotropic pressure p₀ it was compressed to [Pa].
    pub pressure: f64,
    /// The stress measured at the end of the preparation: σ_xx, σ_yy, σ_zz [Pa].
    pub stress: [f64; 3],
    /// The solid fraction at the end.
    pub solid_fraction: f64,
    pub walls: Vec<PackedWall>,
    /// [x, y, z, r] [m].
    pub particles: Vec<[f64; 4]>,
}

impl Packing {
    /// Reads a packing; the error names the file.
    pub fn read(path: &Path) -> Result<Packing, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read packing {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("packing {}: {e}", path.display()))
    }

    /// Writes a packing, one particle per line.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let mut head = self.clone();
        head.particles.clear();
        let mut text = serde_json::to_string_pretty(&head).map_err(|e| e.to_string())?;
        let rows: Vec<String> = self
            .particles
            .iter()
            .map(|p| format!("    [{:?}, {:?}, {:?}, {:?}]", p[0], p[1], p[2], p[3]))
            .collect();
        text = text.replace(
            "\"particles\": []",
            &format!("\"particles\": [\n{}\n  ]", rows.join(",\n")),
        );
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// The six (3D) or four (2D) walls of a box [0, L_x] × [0, L_y] × [0, L_z]. Names: left/right
/// (x), front/back (y), bottom/top (z); normals point inwards.
pub fn box_walls(size: [f64; 3], dimension: u8) -> Vec<PackedWall> {
    let mut walls = Vec::new();
    let names = [["left", "right"], ["front", "back"], ["bottom", "top"]];
    for (axis, pair) in names.iter().enumerate() {
        if dimension == 2 && axis == 1 {
            continue;
        }
        let mut n = [0.0; 3];
        n[axis] = 1.0;
        walls.push(PackedWall {
            name: pair[0].into(),
            point: [0.0; 3],
            normal: n,
        });
        let mut p = [0.0; 3];
        p[axis] = size[axis];
        n[axis] = -1.0;
        walls.push(PackedWall {
            name: pair[1].into(),
            point: p,
            normal: n,
        });
    }
    walls
}

/// The loose start of a preparation: radii and non-overlapping centres in a box sized for the
/// solid fraction, and the box's walls. Fails when the particles do not fit after many draws.
pub fn loose(spec: &PreparationSpec, dimension: u8) -> Result<(Vec<[f64; 4]>, [f64; 3]), String> {
    let mut rng = SplitMix64::new(spec.seed);
    let [r_min, r_max] = spec.radius;
    let radii: Vec<f64> = (0..spec.count)
        .map(|_| r_min + (r_max - r_min) * rng.next_f64())
        .collect();
    let shape = if dimension == 2 {
        Dimension::Two
    } else {
        Dimension::Three
    };
    let solid: f64 = radii.iter().map(|&r| shape.particle_volume(r)).sum();
    let volume = solid / spec.solid_fraction;
    let a = spec.aspect;
    let size = if dimension == 2 {
        let unit = (volume / (a[0] * a[2])).sqrt();
        [a[0] * unit, 0.0, a[2] * unit]
    } else {
        let unit = (volume / (a[0] * a[1] * a[2])).cbrt();
        [a[0] * unit, a[1] * unit, a[2] * unit]
    };
    // Random sequential addition on a grid of cells of side 2·r_max.
    let cell = 2.0 * r_max;
    let dims = size.map(|s| ((s / cell).floor() as usize).max(1));
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    let index = |x: &[f64; 3]| {
        let c = [0, 1, 2].map(|k| ((x[k] / cell) as usize).min(dims[k] - 1));
        (c[0] * dims[1] + c[1]) * dims[2] + c[2]
    };
    let mut placed: Vec<[f64; 4]> = Vec::with_capacity(spec.count);
    for &r in &radii {
        let mut ok = false;
        for _ in 0..10_000 {
            let mut x = [0.0; 3];
            for k in 0..3 {
                if dimension == 2 && k == 1 {
                    continue;
                }
                x[k] = r + (size[k] - 2.0 * r) * rng.next_f64();
            }
            let c = [0, 1, 2].map(|k| ((x[k] / cell) as isize).min(dims[k] as isize - 1));
            let mut free = true;
            'search: for i in c[0] - 1..=c[0] + 1 {
                for j in c[1] - 1..=c[1] + 1 {
                    for l in c[2] - 1..=c[2] + 1 {
                        if i < 0 || j < 0 || l < 0 {
                            continue;
                        }
                        let (i, j, l) = (i as usize, j as usize, l as usize);
                        if i >= dims[0] || j >= dims[1] || l >= dims[2] {
                            continue;
                        }
                        for &q in &grid[(i * dims[1] + j) * dims[2] + l] {
                            let p = placed[q];
                            let d2 = (0..3).map(|k| (p[k] - x[k]).powi(2)).sum::<f64>();
                            if d2 < (p[3] + r).powi(2) {
                                free = false;
                                break 'search;
                            }
                        }
                    }
                }
            }
            if free {
                grid[index(&x)].push(placed.len());
                placed.push([x[0], x[1], x[2], r]);
                ok = true;
                break;
            }
        }
        if !ok {
            return Err(format!(
                "could not place {} particles at solid fraction {} (placed {}); lower \
                 preparation.solid_fraction",
                spec.count,
                spec.solid_fraction,
                placed.len()
            ));
        }
    }
    Ok((placed, size))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> PreparationSpec {
        PreparationSpec {
            count: 300,
            radius: [0.4e-3, 0.6e-3],
            solid_fraction: 0.2,
            aspect: [1.0, 0.5, 1.0],
            pressure: 100.0,
            wall_mass: 1.0,
            wall_damping: 0.0,
            duration: 1.0,
            seed: 7,
            friction: false,
        }
    }

    #[test]
    fn loose_packing_is_seeded_inside_the_box_and_free_of_overlaps() {
        for dim in [2, 3] {
            let (p, size) = loose(&spec(), dim).unwrap();
            assert_eq!(p.len(), 300);
            assert_eq!(loose(&spec(), dim).unwrap().0, p, "same seed, same packing");
            for (i, a) in p.iter().enumerate() {
                assert!((0.4e-3..=0.6e-3).contains(&a[3]));
                for k in 0..3 {
                    if dim == 2 && k == 1 {
                        assert_eq!(a[1], 0.0);
                        continue;
                    }
                    assert!(a[k] >= a[3] && a[k] <= size[k] - a[3], "{a:?} in {size:?}");
                }
                for b in &p[..i] {
                    let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2))
                        .sqrt();
                    assert!(d >= a[3] + b[3], "overlap {a:?} {b:?}");
                }
            }
            let mut other = spec();
            other.seed = 8;
            assert_ne!(loose(&other, dim).unwrap().0, p);
        }
    }

    #[test]
    fn box_walls_point_inwards() {
        let w = box_walls([1.0, 2.0, 3.0], 3);
        assert_eq!(w.len(), 6);
        assert_eq!(w[5].name, "top");
        assert_eq!(w[5].point, [0.0, 0.0, 3.0]);
        assert_eq!(w[5].normal, [0.0, 0.0, -1.0]);
        assert_eq!(box_walls([1.0, 0.0, 3.0], 2).len(), 4);
    }
}
