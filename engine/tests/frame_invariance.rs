//! Frame invariance of the composed contact law, and no spurious friction in rigid rotation.

use engine::contact::friction::{
    CoulombParams, RollingResistance, SlidingFriction, TorsionResistance,
};
use engine::contact::geometry::{sphere_sphere, BodyState};
use engine::contact::normal::{LudingHysteretic, LudingParams};
use engine::contact::{ContactContext, ContactHistory, ContactLaw, Law, PairProperties};
use engine::contact::{LawSpec, NormalModel, StepContext, TangentialModel};
use engine::observe::{Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::wall::Wall;
use engine::Vec3;
use nalgebra::{Rotation3, Unit};

const DT: f64 = 1.0e-7;

fn spring(k: f64, mu: f64) -> CoulombParams {
    CoulombParams {
        stiffness: k,
        damping: 1.0e-4,
        mu_static: mu,
        mu_dynamic: Some(0.8 * mu),
    }
}

fn luding(damping: f64) -> LudingParams {
    LudingParams {
        k1: 1000.0,
        k2_max: 3000.0,
        kc: 300.0,
        phi_f: 0.05,
        damping,
        constant_k2: false,
        limit_force: false,
        wall_contacts: Default::default(),
    }
}

fn full_spec() -> LawSpec {
    LawSpec {
        normal: NormalModel::Luding(luding(2.0e-3)),
        tangential: Some(TangentialModel::Sliding(spring(300.0, 0.5))),
        rolling: Some(spring(100.0, 0.1)),
        torsion: Some(spring(100.0, 0.1)),
        friction_load: Default::default(),
    }
}

/// Deterministic pseudo-random numbers in [−1, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }

    fn vec(&mut self) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next())
    }
}

/// Three spheres with spins hitting each other and a floor obliquely, every law part on.
fn scene(rotation: &Rotation3<f64>, shift: Vec3) -> Scene {
    let mut particles = ParticleState::default();
    let init = [
        (
            Vec3::new(0.0, 0.0, 6.0e-4),
            Vec3::new(0.3, 0.1, -0.4),
            Vec3::new(0.0, 300.0, 50.0),
        ),
        (
            Vec3::new(1.02e-3, 1.0e-4, 6.5e-4),
            Vec3::new(-0.4, 0.0, -0.2),
            Vec3::new(100.0, 0.0, -80.0),
        ),
        (
            Vec3::new(4.0e-4, 1.1e-3, 7.0e-4),
            Vec3::new(0.0, -0.5, -0.3),
            Vec3::new(-50.0, 20.0, 200.0),
        ),
    ];
    for (x, v, w) in init {
        particles.push_sphere(ParticleInit {
            position: rotation * x + shift,
            velocity: rotation * v,
            angular_velocity: rotation * w,
            radius: 5.0e-4,
            density: 2000.0,
            material: 0,
        });
    }
    let floor = Wall::new("floor", shift, rotation * Vec3::z(), 1).unwrap();
    Scene {
        particles,
        walls: vec![floor],
        elastic: vec![None, Some(engine::material::Elastic::RIGID)],
        gravity: Vec3::zeros(),
        dt: DT,
        steps: 6000,
        law: full_spec(),
        skin: None,
        max_overlap_fraction: 0.5,
        wall_controls: Vec::new(),
        meshes: Vec::new(),
        wall_stages: Vec::new(),
        dimension: engine::dimension::Dimension::Three,
        integrator: Default::default(),
        precision: Default::default(),
        spatial_sort: Default::default(),
        periodic: None,
    }
}

struct Record {
    velocity: Vec<Vec<Vec3>>,
    spin: Vec<Vec<Vec3>>,
    contact_steps: usize,
    wall_touched: bool,
}

impl Observer for Record {
    fn observe(&mut self, view: &StepView<'_>) {
        self.velocity.push(view.state.velocity.clone());
        self.spin.push(view.state.angular_velocity.clone());
        self.contact_steps += view.contacts;
        self.wall_touched |= view.wall_force.norm() > 0.0;
    }
}

fn record(scene: &Scene) -> Record {
    let mut r = Record {
        velocity: Vec::new(),
        spin: Vec::new(),
        contact_steps: 0,
        wall_touched: false,
    };
    run(scene, &mut r).unwrap();
    r
}

