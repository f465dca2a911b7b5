//! A run stopped at a checkpoint and resumed from it is bitwise identical to a run that never
//! stopped (issue 20): the same state after every step, for laws with history (Luding's δ_max,
//! sliding and rolling springs), a stress-controlled wall and a staged one, Gear's integrator,
//! and a periodic box whose particles are sorted in space at every rebuild.

mod common;

use engine::boundary::PeriodicBox;
use engine::contact::friction::CoulombParams;
use engine::contact::normal::{LinearParams, LudingParams};
use engine::contact::{LawSpec, NormalModel, TangentialModel};
use engine::integrate::IntegratorKind;
use engine::observe::{Observer, StepView};
use engine::simulation::{resume, run, Checkpoint, Scene, SpatialSort};
use engine::state::{ParticleInit, ParticleState};
use engine::wall::{Pressure, StressControl, Wall, WallArea, WallControl, WallStage};
use engine::Vec3;

const STEPS: u64 = 2400;

fn spring(stiffness: f64, mu: f64) -> CoulombParams {
    CoulombParams {
        stiffness,
        damping: 1.0e-4,
        mu_static: mu,
        mu_dynamic: Some(0.8 * mu),
    }
}

fn luding() -> NormalModel {
    NormalModel::Luding(LudingParams {
        k1: 1000.0,
        k2_max: 5000.0,
        kc: 500.0,
        phi_f: 0.05,
        damping: 1.0e-3,
        constant_k2: false,
        limit_force: false,
        wall_contacts: Default::default(),
    })
}

/// A polydisperse column of 6 × 6 × 12 spheres falling onto a floor, between a fixed wall and a
/// stress-controlled one whose pressure steps up at step 1500.
fn scene(normal: NormalModel) -> Scene {
    let particles = common::sphere_column([6, 6, 12], 7, Some(50.0));
    let wall = |name: &str, p: Vec3, n: Vec3, k| Wall::new(name, p, n, k).unwrap();
    let servo = |p: f64| {
        WallControl::Stress(StressControl {
            pressure: Pressure::Constant(p),
            mass: 1.0e-3,
            damping: 0.1,
            area: WallArea::Constant(1.0e-4),
        })
    };
    let law = LawSpec {
        normal,
        tangential: Some(TangentialModel::Sliding(spring(285.7, 0.5))),
        rolling: Some(spring(100.0, 0.1)),
        torsion: Some(spring(100.0, 0.1)),
        friction_load: Default::default(),
    };
    Scene {
        walls: vec![
            wall("floor", Vec3::zeros(), Vec3::z(), 1),
            wall("x0", Vec3::zeros(), Vec3::x(), 1),
            wall("x1", Vec3::repeat(0.0068), -Vec3::x(), 1),
        ],
        elastic: vec![None, Some(engine::material::Elastic::RIGID)],
        gravity: Vec3::new(0.0, 0.0, -9.81),
        wall_controls: vec![WallControl::Fixed, WallControl::Fixed, servo(100.0)],
        meshes: Vec::new(),
        wall_stages: vec![WallStage {
            start_step: 1500,
            controls: vec![WallControl::Fixed, WallControl::Fixed, servo(300.0)],
        }],
        spatial_sort: SpatialSort::Always,
        ..Scene::new(particles, law, 1.0e-6, STEPS)
    }
}

fn linear() -> NormalModel {
    NormalModel::Linear(LinearParams {
        stiffness: 1000.0,
        damping: None,
        restitution: Some(0.5),
        limit_force: false,
        restitution_rule: Default::default(),
    })
}

/// The state after every step, as bits, by particle id; and a checkpoint where asked.
#[derive(Default)]
struct Record {
    rows: Vec<Vec<u64>>,
    stop_after: Option<u64>,
    checkpoint: Option<Checkpoint>,
}

impl Observer for Record {
    fn observe(&mut self, v: &StepView<'_>) {
        let s = v.state;
        let mut row = vec![v.step];
        for id in 0..s.len() {
            let i = v.index(id);
            for x in [
                s.position[i],
                s.velocity[i],
                s.angular_velocity[i],
                s.force[i],
                s.torque[i],
            ] {
                row.extend(x.iter().map(|c| c.to_bits()));
            }
            if let Some(image) = v.image.get(i) {
                row.extend(image.map(|k| k as u64));
            }
        }
        row.extend(
            v.walls
                .iter()
                .flat_map(|w| w.point.iter().map(|c| c.to_bits())),
        );
        row.extend(
            v.wall_forces
                .iter()
                .flat_map(|f| f.iter().map(|c| c.to_bits())),
        );
        row.extend(
            v.mesh_forces
                .iter()
                .chain(v.mesh_torques)
                .flat_map(|f| f.iter().map(|c| c.to_bits())),
        );
        row.push((v.elastic_energy)().to_bits());
        self.rows.push(row);
    }
    fn stop(&self) -> bool {
        self.stop_after
            .is_some_and(|k| self.rows.last().is_some_and(|r| r[0] >= k))
    }
    fn checkpoint_due(&self, _step: u64, stopping: bool) -> bool {
        stopping
    }
    fn checkpoint(&mut self, checkpoint: Checkpoint) {
        self.checkpoint = Some(checkpoint);
    }
}

