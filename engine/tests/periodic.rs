//! Periodic boxes: a collision across a face is the collision in the middle of the box, a
//! periodic gas conserves momentum, and a contact keeps its friction history while one of its
//! particles wraps around.

use engine::boundary::PeriodicBox;
use engine::contact::friction::CoulombParams;
use engine::contact::normal::LinearParams;
use engine::contact::{LawSpec, NormalModel, TangentialModel};
use engine::dimension::Dimension;
use engine::observe::{Body, Observer, StepView};
use engine::simulation::{run, RunError, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::Vec3;

const R: f64 = 5.0e-4;
const L: f64 = 6.0e-3;

fn law(mu: f64) -> LawSpec {
    LawSpec {
        normal: NormalModel::Linear(LinearParams {
            stiffness: 1000.0,
            damping: None,
            restitution: Some(0.8),
            limit_force: false,
            restitution_rule: Default::default(),
        }),
        tangential: (mu > 0.0).then_some(TangentialModel::Sliding(CoulombParams {
            stiffness: 285.7,
            damping: 0.0,
            mu_static: mu,
            mu_dynamic: None,
        })),
        rolling: None,
        torsion: None,
        friction_load: Default::default(),
    }
}

fn full_box() -> PeriodicBox {
    PeriodicBox::new(Vec3::zeros(), Vec3::repeat(L), [true; 3])
}

fn sphere(x: Vec3, v: Vec3, w: Vec3) -> ParticleInit {
    ParticleInit {
        position: x,
        velocity: v,
        angular_velocity: w,
        radius: R,
        density: 2000.0,
        material: 0,
    }
}

/// Per step: the contact's normal force, its force vector on the first particle, the
/// particles' velocities, and whether a particle had wrapped.
#[derive(Default)]
struct Trace {
    normal: Vec<f64>,
    force: Vec<Vec3>,
    velocity: Vec<[Vec3; 2]>,
    wrapped: bool,
}

impl Observer for Trace {
    fn observe(&mut self, view: &StepView<'_>) {
        let c = view.contacts().find(|c| matches!(c.b, Body::Particle(_)));
        // The force on the scene's particle 0, whichever body of the pair it is now.
        let sign = c.map_or(1.0, |c| if c.a == view.index(0) { 1.0 } else { -1.0 });
        self.normal.push(c.map_or(0.0, |c| c.normal_force));
        self.force
            .push(c.map_or(Vec3::zeros(), |c| sign * c.force_on_a));
        let v = &view.state.velocity;
        self.velocity.push([v[view.index(0)], v[view.index(1)]]);
        self.wrapped |= view.image.iter().any(|i| *i != [0; 3]);
    }
}

fn two_spheres(
    x0: Vec3,
    x1: Vec3,
    v: [Vec3; 2],
    w: [Vec3; 2],
    mu: f64,
    periodic: bool,
    skin: f64,
) -> Trace {
    let mut particles = ParticleState::default();
    particles.push_sphere(sphere(x0, v[0], w[0]));
    particles.push_sphere(sphere(x1, v[1], w[1]));
    let mut scene = Scene::new(particles, law(mu), 2.0e-7, 4000);
    scene.skin = Some(skin);
    scene.periodic = periodic.then(full_box);
    let mut trace = Trace::default();
    run(&scene, &mut trace).unwrap();
    trace
}

fn largest(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, f64::max)
}