/// The same scene, rotated and translated, gives the rotated velocities and spins at every step.
#[test]
fn trajectories_rotate_with_the_frame() {
    let reference = record(&scene(&Rotation3::identity(), Vec3::zeros()));
    assert!(
        reference.contact_steps > 1000,
        "the scene must have contacts"
    );
    assert!(reference.wall_touched, "the scene must hit the wall");
    let mut rng = Rng(7);
    for _ in 0..4 {
        let axis = Unit::new_normalize(rng.vec());
        let rotation = Rotation3::from_axis_angle(&axis, 3.0 * rng.next());
        let shift = rng.vec() * 0.01;
        let turned = record(&scene(&rotation, shift));
        let (mut worst_v, mut worst_w) = (0.0f64, 0.0f64);
        for (step, (v, w)) in turned.velocity.iter().zip(&turned.spin).enumerate() {
            for i in 0..3 {
                let dv = (v[i] - rotation * reference.velocity[step][i]).norm();
                let dw = (w[i] - rotation * reference.spin[step][i]).norm();
                worst_v = worst_v.max(dv);
                worst_w = worst_w.max(dw);
            }
        }
        // Round-off of a rotated frame only: speeds are O(1) m/s, spins O(100) rad/s.
        assert!(worst_v < 1e-9, "velocity differs by {worst_v}");
        assert!(worst_w < 1e-6, "spin differs by {worst_w}");
    }
}

/// Two touching spheres that rotate together as one rigid body (positions turned about their
/// common centre, velocities ω × (x − c), both spins ω) build no tangential, rolling or torsion
/// force, whatever the axis of rotation.
#[test]
fn rigid_rotation_builds_no_friction() {
    let law = ContactLaw {
        normal: LudingHysteretic::<f64>::new(&luding(0.0)),
        sliding: SlidingFriction {
            spring: spring(300.0, 0.5).spring(),
        },
        rolling: RollingResistance {
            spring: spring(100.0, 0.1).spring(),
        },
        torsion: TorsionResistance {
            spring: spring(100.0, 0.1).spring(),
        },
        non_negative: false,
        compressive_load: false,
    };
    let step = StepContext::at(0.0, DT);
    let context = ContactContext {
        step: &step,
        a: 0,
        b: Some(1),
    };
    let pair = PairProperties {
        reduced_mass: 5.0e-7,
        reduced_radius: 2.5e-4,
        partner_a: 0,
        partner_b: 0,
        frictionless: false,
        wall: false,
    };
    let mut rng = Rng(11);
    for _ in 0..5 {
        let omega = rng.vec() * 2000.0;
        let d0 = Vec3::new(0.99e-3, 0.0, 0.0);
        let centre = Vec3::new(1.0e-3, 2.0e-3, 3.0e-3);
        let mut history = ContactHistory::default();
        let mut worst = 0.0f64;
        let mut normal = 0.0f64;
        for step in 0..5000 {
            let turn = Rotation3::new(omega * (step as f64 * DT));
            let xa = centre - 0.5 * (turn * d0);
            let xb = centre + 0.5 * (turn * d0);
            let (va, vb) = (omega.cross(&(xa - centre)), omega.cross(&(xb - centre)));
            let body = |x, v, r| BodyState {
                position: x,
                velocity: v,
                spin: &omega,
                radius: r,
            };
            let kin = sphere_sphere(body(&xa, &va, 5.0e-4), body(&xb, &vb, 5.0e-4), 0.0).unwrap();
            let f = law.evaluate(&kin, &pair, &context, &mut history);
            let tangential = f.force_on_a - f.force_on_a.dot(&kin.normal) * kin.normal;
            worst = worst
                .max(tangential.norm())
                .max(f.torque_on_a.norm() / 5.0e-4)
                .max(f.torque_on_b.norm() / 5.0e-4);
            normal = normal.max(f.normal_force.abs());
        }
        assert!(normal > 1.0e-3);
        assert!(
            worst < 1e-9 * normal,
            "spurious friction {worst} N against f_n {normal} N"
        );
    }
}
