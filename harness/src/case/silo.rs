//! The geometry of a `[silo]`: a square box [0, w]² × [0, h] whose floor z = 0 has a central
//! circular orifice, as one conforming triangle mesh.
//!
//! The orifice is the regular polygon of `segments` sides inscribed in the circle of diameter D
//! (its area is (n/2π)·sin(2π/n) of the circle's: 0.9971 for n = 48). The floor is the ring
//! between that polygon and the square: the corner k of the polygon, at the angle θ_k = 2πk/n,
//! is joined to the point where the ray at θ_k meets the square, and each quad of the ring is
//! cut into two triangles. n is a multiple of 8, so the square's corners are among those
//! points. The side walls stand on the same points and are cut into layers about as tall as a
//! floor segment is wide, so no triangle is a sliver and every edge is shared whole: the mesh
//! has no T-junctions, which the peers' mesh codes expect. D = 0 closes the floor (the fill).

use super::schema::SiloSpec;
use engine::Vec3;

/// The triangles of the silo, in metres.
pub fn triangles(spec: &SiloSpec) -> Vec<[Vec3; 3]> {
    let n = spec.segments;
    let half = 0.5 * spec.width;
    let centre = Vec3::new(half, half, 0.0);
    let radius = 0.5 * spec.orifice;
    let ring = |k: usize, r: f64| centre + direction(n, k) * r;
    let square = |k: usize| square(spec, k);
    let mut out = Vec::with_capacity(4 * n);
    for k in 0..n {
        let (s0, s1) = (square(k), square(k + 1));
        if radius > 0.0 {
            let (c0, c1) = (ring(k, radius), ring(k + 1, radius));
            out.push([c0, s0, s1]);
            out.push([c0, s1, c1]);
        } else {
            out.push([centre, s0, s1]);
        }
    }
    walls(spec, 0.0, spec.height, &mut out);
    out
}

/// The receiving bin under the silo: the side walls continued from z = −catch to 0 and a
/// closed floor at z = −catch (a fan over the same outer points), as a second mesh, so that the
/// discharged particles stay in the box that the external codes' domains span. Empty when
/// `catch` is 0.
pub fn bin_triangles(spec: &SiloSpec) -> Vec<[Vec3; 3]> {
    let mut out = Vec::new();
    if spec.catch > 0.0 {
        let n = spec.segments;
        let floor = |p: Vec3| p - Vec3::new(0.0, 0.0, spec.catch);
        let centre = floor(Vec3::new(0.5 * spec.width, 0.5 * spec.width, 0.0));
        for k in 0..n {
            out.push([centre, floor(square(spec, k)), floor(square(spec, k + 1))]);
        }
        walls(spec, -spec.catch, 0.0, &mut out);
    }
    out
}

/// The unit vector in the floor at θ_k = 2πk/n.
fn direction(n: usize, k: usize) -> Vec3 {
    let (s, c) = (std::f64::consts::TAU * (k % n) as f64 / n as f64).sin_cos();
    Vec3::new(c, s, 0.0)
}

/// The square's point on the ray from the floor's centre at θ_k = 2πk/n; exactly on the side
/// that the ray meets.
fn square(spec: &SiloSpec, k: usize) -> Vec3 {
    let w = spec.width;
    let half = 0.5 * w;
    let u = direction(spec.segments, k);
    let t = half / u.x.abs().max(u.y.abs());
    let mut p = Vec3::new(half, half, 0.0) + u * t;
    for a in 0..2 {
        if p[a].abs() < 1e-12 * w {
            p[a] = 0.0;
        } else if (p[a] - w).abs() < 1e-12 * w {
            p[a] = w;
        }
    }
    p
}

/// The side walls from z0 to z1: a column of quads over each floor segment, in equal layers
/// about as tall as the widest segment.
fn walls(spec: &SiloSpec, z0: f64, z1: f64, out: &mut Vec<[Vec3; 3]>) {
    let n = spec.segments;
    let widest = (0..n)
        .map(|k| (square(spec, k + 1) - square(spec, k)).norm())
        .fold(0.0, f64::max);
    let layers = (((z1 - z0) / widest).round() as usize).max(1);
    let up = |p: Vec3, j: usize| p + Vec3::new(0.0, 0.0, z0 + (z1 - z0) * j as f64 / layers as f64);
    for k in 0..n {
        let (s0, s1) = (square(spec, k), square(spec, k + 1));
        for j in 0..layers {
            out.push([up(s0, j), up(s1, j), up(s1, j + 1)]);
            out.push([up(s0, j), up(s1, j + 1), up(s0, j + 1)]);
        }
    }
}

/// The orifice's area: the inscribed polygon's, (n/2)·R²·sin(2π/n) [m²].
pub fn orifice_area(spec: &SiloSpec) -> f64 {
    let n = spec.segments as f64;
    let r = 0.5 * spec.orifice;
    0.5 * n * r * r * (std::f64::consts::TAU / n).sin()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(orifice: f64) -> SiloSpec {
        SiloSpec {
            width: 0.016,
            height: 0.04,
            orifice,
            segments: 48,
            material: None,
            frictionless: false,
            steady_from: 0.25,
            catch: 0.02,
            fill: None,
        }
    }

    fn area(t: &[Vec3; 3]) -> f64 {
        0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm()
    }

    #[test]
    fn the_floor_is_the_square_less_the_orifice_and_the_sides_are_whole() {
        for d in [0.0, 0.006] {
            let s = spec(d);
            let t = triangles(&s);
            let floor: f64 = t
                .iter()
                .filter(|t| t.iter().all(|c| c.z == 0.0))
                .map(area)
                .sum();
            let expected = 0.016 * 0.016 - orifice_area(&s);
            assert!((floor / expected - 1.0).abs() < 1e-12, "{floor} {expected}");
            let sides: f64 = t
                .iter()
                .filter(|t| t.iter().any(|c| c.z > 0.0))
                .map(area)
                .sum();
            assert!(
                (sides / (4.0 * 0.016 * 0.04) - 1.0).abs() < 1e-12,
                "{sides}"
            );
            // Every corner lies in the box, every side corner on a side.
            for c in t.iter().flatten() {
                assert!((0.0..=0.016).contains(&c.x) && (0.0..=0.016).contains(&c.y));
                if c.z > 0.0 {
                    assert!([c.x, c.y].iter().any(|v| *v == 0.0 || *v == 0.016));
                }
            }
        }
        // The bin: its floor is the whole square, its walls 4·w·catch.
        let bin = bin_triangles(&spec(0.006));
        let floor: f64 = bin
            .iter()
            .filter(|t| t.iter().all(|c| c.z == -0.02))
            .map(area)
            .sum();
        assert!((floor / (0.016 * 0.016) - 1.0).abs() < 1e-12, "{floor}");
        let sides: f64 = bin
            .iter()
            .filter(|t| t.iter().any(|c| c.z > -0.02))
            .map(area)
            .sum();
        assert!(
            (sides / (4.0 * 0.016 * 0.02) - 1.0).abs() < 1e-12,
            "{sides}"
        );
    }
}
