//! The geometry of a `[pile]`: the closed square box the bed lies in, and the pile, a
//! cylinder of `segments` sides with a flat or conical tip, as two conforming triangle meshes.
//!
//! The box is the silo of [`super::silo`] with its floor closed (no orifice, no bin). The
//! pile's corners lie on the circle of diameter D around the box's centre line. A flat tip is a
//! fan from the axis, a cone's a fan from its apex at the height
//! h = (D/2)/tan(α/2) below its base ring (α the full apex angle). Its side is cut into layers
//! about as tall as a segment is wide, and closed by a fan at its top: the mesh is a closed
//! surface, every edge shared by two triangles, each triangle's normal outward.
//!
//! The bed's surface z_s is the median of its columns' highest sphere tops ([`surface`]). The
//! depth of the tip below it is the pile's own clock, z(t) = v·t − start, the same for every
//! code.

use super::schema::{PileSpec, SiloSpec, Tip};
use engine::Vec3;

/// The box as a closed silo.
pub fn box_spec(spec: &PileSpec) -> SiloSpec {
    SiloSpec {
        width: spec.width,
        height: spec.height,
        orifice: 0.0,
        segments: 8,
        material: spec.material.clone(),
        frictionless: spec.frictionless,
        catch: 0.0,
        steady_from: 0.0,
        fill: spec.fill.clone(),
    }
}

/// The cone's height h = (D/2)/tan(α/2) [m]; 0 for a flat tip.
pub fn tip_height(spec: &PileSpec) -> f64 {
    match spec.tip {
        Tip::Flat => 0.0,
        Tip::Cone => 0.5 * spec.diameter / (0.5 * spec.tip_angle.to_radians()).tan(),
    }
}

/// The pile's projected area, its polygon's: (n/2)·R²·sin(2π/n) [m²].
pub fn area(spec: &PileSpec) -> f64 {
    let n = spec.segments as f64;
    let r = 0.5 * spec.diameter;
    0.5 * n * r * r * (std::f64::consts::TAU / n).sin()
}

/// The pile's triangles with its lowest point (the apex or the flat end's centre) at
/// (w/2, w/2, `tip_z`), in metres.
pub fn triangles(spec: &PileSpec, tip_z: f64) -> Vec<[Vec3; 3]> {
    let n = spec.segments;
    let r = 0.5 * spec.diameter;
    let half = 0.5 * spec.width;
    let tip = Vec3::new(half, half, tip_z);
    let h = tip_height(spec);
    let ring = |k: usize, z: f64| {
        let (s, c) = (std::f64::consts::TAU * (k % n) as f64 / n as f64).sin_cos();
        Vec3::new(half + r * c, half + r * s, z)
    };
    let base = tip_z + h;
    let top = base + spec.length;
    let chord = 2.0 * r * (std::f64::consts::PI / n as f64).sin();
    let layers = ((spec.length / chord).round() as usize).max(1);
    let level = |j: usize| base + spec.length * j as f64 / layers as f64;
    let mut out = Vec::with_capacity(2 * n * (layers + 1));
    let cap = Vec3::new(half, half, top);
    for k in 0..n {
        // Seen from outside, counter-clockwise: the tip's normals point down, the cap's up.
        out.push([tip, ring(k + 1, base), ring(k, base)]);
        for j in 0..layers {
            let (z0, z1) = (level(j), level(j + 1));
            out.push([ring(k, z0), ring(k + 1, z0), ring(k + 1, z1)]);
            out.push([ring(k, z0), ring(k + 1, z1), ring(k, z1)]);
        }
        out.push([cap, ring(k, top), ring(k + 1, top)]);
    }
    out
}

/// The bed's surface: the median over columns 2d wide (d the mean diameter) of the highest
/// sphere top max(z + r) in each, from centres and radii `[x, y, z, r]`: the level of the
/// surface's spheres, without its roughness. (A level bed of the core's solid fraction that
/// holds the same volume is lower by about a diameter in a box ten diameters wide: the walls
/// loosen the packing beside them.)
pub fn surface(positions: &[[f64; 4]], width: f64) -> f64 {
    let n = positions.len().max(1) as f64;
    let d = 2.0 * positions.iter().map(|p| p[3]).sum::<f64>() / n;
    let cells = ((width / (2.0 * d)).floor() as usize).max(1);
    let mut top = vec![f64::NEG_INFINITY; cells * cells];
    let cell = |v: f64| ((v / width * cells as f64).floor().max(0.0) as usize).min(cells - 1);
    for p in positions {
        let k = cell(p[0]) + cells * cell(p[1]);
        top[k] = top[k].max(p[2] + p[3]);
    }
    let mut tops: Vec<f64> = top.into_iter().filter(|t| t.is_finite()).collect();
    tops.sort_by(f64::total_cmp);
    match tops.len() {
        0 => 0.0,
        m if m % 2 == 1 => tops[m / 2],
        m => 0.5 * (tops[m / 2 - 1] + tops[m / 2]),
    }
}

