//! Triangle-mesh walls against closed forms and against the plane they tile.

use engine::contact::friction::CoulombParams;
use engine::contact::normal::{LinearParams, LudingParams};
use engine::contact::{LawSpec, NormalModel, TangentialModel};
use engine::observe::{Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::wall::{MeshError, MeshGrid, TriangleMesh, Wall};
use engine::Vec3;

fn spring(k: f64, mu: f64) -> CoulombParams {
    CoulombParams {
        stiffness: k,
        damping: 1.0e-4,
        mu_static: mu,
        mu_dynamic: Some(0.8 * mu),
    }
}

/// Luding's law with sliding, rolling and torsion.
fn full_law() -> LawSpec {
    LawSpec {
        normal: NormalModel::Luding(LudingParams {
            k1: 1000.0,
            k2_max: 3000.0,
            kc: 300.0,
            phi_f: 0.05,
            damping: 2.0e-3,
            constant_k2: false,
            limit_force: false,
            wall_contacts: Default::default(),
        }),
        tangential: Some(TangentialModel::Sliding(spring(300.0, 0.5))),
        rolling: Some(spring(100.0, 0.1)),
        torsion: Some(spring(100.0, 0.1)),
        friction_load: Default::default(),
    }
}

/// The linear law with sliding friction of `cases/friction/sliding-to-rolling.toml`.
fn sliding_law() -> LawSpec {
    LawSpec {
        normal: NormalModel::Linear(LinearParams {
            stiffness: 1.0e4,
            damping: None,
            restitution: Some(0.5),
            limit_force: false,
            restitution_rule: Default::default(),
        }),
        tangential: Some(TangentialModel::Sliding(CoulombParams {
            stiffness: 2857.0,
            damping: 4.0e-2,
            mu_static: 0.4,
            mu_dynamic: Some(0.3),
        })),
        rolling: None,
        torsion: None,
        friction_load: Default::default(),
    }
}

/// The square [−h, h]² at z = 0 cut into n × n squares of two triangles each.
fn tiled_floor(h: f64, n: usize) -> Vec<[Vec3; 3]> {
    let s = 2.0 * h / n as f64;
    let p = |i: usize, j: usize| Vec3::new(-h + i as f64 * s, -h + j as f64 * s, 0.0);
    let mut t = Vec::new();
    for i in 0..n {
        for j in 0..n {
            t.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            t.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    t
}

/// The unit cube's 12 triangles.
fn cube() -> Vec<[Vec3; 3]> {
    let c = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
    let mut t = Vec::new();
    for a in 0..3 {
        for side in [0.0, 1.0] {
            let at = |u: f64, v: f64| {
                let mut p = [0.0; 3];
                p[a] = side;
                p[(a + 1) % 3] = u;
                p[(a + 2) % 3] = v;
                c(p[0], p[1], p[2])
            };
            t.push([at(0.0, 0.0), at(1.0, 0.0), at(1.0, 1.0)]);
            t.push([at(0.0, 0.0), at(1.0, 1.0), at(0.0, 1.0)]);
        }
    }
    t
}

/// A 1 mm glass sphere (ρ = 2000 kg/m³) at x with velocity v and spin w.
fn glass(x: Vec3, v: Vec3, w: Vec3) -> ParticleInit {
    ParticleInit {
        position: x,
        velocity: v,
        angular_velocity: w,
        radius: 5.0e-4,
        density: 2000.0,
        material: 0,
    }
}

fn scene(particles: ParticleState, law: LawSpec, dt: f64, steps: u64) -> Scene {
    let mut s = Scene::new(particles, law, dt, steps);
    s.elastic = vec![None, Some(engine::material::Elastic::RIGID)];
    s.gravity = Vec3::new(0.0, 0.0, -9.81);
    s
}

fn with_plane(mut s: Scene) -> Scene {
    s.walls = vec![Wall::new("floor", Vec3::zeros(), Vec3::z(), 1).unwrap()];
    s
}

fn with_mesh(mut s: Scene, triangles: &[[Vec3; 3]], velocity: Vec3) -> Scene {
    let mut m = TriangleMesh::new("floor", triangles, 1).unwrap();
    m.velocity = velocity;
    s.meshes = vec![m];
    s
}

#[derive(Default)]
struct Record {
    velocity: Vec<Vec<Vec3>>,
    spin: Vec<Vec<Vec3>>,
    position: Vec<Vec<Vec3>>,
    contacts: Vec<usize>,
    elastic_energy: Vec<f64>,
    mesh_force: Vec<Vec3>,
    mesh_torque: Vec<Vec3>,
}

impl Observer for Record {
    fn observe(&mut self, view: &StepView<'_>) {
        self.velocity.push(view.state.velocity.clone());
        self.spin.push(view.state.angular_velocity.clone());
        self.position.push(view.state.position.clone());
        self.contacts.push(view.contacts);
        self.elastic_energy.push((view.elastic_energy)());
        self.mesh_force
            .push(view.mesh_forces.first().copied().unwrap_or_default());
        self.mesh_torque
            .push(view.mesh_torques.first().copied().unwrap_or_default());
    }
}

fn record(scene: &Scene) -> Record {
    let mut r = Record::default();
    run(scene, &mut r).unwrap();
    r
}

/// The largest |a − b| over every step and particle, against the largest |a|.
fn worst(a: &[Vec<Vec3>], b: &[Vec<Vec3>]) -> (f64, f64) {
    let mut d: f64 = 0.0;
    let mut m: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        for (p, q) in x.iter().zip(y) {
            d = d.max((p - q).norm());
            m = m.max(p.norm());
        }
    }
    (d, m)
}

fn assert_same(plane: &Record, mesh: &Record) {
    assert_eq!(plane.velocity.len(), mesh.velocity.len());
    assert_eq!(
        plane.contacts, mesh.contacts,
        "one contact per sphere, as on the plane"
    );
    for (name, a, b) in [
        ("velocity", &plane.velocity, &mesh.velocity),
        ("spin", &plane.spin, &mesh.spin),
        ("position", &plane.position, &mesh.position),
    ] {
        let (d, m) = worst(a, b);
        assert!(
            d <= 1e-12 * m,
            "{name}: the mesh differs by {d:e} (largest {m:e})"
        );
    }
    // The springs' energy too: a face contact is the plane's, so its energy is the plane's.
    let largest = plane.elastic_energy.iter().fold(0.0f64, |m, e| m.max(*e));
    assert!(largest > 0.0, "the spheres touch the plane");
    for (step, (a, b)) in plane
        .elastic_energy
        .iter()
        .zip(&mesh.elastic_energy)
        .enumerate()
    {
        assert!(
            (a - b).abs() <= 1e-12 * largest,
            "step {step}: elastic energy {b:e} on the mesh, {a:e} on the plane"
        );
    }
}

#[test]
fn spheres_bouncing_on_a_tiled_floor_move_as_on_the_plane() {
    let mut particles = ParticleState::default();
    for (x, v, w) in [
        (
            Vec3::new(1.0e-5, 2.0e-5, 6.0e-4),
            Vec3::new(0.3, 0.1, -0.4),
            Vec3::new(0.0, 300.0, 50.0),
        ),
        (
            Vec3::new(1.5e-3, 1.0e-4, 5.5e-4),
            Vec3::new(-0.4, 0.2, -0.2),
            Vec3::new(100.0, 0.0, -80.0),
        ),
        (
            Vec3::new(-4.0e-4, -1.1e-3, 7.0e-4),
            Vec3::new(0.1, -0.5, -0.3),
            Vec3::new(-50.0, 20.0, 200.0),
        ),
    ] {
        particles.push_sphere(glass(x, v, w));
    }
    let base = scene(particles, full_law(), 1.0e-7, 8000);
    let plane = record(&with_plane(base.clone()));
    // Squares of 0.2 mm: each sphere crosses several seams and diagonals while it touches.
    let mesh = record(&with_mesh(base, &tiled_floor(4.0e-3, 40), Vec3::zeros()));
    for k in 0..3 {
        let lowest = plane
            .position
            .iter()
            .map(|x| x[k].z)
            .fold(f64::INFINITY, f64::min);
        assert!(lowest < 5.0e-4, "sphere {k} touches the floor: {lowest:e}");
    }
    assert_same(&plane, &mesh);
}

#[test]
fn a_sphere_slides_then_rolls_across_seams_as_on_the_plane() {
    let mut particles = ParticleState::default();
    particles.push_sphere(glass(
        Vec3::new(0.0, 3.0e-5, 4.999989726992e-4),
        Vec3::new(0.1, 0.0, 0.0),
        Vec3::zeros(),
    ));
    let base = scene(particles, sliding_law(), 5.0e-7, 40_000);
    let plane = record(&with_plane(base.clone()));
    let mesh = record(&with_mesh(base, &tiled_floor(4.0e-3, 40), Vec3::zeros()));
    let travelled = mesh.position.last().unwrap()[0].x;
    assert!(
        travelled > 1.0e-3,
        "crosses at least 5 seams: {travelled:e} m"
    );
    assert_same(&plane, &mesh);
    // And it ends rolling at 5/7 of its speed (Coulomb sliding, then rolling).
    let v = mesh.velocity.last().unwrap()[0].x;
    assert!(
        (v - 0.1 * 5.0 / 7.0).abs() < 1e-3 * 0.1,
        "rolling speed {v}"
    );
}

#[test]
fn a_sphere_on_a_moving_belt_ends_rolling_at_two_sevenths_of_its_speed() {
    // A sphere at rest on a floor mesh that moves at u along x: friction drives it until its
    // contact point moves with the belt, v − ω r = u with m(v − 0) = −(I/r)(ω − 0): v = 2u/7.
    let u = 0.05;
    let mut particles = ParticleState::default();
    particles.push_sphere(glass(
        Vec3::new(0.0, 0.0, 4.999989726992e-4),
        Vec3::zeros(),
        Vec3::zeros(),
    ));
    let base = scene(particles, sliding_law(), 5.0e-7, 20_000);
    let r = record(&with_mesh(
        base,
        &tiled_floor(4.0e-3, 10),
        Vec3::new(u, 0.0, 0.0),
    ));
    let v = r.velocity.last().unwrap()[0].x;
    assert!(
        (v - 2.0 * u / 7.0).abs() < 1e-3 * u,
        "v = {v}, expected {}",
        2.0 * u / 7.0
    );
}

#[test]
fn the_force_and_torque_on_a_mesh_are_the_weight_it_carries() {
    let mut particles = ParticleState::default();
    let (x0, y0) = (1.3e-3, -0.7e-3);
    particles.push_sphere(glass(
        Vec3::new(x0, y0, 5.2e-4),
        Vec3::zeros(),
        Vec3::zeros(),
    ));
    let s = with_mesh(
        scene(particles, sliding_law(), 5.0e-7, 40_000),
        &tiled_floor(4.0e-3, 6),
        Vec3::zeros(),
    );
    let m = s.particles.mass[0];
    let r = record(&s);
    let w = m * 9.81;
    let f = r.mesh_force.last().unwrap();
    let t = r.mesh_torque.last().unwrap();
    assert!((f - Vec3::new(0.0, 0.0, -w)).norm() < 1e-6 * w, "{f:?}");
    let expected = Vec3::new(-y0 * w, x0 * w, 0.0);
    assert!(
        (t - expected).norm() < 1e-6 * w * x0.abs(),
        "{t:?} against {expected:?}"
    );
}

fn contacts(mesh: &TriangleMesh, p: Vec3, r: f64) -> Vec<(Vec3, f64)> {
    let grid = MeshGrid::new(mesh, r);
    let (mut scratch, mut hits) = (Vec::new(), Vec::new());
    mesh.contacts(&grid, &p, r, 0.0, &mut scratch, &mut hits);
    hits.iter().map(|h| (h.normal, h.overlap)).collect()
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).norm() < 1e-12
}

#[test]
fn a_cube_gives_one_contact_at_a_face_an_edge_or_a_vertex_from_outside() {
    let cube = TriangleMesh::new("cube", &cube(), 0).unwrap();
    let r = 0.2;
    let s2 = 2f64.sqrt();
    let s3 = 3f64.sqrt();
    let cases = [
        // over the top face's diagonal seam
        (Vec3::new(0.5, 0.5, 1.1), Vec3::new(0.0, 0.0, -1.0), 0.1),
        // over the top face, near its edge with the side x = 1
        (Vec3::new(0.95, 0.5, 1.1), Vec3::new(0.0, 0.0, -1.0), 0.1),
        // beyond the edge x = y = 1
        (
            Vec3::new(1.1, 1.1, 0.5),
            Vec3::new(-1.0, -1.0, 0.0) / s2,
            r - 0.1 * s2,
        ),
        // beyond the corner (1, 1, 1)
        (
            Vec3::new(1.1, 1.1, 1.1),
            Vec3::new(-1.0, -1.0, -1.0) / s3,
            r - 0.1 * s3,
        ),
    ];
    for (p, normal, overlap) in cases {
        let c = contacts(&cube, p, r);
        assert_eq!(c.len(), 1, "{p:?}: {c:?}");
        assert!(close(c[0].0, normal), "{p:?}: normal {:?}", c[0].0);
        assert!(
            (c[0].1 - overlap).abs() < 1e-12,
            "{p:?}: overlap {}",
            c[0].1
        );
    }
    assert!(contacts(&cube, Vec3::new(1.3, 1.3, 1.3), r).is_empty());
}

#[test]
fn inside_a_cube_a_sphere_touches_each_face_of_a_corner() {
    let cube = TriangleMesh::new("cube", &cube(), 0).unwrap();
    let mut c = contacts(&cube, Vec3::new(0.1, 0.1, 0.1), 0.2);
    c.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.0.y.total_cmp(&b.0.y)));
    assert_eq!(c.len(), 3, "{c:?}");
    for (k, (n, overlap)) in c.iter().enumerate() {
        let mut e = Vec3::zeros();
        e[k] = -1.0;
        assert!(close(*n, e), "{n:?}");
        assert!((overlap - 0.1).abs() < 1e-12);
    }
    assert_eq!(contacts(&cube, Vec3::new(0.1, 0.1, 0.5), 0.2).len(), 2);
    assert_eq!(contacts(&cube, Vec3::new(0.5, 0.5, 0.5), 0.2).len(), 0);
}

