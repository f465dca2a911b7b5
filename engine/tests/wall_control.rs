//! Wall control modes against closed forms, in 3D and 2D.

use engine::contact::normal::LinearParams;
use engine::contact::{LawSpec, NormalModel};
use engine::dimension::Dimension;
use engine::observe::{stress, Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::wall::PlaneWall;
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
            PlaneWall::new("floor", Vec3::zeros(), Vec3::z(), 1).unwrap(),
            PlaneWall::new("lid", Vec3::new(0.0, 0.0, 2.0 * R), -Vec3::z(), 2).unwrap(),
        ],
        wall_controls: vec![WallControl::Fixed, control],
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
