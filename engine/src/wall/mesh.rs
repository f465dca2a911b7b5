//! Triangle-mesh walls: a surface of triangles that acts on spheres from either side, fixed or
//! moving at a constant velocity.
//!
//! **A contact per local minimum of the distance.** A sphere of radius r at p touches the mesh
//! wherever the distance from p to the surface has a local minimum below r (above −range for a
//! law that acts at a distance). Every triangle near p gives its nearest point q and the
//! feature that holds it ([`triangle::nearest`](super::triangle::nearest)); then
//!
//! - a **face** point is always a local minimum;
//! - an **edge** point is one only if every triangle on that edge also finds its nearest point
//!   on that edge: where one of them finds its face nearer, the edge is not a minimum. So a
//!   sphere on a flat mesh, or inside a concave corner, touches faces only, and a sphere over a
//!   convex edge touches the edge once, however many triangles share it;
//! - a **vertex** point is one only if every triangle around the vertex finds that vertex.
//!
//! Points that coincide to within 1e-9·r (round-off where a point sits on the border of two
//! regions) count once. A sphere that rolls over a seam of a flat surface thus sees one contact
//! throughout, with the plane's overlap and normal: no jump in its force.
//!
//! **The contact** is the one with a plane through q: normal n = (q − p)/|q − p| from the
//! sphere into the wall (in the face region, the triangle's normal, signed to the sphere's side,
//! with the plane's distance (p − a)·n̂), overlap δ = r − |q − p|, the wall's velocity that of the
//! mesh, R* = r (or r/2, as for plane walls, see [`super::Wall::reduced_radius_factor`]).
//!
//! **Motion.** The mesh translates at `velocity`: at time t its points are x + velocity·t.
//!
//! **Search.** [`MeshGrid`] bins the triangles in cells of the mesh's own frame: a triangle is
//! in every cell whose centre lies within reach + half the cell's diagonal of it, so a sphere
//! needs only the triangles of the cell holding its centre.

use super::triangle::{nearest, Feature};
use crate::Vec3;
use std::collections::HashMap;
use std::fmt;

/// A triangle-mesh wall.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    pub name: String,
    /// The welded vertices [m] at t = 0.
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// The mesh's partner index in the E* table.
    pub partner: usize,
    /// The mesh's velocity [m/s]: a translation.
    pub velocity: Vec3,
    /// The point about which the torque on the mesh is taken, at t = 0 [m].
    pub origin: Vec3,
    /// Only the normal part of the law acts.
    pub frictionless: bool,
    /// R* as a fraction of the particle's radius (see [`super::Wall`]).
    pub reduced_radius_factor: f64,
    normals: Vec<Vec3>,
    /// Each triangle's edges (global edge ids), edge k from vertex k to vertex k + 1.
    tri_edges: Vec<[u32; 3]>,
    edge_ends: Vec<[u32; 2]>,
    edge_tris: Csr,
    vertex_tris: Csr,
}

/// Lists of u32 by index, flattened.
#[derive(Clone, Debug, Default)]
struct Csr {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Csr {
    fn build(n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> Csr {
        let mut start = vec![0u32; n + 1];
        for (k, _) in pairs.clone() {
            start[k as usize + 1] += 1;
        }
        for k in 0..n {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start[n] as usize];
        for (k, v) in pairs {
            items[fill[k as usize] as usize] = v;
            fill[k as usize] += 1;
        }
        Csr { start, items }
    }

    fn of(&self, k: u32) -> &[u32] {
        &self.items[self.start[k as usize] as usize..self.start[k as usize + 1] as usize]
    }
}

/// Why a mesh cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    Empty,
    /// A vertex coordinate is NaN or infinite.
    NotFinite {
        triangle: usize,
    },
    /// Two of a triangle's corners coincide, or its area is below 1e-12 of the mesh's size².
    Degenerate {
        triangle: usize,
        area: f64,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::Empty => write!(f, "the mesh has no triangles"),
            MeshError::NotFinite { triangle } => {
                write!(f, "triangle {triangle} has a coordinate that is not finite")
            }
            MeshError::Degenerate { triangle, area } => write!(
                f,
                "triangle {triangle} is degenerate (area {area:e} m²; expected three distinct, non-collinear corners)"
            ),
        }
    }
}