#[test]
fn over_the_centre_of_a_flat_fan_a_sphere_touches_once() {
    // Eight triangles around the origin: the sphere sits over their common vertex.
    let ring = |k: usize| {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        Vec3::new(a.cos(), a.sin(), 0.0)
    };
    let fan: Vec<[Vec3; 3]> = (0..8)
        .map(|k| [Vec3::zeros(), ring(k), ring(k + 1)])
        .collect();
    let mesh = TriangleMesh::new("fan", &fan, 0).unwrap();
    for p in [
        Vec3::new(0.0, 0.0, 0.1),
        Vec3::new(1e-17, -1e-17, 0.1),
        Vec3::new(0.3, 0.0, 0.1),
    ] {
        let c = contacts(&mesh, p, 0.2);
        assert_eq!(c.len(), 1, "{p:?}: {c:?}");
        assert!(close(c[0].0, Vec3::new(0.0, 0.0, -1.0)));
    }
    // From below as from above: the mesh is two-sided.
    let c = contacts(&mesh, Vec3::new(0.2, 0.1, -0.1), 0.2);
    assert_eq!(c.len(), 1);
    assert!(close(c[0].0, Vec3::new(0.0, 0.0, 1.0)));
}

#[test]
fn degenerate_and_empty_meshes_are_refused() {
    let z = Vec3::zeros();
    let x = Vec3::x();
    assert_eq!(
        TriangleMesh::new("m", &[], 0).unwrap_err(),
        MeshError::Empty
    );
    let e = TriangleMesh::new("m", &[[z, x, Vec3::y()], [z, x, 2.0 * x]], 0).unwrap_err();
    assert!(
        matches!(e, MeshError::Degenerate { triangle: 1, .. }),
        "{e:?}"
    );
    let e = TriangleMesh::new("m", &[[z, x, x]], 0).unwrap_err();
    assert!(matches!(e, MeshError::Degenerate { triangle: 0, .. }));
    let e = TriangleMesh::new("m", &[[z, x, Vec3::new(f64::NAN, 0.0, 0.0)]], 0).unwrap_err();
    assert_eq!(e, MeshError::NotFinite { triangle: 0 });
    assert!(e.to_string().contains("triangle 0"));
}

