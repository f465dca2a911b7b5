//! Wall control modes against closed forms, in 3D and 2D.

use engine::contact::normal::LinearParams;
use engine::contact::{LawSpec, NormalModel};
use engine::dimension::Dimension;
use engine::observe::{stress, Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::wall::Wall;
use engine::wall::{Pressure, StressControl, WallArea, WallControl, WallMotion};
use engine::Vec3;

const K: f64 = 1.0e4;
const R: f64 = 5.0e-4;

/// One particle between a fixed floor and a wall above it.
fn column(dimension: Dimension, control: WallControl, steps: u64) -> Scene {
    let mut particles = ParticleState::default();
    let p = ParticleInit {
        position: Vec3::new(0.0, 0.0, R),
        velocity: Vec3::zeros(),
        angular_velocity: Vec3::zeros(),
        radius: R,
        density: 2000.0,
        material: 0,
    };
    match dimension {
        Dimension::Two => particles.push_disc(p),
        Dimension::Three => particles.push_sphere(p),
    }
    let m = particles.mass[0];
    Scene {
        particles,
        walls: vec![
            Wall::new("floor", Vec3::zeros(), Vec3::z(), 1).unwrap(),
            Wall::new("lid", Vec3::new(0.0, 0.0, 2.0 * R), -Vec3::z(), 2).unwrap(),
        ],
        wall_controls: vec![WallControl::Fixed, control],
        meshes: Vec::new(),
        wall_stages: Vec::new(),
        dimension,
        elastic: vec![
            None,
            Some(engine::material::Elastic::RIGID),
            Some(engine::material::Elastic::RIGID),
        ],
        gravity: Vec3::zeros(),
        // t_c/100 of the particle against one wall.
        dt: std::f64::consts::PI * (m / K).sqrt() / 100.0,
        steps,
        law: LawSpec::normal(NormalModel::Linear(LinearParams {
            stiffness: K,
            damping: None,
            restitution: Some(0.3),
            limit_force: true,
            restitution_rule: engine::contact::normal::calibrate::RestitutionRule::Realised,
        })),
        skin: None,
        max_overlap_fraction: 0.5,
        integrator: Default::default(),
        precision: Default::default(),
        spatial_sort: Default::default(),
        periodic: None,
    }
}

#[derive(Default)]
struct Last {
    lid: f64,
    lid_force: f64,
    lid_speed: f64,
    particle_z: f64,
    sigma_zz: f64,
    time: f64,
    lid_path: Vec<(f64, f64)>,
}

impl Observer for Last {
    fn observe(&mut self, v: &StepView<'_>) {
        self.lid = v.walls[1].point.z;
        self.lid_speed = v.walls[1].velocity.z;
        self.lid_force = v.wall_forces[1].z;
        self.particle_z = v.state.position[0].z;
        self.time = v.time;
        self.lid_path.push((v.time, self.lid));
        // A unit cross-section: V = height × 1 m².
        self.sigma_zz = stress::contact_stress(v, self.lid)[(2, 2)];
    }
}

/// A stress-controlled lid of mass M pressing one particle onto the floor settles where each
/// contact carries p·A: δ = p·A/k, the lid at 2r − 2δ, the particle midway. The contact stress
/// (1/V)Σf⊗l of a unit column then equals p·A/(1 m²).
#[test]
fn stress_controlled_lid_settles_at_the_closed_form_overlap() {
    for dimension in [Dimension::Three, Dimension::Two] {
        let load = 2.0; // p·A [N]
        let control = WallControl::Stress(StressControl {
            pressure: Pressure::Constant(load),
            mass: 1.0e-3,
            damping: 2.0,
            area: WallArea::Constant(1.0),
        });
        let mut last = Last::default();
        run(&column(dimension, control, 400_000), &mut last).unwrap();
        let delta = load / K;
        assert!(
            (last.lid - (2.0 * R - 2.0 * delta)).abs() < 1e-9 * R,
            "{dimension:?}: lid at {:e}, expected {:e}",
            last.lid,
            2.0 * R - 2.0 * delta
        );
        assert!((last.particle_z - (R - delta)).abs() < 1e-9 * R);
        assert!(
            (last.lid_force - load).abs() < 1e-6 * load,
            "{}",
            last.lid_force
        );
        assert!(last.lid_speed.abs() < 1e-9);
        assert!(
            (last.sigma_zz - load / 1.0).abs() < 1e-6 * load,
            "σ_zz = {}",
            last.sigma_zz
        );
    }
}

/// A strain-controlled lid follows the cosine profile exactly: z(t) = z_f + (z0 − z_f)(1 + cos ωt)/2.
#[test]
fn strain_controlled_lid_follows_the_cosine_profile() {
    let (displacement, duration) = (1.0e-5, 2.0e-3);
    let control = WallControl::Prescribed(WallMotion::Cosine {
        displacement,
        duration,
    });
    let scene = column(Dimension::Three, control.clone(), 1);
    let steps = (1.5 * duration / scene.dt) as u64;
    let mut last = Last::default();
    run(&column(Dimension::Three, control, steps), &mut last).unwrap();
    let z0 = 2.0 * R;
    let zf = z0 - displacement;
    let omega = std::f64::consts::PI / duration;
    for &(t, z) in &last.lid_path {
        let expected = if t <= duration {
            zf + 0.5 * (z0 - zf) * (1.0 + (omega * t).cos())
        } else {
            zf
        };
        assert!(
            (z - expected).abs() < 1e-12 * z0,
            "t = {t}: {z} vs {expected}"
        );
    }
    // The particle is squeezed between the walls: in equilibrium at the end each contact takes
    // half the displacement.
    assert!((last.particle_z - (R - 0.5 * displacement)).abs() < 1e-3 * displacement);
}

/// Stages: the lid presses with p₁·A, then with p₂·A (each settles at δ = p·A/k), then is
/// driven by a ramp from where it stands, then is held. Each stage runs from the state the one
/// before it left: the prescribed ramp starts at the settled lid, not at its initial point.
#[test]
fn staged_lid_settles_at_each_pressure_then_follows_its_ramp_from_there() {
    use engine::wall::WallStage;
    let stress = |load: f64| {
        WallControl::Stress(StressControl {
            pressure: Pressure::Constant(load),
            mass: 1.0e-3,
            damping: 2.0,
            area: WallArea::Constant(1.0),
        })
    };
    let (p1, p2) = (2.0, 0.5);
    let stage = 200_000u64;
    let (speed, ramp) = (1.0e-3, 1.0e-3);
    let mut scene = column(Dimension::Three, stress(p1), 1);
    let ramp_steps = (2.0 * ramp / scene.dt) as u64;
    scene.steps = 2 * stage + ramp_steps + 1000;
    scene.wall_stages = vec![
        WallStage {
            start_step: stage,
            controls: vec![WallControl::Fixed, stress(p2)],
        },
        WallStage {
            start_step: 2 * stage,
            controls: vec![
                WallControl::Fixed,
                WallControl::Prescribed(WallMotion::Ramp {
                    velocity: -speed,
                    duration: ramp,
                }),
            ],
        },
        WallStage {
            start_step: 2 * stage + ramp_steps,
            controls: vec![WallControl::Fixed, WallControl::Fixed],
        },
    ];
    let mut last = Last::default();
    run(&scene, &mut last).unwrap();
    let dt = scene.dt;
    let lid_at = |step: u64| last.lid_path[step as usize].1;
    for (end, load) in [(stage, p1), (2 * stage, p2)] {
        let expected = 2.0 * R - 2.0 * load / K;
        assert!(
            (lid_at(end) - expected).abs() < 1e-9 * R,
            "p·A = {load}: lid at {:e}, expected {expected:e}",
            lid_at(end)
        );
    }
    // The ramp moves the lid by −v·t from the settled point; s grows away from the particles.
    let z2 = lid_at(2 * stage);
    for k in (0..ramp_steps).step_by(97) {
        let t = k as f64 * dt;
        let expected = z2 + speed * t.min(ramp);
        let z = lid_at(2 * stage + k);
        assert!(
            (z - expected).abs() < 1e-12 * R,
            "ramp step {k}: {z:e} vs {expected:e}"
        );
    }
    // Held: the lid stays where the ramp left it, at rest.
    let z3 = lid_at(2 * stage + ramp_steps);
    assert!((z3 - (z2 + speed * ramp)).abs() < 1e-12 * R);
    assert_eq!(last.lid, z3);
    assert_eq!(last.lid_speed, 0.0);
}