impl std::error::Error for MeshError {}

impl TriangleMesh {
    /// A fixed mesh from triangles given corner by corner (as an STL file holds them). Corners
    /// that coincide to 1e-9 of the mesh's size are welded into one vertex, which is what makes
    /// the triangles neighbours.
    pub fn new(
        name: impl Into<String>,
        triangles: &[[Vec3; 3]],
        partner: usize,
    ) -> Result<Self, MeshError> {
        if triangles.is_empty() {
            return Err(MeshError::Empty);
        }
        if let Some(t) = triangles
            .iter()
            .position(|t| t.iter().any(|c| !c.iter().all(|x| x.is_finite())))
        {
            return Err(MeshError::NotFinite { triangle: t });
        }
        let (lo, hi) = triangles.iter().flatten().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), c| (lo.inf(c), hi.sup(c)),
        );
        let size = (hi - lo).norm().max(f64::MIN_POSITIVE);
        let weld = 1e-9 * size;
        let mut index: HashMap<[i64; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let mut tris = Vec::with_capacity(triangles.len());
        let mut normals = Vec::with_capacity(triangles.len());
        for (k, t) in triangles.iter().enumerate() {
            let mut ids = [0u32; 3];
            for (c, id) in t.iter().zip(&mut ids) {
                let key = [0, 1, 2].map(|a| ((c[a] - lo[a]) / weld).round() as i64);
                *id = *index.entry(key).or_insert_with(|| {
                    vertices.push(*c);
                    (vertices.len() - 1) as u32
                });
            }
            let cross = (t[1] - t[0]).cross(&(t[2] - t[0]));
            let area = 0.5 * cross.norm();
            if ids[0] == ids[1]
                || ids[1] == ids[2]
                || ids[2] == ids[0]
                || area <= 1e-12 * size * size
            {
                return Err(MeshError::Degenerate { triangle: k, area });
            }
            tris.push(ids);
            normals.push(cross / cross.norm());
        }
        let mut edge_of: HashMap<(u32, u32), u32> = HashMap::new();
        let mut edge_ends = Vec::new();
        let mut tri_edges = Vec::with_capacity(tris.len());
        for t in &tris {
            let mut es = [0u32; 3];
            for (k, e) in es.iter_mut().enumerate() {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let key = (a.min(b), a.max(b));
                *e = *edge_of.entry(key).or_insert_with(|| {
                    edge_ends.push([key.0, key.1]);
                    (edge_ends.len() - 1) as u32
                });
            }
            tri_edges.push(es);
        }
        let edge_tris = Csr::build(
            edge_ends.len(),
            tri_edges
                .iter()
                .enumerate()
                .flat_map(|(t, es)| es.iter().map(move |&e| (e, t as u32))),
        );
        let vertex_tris = Csr::build(
            vertices.len(),
            tris.iter()
                .enumerate()
                .flat_map(|(t, vs)| vs.iter().map(move |&v| (v, t as u32))),
        );
        Ok(TriangleMesh {
            name: name.into(),
            vertices,
            triangles: tris,
            partner,
            velocity: Vec3::zeros(),
            origin: Vec3::zeros(),
            frictionless: false,
            reduced_radius_factor: 1.0,
            normals,
            tri_edges,
            edge_ends,
            edge_tris,
            vertex_tris,
        })
    }

    /// Triangle `t`'s corners at t = 0.
    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        self.triangles[t].map(|v| self.vertices[v as usize])
    }

    /// How far the mesh has moved at time `time` [m].
    #[inline]
    pub fn displacement(&self, time: f64) -> Vec3 {
        self.velocity * time
    }

    /// The point of the mesh at time `time` nearest to `p`, and the unit normal from it towards
    /// `p` (the triangle's normal when `p` is on the surface), by a test of every triangle: for
    /// observers, not the force loop.
    pub fn nearest_at(&self, p: &Vec3, time: f64) -> (Vec3, Vec3) {
        let shift = self.displacement(time);
        let local = p - shift;
        let mut best = (f64::INFINITY, Vec3::zeros(), Vec3::z());
        for t in 0..self.triangles.len() {
            let q = nearest(&local, &self.corners(t)).point;
            let d = (local - q).norm();
            if d < best.0 {
                let n = (local - q).try_normalize(0.0).unwrap_or(self.normals[t]);
                best = (d, q, n);
            }
        }
        (best.1 + shift, best.2)
    }

    /// The vertices that two or more triangles share: where they meet.
    pub fn shared_vertices(&self) -> usize {
        (0..self.vertices.len() as u32)
            .filter(|&v| self.vertex_tris.of(v).len() > 1)
            .count()
    }

    /// The (lower, upper) corners of the box around the mesh at t = 0 [m].
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.vertices.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), c| (lo.inf(c), hi.sup(c)),
        )
    }
}