/// Runs the scene, reversing the particles' order in memory at each step in `at`; returns each
/// particle's velocity and spin by id at the end.
fn reversed(scene: &Scene, at: &[u64]) -> Vec<(Vec3, Vec3)> {
    let mut sim = scene.stepper().unwrap();
    sim.start().unwrap();
    let n = scene.particles.len();
    for k in 0..scene.steps {
        if at.contains(&k) {
            sim.reorder(&(0..n).rev().collect::<Vec<_>>());
        }
        sim.step().unwrap();
    }
    let s = sim.state();
    let mut out = vec![(Vec3::zeros(), Vec3::zeros()); n];
    for (k, &id) in s.id.iter().enumerate() {
        out[id as usize] = (s.velocity[k], s.angular_velocity[k]);
    }
    out
}

#[test]
fn mesh_contacts_keep_their_history_when_the_particles_are_reordered() {
    // Spheres thrown sideways onto the floor in a row: they slide while in contact, so their
    // springs carry the friction force from step to step.
    let mut particles = ParticleState::default();
    for k in 0..12 {
        particles.push_sphere(glass(
            Vec3::new(1.05e-3 * k as f64 - 6.0e-3, 0.0, 4.99999e-4),
            Vec3::new(0.01 * k as f64, 0.02 * (k % 3) as f64, 0.0),
            Vec3::new(0.0, 0.0, 30.0 * k as f64),
        ));
    }
    let s = with_mesh(
        scene(particles, sliding_law(), 5.0e-7, 3000),
        &tiled_floor(8.0e-3, 30),
        Vec3::zeros(),
    );
    let straight = reversed(&s, &[]);
    let twice = reversed(&s, &[1000, 1001, 2001]);
    assert_eq!(straight, twice, "bitwise the same motion");
}