/// The highest sphere top max(z + r) over the pile's footprint, the spheres whose centre is
/// within R + r of its axis: the tip must start above it.
pub fn footprint_top(spec: &PileSpec, positions: &[[f64; 4]]) -> f64 {
    let half = 0.5 * spec.width;
    positions
        .iter()
        .filter(|p| (p[0] - half).hypot(p[1] - half) < 0.5 * spec.diameter + p[3])
        .map(|p| p[2] + p[3])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The centres and radii of particles, `[x, y, z, r]`, as the surface and the fill's fraction
/// take them.
pub fn rows(p: &engine::state::ParticleState) -> Vec<[f64; 4]> {
    (0..p.len())
        .map(|k| {
            [
                p.position[k].x,
                p.position[k].y,
                p.position[k].z,
                p.radius[k],
            ]
        })
        .collect()
}

/// The tip's depth below the surface at time t [m].
pub fn depth(spec: &PileSpec, t: f64) -> f64 {
    spec.speed * t - spec.start
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(tip: Tip) -> PileSpec {
        PileSpec {
            width: 0.016,
            height: 0.04,
            diameter: 0.004,
            tip,
            tip_angle: 60.0,
            length: 0.01,
            segments: 24,
            speed: 0.05,
            start: 0.0,
            fit_from: None,
            material: None,
            frictionless: false,
            fill: None,
        }
    }

    /// The divergence theorem: Σ (c·n̂) A / 3 over a closed, outward surface is its volume.
    fn volume(t: &[[Vec3; 3]]) -> f64 {
        t.iter()
            .map(|[a, b, c]| a.dot(&(b - a).cross(&(c - a))) / 6.0)
            .sum()
    }

    #[test]
    fn the_pile_is_a_closed_outward_prism_with_its_tip() {
        for tip in [Tip::Flat, Tip::Cone] {
            let s = spec(tip);
            let t = triangles(&s, 0.001);
            let a = area(&s);
            let expected = a * (s.length + tip_height(&s) / 3.0);
            assert!(
                (volume(&t) / expected - 1.0).abs() < 1e-12,
                "{tip:?}: {} {expected}",
                volume(&t)
            );
            let low = t
                .iter()
                .flatten()
                .map(|c| c.z)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(low, 0.001);
            // Every edge is shared by exactly two triangles.
            let key = |p: &Vec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            let mut edges = std::collections::BTreeMap::new();
            for tri in &t {
                for e in 0..3 {
                    let (p, q) = (key(&tri[e]), key(&tri[(e + 1) % 3]));
                    *edges
                        .entry(if p < q { (p, q) } else { (q, p) })
                        .or_insert(0) += 1;
                }
            }
            assert!(edges.values().all(|&c| c == 2), "{tip:?}");
        }
        // A 60° cone of D = 4 mm is (2 mm)/tan 30° = 3.464 mm tall.
        assert!((tip_height(&spec(Tip::Cone)) - 0.002 * 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn a_bed_has_its_columns_median_top_as_surface() {
        let (d, n) = (1.0e-3, 20);
        let positions: Vec<[f64; 4]> = (0..n * n * n)
            .map(|k| {
                let (i, j, l) = (k % n, (k / n) % n, k / (n * n));
                let c = |m: usize| (m as f64 + 0.5) * d;
                [c(i), c(j), c(l), 0.5 * d]
            })
            .collect();
        let z = surface(&positions, n as f64 * d);
        assert!((z / (n as f64 * d) - 1.0).abs() < 1e-12, "{z}");
        // One sphere on top of a column moves the footprint's top, not the surface.
        let mut bumped = positions.clone();
        bumped.push([8.5 * d, 8.5 * d, 20.5 * d, 0.5 * d]);
        assert_eq!(surface(&bumped, n as f64 * d), z);
        let s = spec(Tip::Flat);
        assert!((footprint_top(&s, &bumped) - 21.0 * d).abs() < 1e-15);
        assert!((footprint_top(&s, &positions) - 20.0 * d).abs() < 1e-15);
    }
}