/// Two spheres meet head-on through the x faces; the same spheres meet in the middle. The
/// normal force at every step agrees to round-off of the positions (their magnitudes differ by
/// L), and so do the velocities after the collision: the same restitution.
#[test]
fn a_collision_across_a_face_is_the_collision_in_the_middle() {
    let v = [Vec3::new(-0.5, 0.0, 0.0), Vec3::new(0.5, 0.0, 0.0)];
    let w = [Vec3::zeros(); 2];
    // Contact starts between steps (516.65 steps away), not at a tie of round-off.
    let gap = 2.0 * R + 1.0333e-4;
    // The first sphere starts 2e-5 m inside the face it moves towards, and crosses it.
    let across = two_spheres(
        Vec3::new(2.0e-5, 3.0e-3, 3.0e-3),
        Vec3::new(2.0e-5 - gap + L, 3.0e-3, 3.0e-3),
        v,
        w,
        0.0,
        true,
        2.0e-5,
    );
    let middle = two_spheres(
        Vec3::new(3.0e-3, 3.0e-3, 3.0e-3),
        Vec3::new(3.0e-3 - gap, 3.0e-3, 3.0e-3),
        v,
        w,
        0.0,
        false,
        2.0e-5,
    );
    let peak = largest(middle.normal.iter().copied());
    assert!(peak > 0.0, "the spheres collide");
    let touching = |t: &Trace| t.normal.iter().filter(|f| **f > 0.0).count();
    assert_eq!(touching(&across), touching(&middle));
    let diff = largest(
        across
            .normal
            .iter()
            .zip(&middle.normal)
            .map(|(a, b)| (a - b).abs()),
    );
    assert!(
        diff <= 1e-9 * peak,
        "force curves differ by {diff} of {peak}"
    );
    let (a, b) = (
        across.velocity.last().unwrap(),
        middle.velocity.last().unwrap(),
    );
    let e_across = (a[1] - a[0]).x / (v[0] - v[1]).x;
    let e_middle = (b[1] - b[0]).x / (v[0] - v[1]).x;
    // The nominal e to the time step's error at t_c/Δt ≈ 360 (the collision cases' 1e-3).
    assert!((e_across - 0.8).abs() < 1e-3, "e = {e_across}");
    assert!(
        (e_across - e_middle).abs() < 1e-12,
        "{e_across} vs {e_middle}"
    );
    assert!(across.wrapped, "a sphere crossed the face");
}

/// An oblique, frictional collision of two spheres that drift together along y through the
/// y faces while they touch: the list is rebuilt and a sphere wraps during the contact. The
/// tangential force keeps its spring (a lost spring would jump to zero) and follows the same
/// collision in the middle of the box.
#[test]
fn a_contact_keeps_its_friction_history_while_a_particle_wraps() {
    let drift = Vec3::new(0.0, 4.0, 0.0);
    let v = [
        drift + Vec3::new(-0.3, 0.0, 0.2),
        drift + Vec3::new(0.3, 0.0, -0.2),
    ];
    let w = [Vec3::new(0.0, 0.0, 100.0), Vec3::zeros()];
    let gap = Vec3::new(2.0 * R + 5.0e-5, 0.0, 0.0);
    // The pair touches from about step 420 to step 780 and moves 8e-7 m per step along y:
    // both spheres leave through y = L at step 500 and wrap at the next rebuild.
    let y0 = L - 4.0e-4;
    let across = two_spheres(
        Vec3::new(3.0e-3, y0, 3.0e-3),
        Vec3::new(3.0e-3, y0, 3.0e-3) - gap,
        v,
        w,
        0.5,
        true,
        2.0e-5,
    );
    let y1 = 2.0e-3;
    let middle = two_spheres(
        Vec3::new(3.0e-3, y1, 3.0e-3),
        Vec3::new(3.0e-3, y1, 3.0e-3) - gap,
        v,
        w,
        0.5,
        false,
        2.0e-5,
    );
    assert!(across.wrapped, "a sphere crossed the face during the run");
    let tangential = |t: &Trace| -> Vec<f64> {
        t.force
            .iter()
            .map(|f| Vec3::new(0.0, f.y, f.z).norm())
            .collect()
    };
    let (ta, tm) = (tangential(&across), tangential(&middle));
    let peak = largest(tm.iter().copied());
    assert!(peak > 1e-4, "the contact carries friction: {peak} N");
    let diff = largest(ta.iter().zip(&tm).map(|(a, b)| (a - b).abs()));
    assert!(
        diff <= 1e-9 * peak,
        "tangential forces differ by {diff} of {peak}"
    );
    // The contact lasted across the wrap: touching at the step the sphere crossed.
    let touching: Vec<bool> = across.normal.iter().map(|f| *f > 0.0).collect();
    let crossing_step = ((L - y0) / (drift.y * 2.0e-7)) as usize;
    assert!(touching[crossing_step], "in contact when the sphere wraps");
}

