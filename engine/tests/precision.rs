//! The contact laws in f32 against the same laws in f64.

use engine::contact::friction::{CoulombParams, SlidingFriction};
use engine::contact::normal::{LinearParams, LinearSpringDashpot};
use engine::contact::real::Precision;
use engine::contact::{ContactLaw, Law};
use engine::contact::{LawSpec, NormalModel, TangentialModel};
use engine::observe::{Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::Vec3;

/// Two spheres, head-on and oblique, with sliding friction.
fn scene(precision: Precision) -> Scene {
    let mut particles = ParticleState::default();
    for (x, v) in [
        (Vec3::new(-5.01e-4, 0.0, 0.0), Vec3::new(0.5, 0.1, 0.0)),
        (Vec3::new(5.01e-4, 2.0e-4, 0.0), Vec3::new(-0.5, 0.0, 0.0)),
    ] {
        particles.push_sphere(ParticleInit {
            position: x,
            velocity: v,
            angular_velocity: Vec3::zeros(),
            radius: 5.0e-4,
            density: 2000.0,
            material: 0,
        });
    }
    Scene {
        particles,
        walls: Vec::new(),
        wall_controls: Vec::new(),
        meshes: Vec::new(),
        wall_stages: Vec::new(),
        dimension: Default::default(),
        elastic: vec![None],
        gravity: Vec3::zeros(),
        dt: 1.0e-7,
        steps: 1500,
        law: LawSpec {
            tangential: Some(TangentialModel::Sliding(CoulombParams {
                stiffness: 285.7,
                damping: 0.0,
                mu_static: 0.3,
                mu_dynamic: None,
            })),
            ..LawSpec::normal(NormalModel::Linear(LinearParams {
                stiffness: 1000.0,
                damping: None,
                restitution: Some(0.5),
                limit_force: true,
                restitution_rule: engine::contact::normal::calibrate::RestitutionRule::Realised,
            }))
        },
        skin: None,
        max_overlap_fraction: 0.5,
        integrator: Default::default(),
        precision,
        spatial_sort: Default::default(),
        periodic: None,
    }
}

struct Final(Vec<Vec3>);

impl Observer for Final {
    fn observe(&mut self, v: &StepView<'_>) {
        self.0 = v
            .state
            .velocity
            .iter()
            .chain(&v.state.angular_velocity)
            .copied()
            .collect();
    }
}

/// f32 laws change the outcome of a collision at the level of f32 round-off (relative 1e-8 to
/// 1e-6 after a few hundred evaluations), not more, and they do change it: the f32 path runs.
#[test]
fn f32_laws_agree_with_f64_to_single_precision_round_off() {
    let mut a = Final(Vec::new());
    let mut b = Final(Vec::new());
    run(&scene(Precision::F64), &mut a).unwrap();
    run(&scene(Precision::F32), &mut b).unwrap();
    let scale = a.0.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let worst =
        a.0.iter()
            .zip(&b.0)
            .map(|(x, y)| (x - y).norm() / scale)
            .fold(0.0, f64::max);
    assert!(worst < 1e-5, "f32 departs by {worst:e}");
    assert!(
        worst > 1e-12,
        "f32 gave the f64 result bit for bit: {worst:e}"
    );
}

/// The history of a law with sliding friction is half as large in f32.
#[test]
fn f32_history_is_half_the_size() {
    type L64 = ContactLaw<LinearSpringDashpot<f64>, SlidingFriction<f64>>;
    type L32 = ContactLaw<LinearSpringDashpot<f32>, SlidingFriction<f32>>;
    let h64 = std::mem::size_of::<<L64 as Law>::History>();
    let h32 = std::mem::size_of::<<L32 as Law>::History>();
    assert!(h32 * 2 <= h64 + 8, "{h32} vs {h64} bytes");
}