/// A contact of a sphere with a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshHit {
    /// The nearest point of the surface, in the mesh's frame at t = 0 [m].
    pub point: Vec3,
    /// Unit normal from the sphere's centre into the wall.
    pub normal: Vec3,
    /// δ = r − distance [m].
    pub overlap: f64,
}

/// One triangle's nearest point, while the contacts of a sphere are sorted out.
#[derive(Clone, Copy, Debug)]
pub struct Candidate {
    triangle: u32,
    feature: Feature,
    /// The global id of the edge or vertex (the triangle for a face).
    id: u32,
    point: Vec3,
    /// Signed plane distance for a face, distance otherwise.
    distance: f64,
}

/// The triangles of a mesh binned in cells of its own frame (see the module docs).
#[derive(Clone, Debug)]
pub struct MeshGrid {
    lo: Vec3,
    cell: f64,
    dims: [usize; 3],
    cells: Csr,
}

/// The most cells a grid has: the cell grows until the grid fits.
const MAX_CELLS: usize = 1 << 22;

impl MeshGrid {
    /// Bins `mesh` for spheres whose surface reaches at most `reach` [m] from their centre
    /// (the largest radius plus the law's range).
    pub fn new(mesh: &TriangleMesh, reach: f64) -> MeshGrid {
        let reach = reach.max(f64::MIN_POSITIVE) * (1.0 + 1e-9);
        let (lo, hi) = mesh.bounds();
        let (lo, hi) = (lo.add_scalar(-reach), hi.add_scalar(reach));
        let span = hi - lo;
        let mut cell = reach;
        let dims = loop {
            let d = [0, 1, 2].map(|a| ((span[a] / cell).ceil() as usize).max(1));
            if d.iter().product::<usize>() <= MAX_CELLS {
                break d;
            }
            cell *= 1.26;
        };
        let half_diagonal = 0.5 * cell * 3f64.sqrt();
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for t in 0..mesh.triangles.len() {
            let c = mesh.corners(t);
            let (tlo, thi) = c.iter().fold(
                (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
                |(l, h), x| (l.inf(x), h.sup(x)),
            );
            let range = |a: usize| {
                let first = ((tlo[a] - reach - lo[a]) / cell).floor().max(0.0) as usize;
                let last = (((thi[a] + reach - lo[a]) / cell).floor() as usize).min(dims[a] - 1);
                first..=last
            };
            for i in range(0) {
                for j in range(1) {
                    for k in range(2) {
                        let centre =
                            lo + Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * cell;
                        if (nearest(&centre, &c).point - centre).norm() <= reach + half_diagonal {
                            let id = (i * dims[1] + j) * dims[2] + k;
                            pairs.push((id as u32, t as u32));
                        }
                    }
                }
            }
        }
        let cells = Csr::build(dims.iter().product(), pairs.iter().copied());
        MeshGrid {
            lo,
            cell,
            dims,
            cells,
        }
    }

    /// The triangles that may be within reach of a point of the mesh's frame.
    #[inline]
    pub fn near(&self, p: &Vec3) -> &[u32] {
        let mut id = 0;
        for a in 0..3 {
            let f = ((p[a] - self.lo[a]) / self.cell).floor();
            if !(f >= 0.0 && f < self.dims[a] as f64) {
                return &[];
            }
            id = id * self.dims[a] + f as usize;
        }
        self.cells.of(id as u32)
    }
}

impl TriangleMesh {
    /// The contacts of a sphere of radius `radius` centred at `p` (in the mesh's frame) with
    /// the mesh, for a law acting up to `range` beyond touch, written to `hits` (cleared first).
    /// `scratch` is working space, kept by the caller so that no call allocates once warm.
    pub fn contacts(
        &self,
        grid: &MeshGrid,
        p: &Vec3,
        radius: f64,
        range: f64,
        scratch: &mut Vec<Candidate>,
        hits: &mut Vec<MeshHit>,
    ) {
        hits.clear();
        scratch.clear();
        let limit = radius + range;
        for &t in grid.near(p) {
            let corners = self.corners(t as usize);
            // No point of the triangle is nearer than its plane.
            if (p - corners[0]).dot(&self.normals[t as usize]).abs() >= limit {
                continue;
            }
            let near = nearest(p, &corners);
            let (id, distance) = match near.feature {
                Feature::Face => (t, (p - corners[0]).dot(&self.normals[t as usize])),
                Feature::Edge(k) => (
                    self.tri_edges[t as usize][k as usize],
                    (near.point - p).norm(),
                ),
                Feature::Vertex(k) => (
                    self.triangles[t as usize][k as usize],
                    (near.point - p).norm(),
                ),
            };
            if distance.abs() < limit {
                scratch.push(Candidate {
                    triangle: t,
                    feature: near.feature,
                    id,
                    point: near.point,
                    distance,
                });
            }
        }
        let tol = 1e-9 * radius;
        let close = |a: &Vec3, b: &Vec3| (a - b).norm() <= tol;
        let found = |t: u32, ok: &dyn Fn(&Candidate) -> bool| {
            scratch.iter().any(|d| d.triangle == t && ok(d))
        };
        // Faces, then edges, then vertices: a later one that coincides with a kept one is a
        // duplicate.
        for pass in 0..3 {
            for c in scratch.iter() {
                let keep = match (pass, c.feature) {
                    (0, Feature::Face) => true,
                    (1, Feature::Edge(_)) => self.edge_tris.of(c.id).iter().all(|&t| {
                        found(t, &|d| match d.feature {
                            Feature::Edge(_) => d.id == c.id,
                            Feature::Vertex(_) => {
                                self.edge_ends[c.id as usize].contains(&d.id)
                                    && close(&d.point, &c.point)
                            }
                            Feature::Face => false,
                        })
                    }),
                    (2, Feature::Vertex(_)) => self.vertex_tris.of(c.id).iter().all(|&t| {
                        found(t, &|d| match d.feature {
                            Feature::Vertex(_) => d.id == c.id,
                            Feature::Edge(_) => {
                                self.edge_ends[d.id as usize].contains(&c.id)
                                    && close(&d.point, &c.point)
                            }
                            Feature::Face => false,
                        })
                    }),
                    _ => false,
                };
                if !keep || hits.iter().any(|h| close(&h.point, &c.point)) {
                    continue;
                }
                let (normal, gap) = match c.feature {
                    Feature::Face => {
                        let n = self.normals[c.triangle as usize];
                        if c.distance >= 0.0 {
                            (-n, c.distance)
                        } else {
                            (n, -c.distance)
                        }
                    }
                    _ => ((c.point - p) / c.distance, c.distance),
                };
                if !(gap > 0.0) {
                    continue; // the centre on the surface: no direction to push along
                }
                hits.push(MeshHit {
                    point: c.point,
                    normal,
                    overlap: radius - gap,
                });
            }
        }
    }
}