/// A dense frictional gas in a fully periodic box, with spins: every pair force cancels, so
/// the total momentum stays what it was to round-off, through many wraps.
#[test]
fn momentum_is_conserved_in_a_periodic_gas() {
    let mut state = 99u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut particles = ParticleState::default();
    let per_side = 5;
    let a = L / per_side as f64;
    for k in 0..per_side * per_side * per_side {
        let (i, j, l) = (
            k % per_side,
            (k / per_side) % per_side,
            k / (per_side * per_side),
        );
        let x = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, l as f64 + 0.5) * a;
        let v = Vec3::new(rnd(), rnd(), rnd()) * 2.0;
        let w = Vec3::new(rnd(), rnd(), rnd()) * 500.0;
        particles.push_sphere(sphere(x, v, w));
    }
    let mut scene = Scene::new(particles, law(0.5), 2.0e-7, 20_000);
    scene.periodic = Some(full_box());
    struct Momentum {
        first: Option<Vec3>,
        worst: f64,
        scale: f64,
        wraps: bool,
        contacts: usize,
    }
    impl Observer for Momentum {
        fn observe(&mut self, view: &StepView<'_>) {
            let p = view.state.momentum();
            let first = *self.first.get_or_insert(p);
            if self.scale == 0.0 {
                let s = view.state;
                self.scale = s
                    .mass
                    .iter()
                    .zip(&s.velocity)
                    .map(|(m, v)| m * v.norm())
                    .sum();
            }
            self.worst = self.worst.max((p - first).norm());
            self.wraps |= view.image.iter().any(|i| *i != [0; 3]);
            self.contacts += view.contacts().count();
        }
    }
    let mut m = Momentum {
        first: None,
        worst: 0.0,
        scale: 0.0,
        wraps: false,
        contacts: 0,
    };
    run(&scene, &mut m).unwrap();
    assert!(m.wraps && m.contacts > 1000, "a colliding gas that wraps");
    assert!(
        m.worst <= 1e-13 * m.scale,
        "ΔP = {} of Σm|v| = {}",
        m.worst,
        m.scale
    );
}

/// Boxes the engine cannot run: shorter than twice a pair's reach, and periodic in y in 2D.
#[test]
fn a_box_too_small_or_periodic_out_of_the_plane_is_refused() {
    let mut particles = ParticleState::default();
    particles.push_sphere(sphere(Vec3::repeat(1.0e-3), Vec3::zeros(), Vec3::zeros()));
    let mut scene = Scene::new(particles.clone(), law(0.0), 1.0e-7, 10);
    scene.skin = Some(2.0e-4);
    scene.periodic = Some(PeriodicBox::new(
        Vec3::zeros(),
        Vec3::repeat(2.4e-3),
        [true; 3],
    ));
    let Err(RunError::InvalidScene(e)) = run(&scene, &mut engine::observe::NoObserver) else {
        panic!("a box of 2.4 mm for a reach of 1.2 mm runs");
    };
    assert!(e.contains("along x") && e.contains("ambiguous"), "{e}");
    scene.periodic = Some(PeriodicBox::new(
        Vec3::zeros(),
        Vec3::repeat(L),
        [false, true, false],
    ));
    scene.dimension = Dimension::Two;
    let Err(RunError::InvalidScene(e)) = run(&scene, &mut engine::observe::NoObserver) else {
        panic!("a 2D box periodic in y runs");
    };
    assert!(e.contains("along y in 2D"), "{e}");
}
