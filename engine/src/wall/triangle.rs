//! The point of a triangle nearest to a sphere's centre, and which feature holds it.
//!
//! For a triangle (a, b, c) and a point p, the nearest point q lies in one of seven Voronoi
//! regions: a vertex, an edge or the face. With ab = b − a, ac = c − a and the dot products
//! d1 = ab·(p − a), d2 = ac·(p − a), d3 = ab·(p − b), d4 = ac·(p − b), d5 = ab·(p − c),
//! d6 = ac·(p − c), the regions are tested in turn (Ericson, *Real-Time Collision Detection*,
//! 2005, §5.1.5):
//!
//! - vertex a if d1 ≤ 0 and d2 ≤ 0; vertex b if d3 ≥ 0 and d4 ≤ d3; vertex c if d6 ≥ 0 and
//!   d5 ≤ d6;
//! - edge ab if v_c = d1·d4 − d3·d2 ≤ 0, d1 ≥ 0 and d3 ≤ 0, at q = a + d1/(d1 − d3)·ab; edge ca
//!   if v_b = d5·d2 − d1·d6 ≤ 0, d2 ≥ 0 and d6 ≤ 0, at q = a + d2/(d2 − d6)·ac; edge bc if
//!   v_a = d3·d6 − d5·d4 ≤ 0, d4 − d3 ≥ 0 and d5 − d6 ≥ 0;
//! - otherwise the face, at barycentric weights (v_a, v_b, v_c)/(v_a + v_b + v_c).
//!
//! In the face region the distance is the plane's, (p − a)·n̂ with n̂ = ab × ac/|ab × ac|, so
//! that a sphere on a flat mesh sees exactly what it sees on the plane through the same point
//! with the same normal.

use crate::Vec3;

/// Where on a triangle its nearest point lies. Edges are numbered by their first vertex:
/// edge 0 is (v0, v1), edge 1 is (v1, v2), edge 2 is (v2, v0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feature {
    Face,
    Edge(u8),
    Vertex(u8),
}

/// The nearest point of a triangle to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    pub point: Vec3,
    pub feature: Feature,
}

/// The nearest point of triangle `t` to `p`, and its feature.
#[inline]
pub fn nearest(p: &Vec3, t: &[Vec3; 3]) -> Nearest {
    let [a, b, c] = t;
    let (ab, ac) = (b - a, c - a);
    let ap = p - a;
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    let at = |point, feature| Nearest { point, feature };
    if d1 <= 0.0 && d2 <= 0.0 {
        return at(*a, Feature::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return at(*b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return at(a + ab * (d1 / (d1 - d3)), Feature::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return at(*c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return at(a + ac * (d2 / (d2 - d6)), Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at(b + (c - b) * w, Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    at(a + ab * (vb * denom) + ac * (vc * denom), Feature::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> [Vec3; 3] {
        [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn each_region_gives_its_feature_and_point() {
        let t = tri();
        let cases = [
            (
                Vec3::new(0.25, 0.25, 1.0),
                Feature::Face,
                Vec3::new(0.25, 0.25, 0.0),
            ),
            (Vec3::new(-1.0, -1.0, 0.5), Feature::Vertex(0), t[0]),
            (Vec3::new(2.0, -0.5, 0.0), Feature::Vertex(1), t[1]),
            (Vec3::new(-0.2, 3.0, 0.0), Feature::Vertex(2), t[2]),
            (
                Vec3::new(0.5, -1.0, 0.3),
                Feature::Edge(0),
                Vec3::new(0.5, 0.0, 0.0),
            ),
            (
                Vec3::new(1.0, 1.0, -2.0),
                Feature::Edge(1),
                Vec3::new(0.5, 0.5, 0.0),
            ),
            (
                Vec3::new(-1.0, 0.25, 0.0),
                Feature::Edge(2),
                Vec3::new(0.0, 0.25, 0.0),
            ),
        ];
        for (p, feature, point) in cases {
            let n = nearest(&p, &t);
            assert_eq!(n.feature, feature, "{p:?}");
            assert!((n.point - point).norm() < 1e-15, "{p:?}: {:?}", n.point);
        }
    }

    #[test]
    fn the_nearest_point_is_nearer_than_any_other_point_of_the_triangle() {
        let t = [
            Vec3::new(0.1, -0.3, 0.2),
            Vec3::new(1.3, 0.4, -0.1),
            Vec3::new(-0.2, 0.9, 0.6),
        ];
        let mut seed = 7u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let p = Vec3::new(4.0 * rand() - 2.0, 4.0 * rand() - 2.0, 4.0 * rand() - 2.0);
            let d = (nearest(&p, &t).point - p).norm();
            for _ in 0..200 {
                let (u, v) = (rand(), rand());
                let (u, v) = if u + v > 1.0 {
                    (1.0 - u, 1.0 - v)
                } else {
                    (u, v)
                };
                let q = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
                assert!((q - p).norm() >= d - 1e-12);
            }
        }
    }
}