/// Runs the scene straight through, then stopped after step `at` and resumed from its
/// checkpoint (through bytes, as a file would carry it), and asserts the two agree bit for bit.
fn assert_resumes_bitwise(scene: &Scene, at: u64) {
    let mut straight = Record::default();
    run(scene, &mut straight).unwrap();
    let mut first = Record {
        stop_after: Some(at),
        ..Record::default()
    };
    let stats = run(scene, &mut first).unwrap();
    assert_eq!(stats.steps, at);
    let bytes = postcard::to_stdvec(first.checkpoint.as_ref().unwrap()).unwrap();
    let checkpoint: Checkpoint = postcard::from_bytes(&bytes).unwrap();
    let mut rest = Record::default();
    let stats = resume(scene, &checkpoint, &mut rest).unwrap();
    assert_eq!(stats.steps, STEPS);
    let joined: Vec<_> = first.rows.into_iter().chain(rest.rows).collect();
    assert_eq!(
        joined.len(),
        straight.rows.len(),
        "one row per step, none twice"
    );
    for (a, b) in joined.iter().zip(&straight.rows) {
        assert!(a == b, "step {}: the resumed run differs", a[0]);
    }
}

#[test]
fn luding_with_friction_and_servo_walls_resumes_bitwise() {
    // Stopped before the stage starts and before the column has settled.
    assert_resumes_bitwise(&scene(luding()), 700);
}

#[test]
fn gear_resumes_bitwise_after_the_stage_change() {
    let mut s = scene(linear());
    s.integrator = IntegratorKind::Gear;
    assert_resumes_bitwise(&s, 1800);
}

#[test]
fn periodic_sorted_box_resumes_bitwise() {
    let mut s = scene(luding());
    s.walls.truncate(1);
    s.wall_controls.truncate(1);
    s.wall_stages.clear();
    s.periodic = Some(PeriodicBox::new(
        Vec3::zeros(),
        Vec3::new(0.0068, 0.0068, 1.0),
        [true, true, false],
    ));
    // A drift of 2 m/s carries every particle across the x boundary during the run (4.8 mm
    // in 2400 steps), before and after the checkpoint, so the images count.
    for v in &mut s.particles.velocity {
        v.x += 2.0;
    }
    assert_resumes_bitwise(&s, 1234);
}

/// A sphere column settling on a tilted mesh floor that moves sideways: the mesh contacts'
/// springs (kept per chunk of the particle pass) and the mesh forces go through the checkpoint.
#[test]
fn a_column_on_a_moving_mesh_resumes_bitwise() {
    let mut s = scene(linear());
    s.walls.truncate(2);
    s.wall_controls.truncate(2);
    s.wall_stages.clear();
    let (lo, hi) = (-0.01, 0.02);
    let c = |x: f64, y: f64| Vec3::new(x, y, 1.0e-4 * x);
    let floor = [
        [c(lo, lo), c(hi, lo), c(hi, hi)],
        [c(lo, lo), c(hi, hi), c(lo, hi)],
    ];
    let mut mesh = engine::wall::TriangleMesh::new("floor", &floor, 1).unwrap();
    mesh.velocity = Vec3::new(0.02, 0.0, 0.0);
    s.meshes = vec![mesh];
    s.walls.remove(0);
    s.wall_controls.remove(0);
    s.elastic.push(Some(engine::material::Elastic::RIGID));
    // At step 2200 spheres are bouncing on the mesh (its force is 4.3 mN).
    assert_resumes_bitwise(&s, 2200);
}

#[test]
fn a_checkpoint_resumes_only_its_own_scene() {
    let luding_scene = scene(luding());
    let mut first = Record {
        stop_after: Some(300),
        ..Record::default()
    };
    run(&luding_scene, &mut first).unwrap();
    let checkpoint = first.checkpoint.unwrap();
    let refused = |scene: &Scene, cp: &Checkpoint| {
        let e = resume(scene, cp, &mut Record::default()).unwrap_err();
        e.to_string()
    };
    assert!(refused(&scene(linear()), &checkpoint).contains("law"));
    let mut other_dt = scene(luding());
    other_dt.dt = 2.0e-6;
    assert!(refused(&other_dt, &checkpoint).contains("dt"));
    let mut fewer = scene(luding());
    let mut one = ParticleState::default();
    one.push_sphere(ParticleInit {
        position: Vec3::repeat(1.0e-3),
        velocity: Vec3::zeros(),
        angular_velocity: Vec3::zeros(),
        radius: 5.0e-4,
        density: 2000.0,
        material: 0,
    });
    fewer.particles = one;
    assert!(refused(&fewer, &checkpoint).contains("particles"));
    let mut damaged = checkpoint.clone();
    damaged.state.truncate(damaged.state.len() / 2);
    assert!(refused(&luding_scene, &damaged).contains("decode"));
}
