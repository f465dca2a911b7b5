//! An observer can end a run early (an interrupted caller): the run stops after the step it
//! asked at (or the next, when that step had drifted ahead), and reports the steps it did.

use engine::contact::normal::LinearParams;
use engine::contact::{LawSpec, NormalModel};
use engine::observe::{Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::Vec3;

struct StopAt {
    at: u64,
    seen: Vec<u64>,
    /// Whether it reads the particles after each step (else the run drifts ahead).
    reads: bool,
}

impl Observer for StopAt {
    fn reads_state(&self, _step: u64) -> bool {
        self.reads
    }

    fn observe(&mut self, view: &StepView<'_>) {
        self.seen.push(view.step);
    }
    fn stop(&self) -> bool {
        self.seen.last() == Some(&self.at)
    }
}

#[test]
fn an_observer_that_asks_to_stop_ends_the_run_at_that_step() {
    let mut particles = ParticleState::default();
    particles.push_sphere(ParticleInit {
        position: Vec3::zeros(),
        velocity: Vec3::new(1.0, 0.0, 0.0),
        angular_velocity: Vec3::zeros(),
        radius: 5.0e-4,
        density: 2000.0,
        material: 0,
    });
    let law = LawSpec {
        normal: NormalModel::Linear(LinearParams {
            stiffness: 1000.0,
            damping: None,
            restitution: None,
            limit_force: false,
            restitution_rule: Default::default(),
        }),
        tangential: None,
        rolling: None,
        torsion: None,
        friction_load: Default::default(),
    };
    let scene = Scene::new(particles, law, 1.0e-6, 1000);
    let mut observer = StopAt {
        at: 37,
        seen: Vec::new(),
        reads: true,
    };
    let stats = run(&scene, &mut observer).unwrap();
    assert_eq!(stats.steps, 37);
    assert_eq!(observer.seen, (0..=37).collect::<Vec<_>>());
    // An observer that reads no step's particles: step 37 drifted ahead into step 38, which the
    // run finishes before it stops.
    let mut blind = StopAt {
        at: 37,
        seen: Vec::new(),
        reads: false,
    };
    assert_eq!(run(&scene, &mut blind).unwrap().steps, 38);
    assert_eq!(blind.seen, (0..=38).collect::<Vec<_>>());
    // Asked at the start, it runs no step at all.
    let mut at_start = StopAt {
        at: 0,
        seen: Vec::new(),
        reads: true,
    };
    assert_eq!(run(&scene, &mut at_start).unwrap().steps, 0);
}
