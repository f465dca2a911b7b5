//! The sintering law in a run: a sphere resting on a floor under its weight while the
//! temperature steps up, so that its contact stiffens under a constant force.

use engine::contact::normal::sintering::{Program, Targets};
use engine::contact::normal::SinteringParams;
use engine::contact::{LawSpec, NormalModel};
use engine::dimension::Dimension;
use engine::observe::{Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::wall::{Wall, WallControl};
use engine::Vec3;

const R: f64 = 5.0e-4;
const K1: f64 = 1000.0;
const K2: f64 = 5000.0;
const G: f64 = 9.81;

/// (t, δ, v_z) every few steps.
struct Overlaps(Vec<(f64, f64, f64)>);

impl Observer for Overlaps {
    fn observe(&mut self, v: &StepView<'_>) {
        if v.step.is_multiple_of(10) {
            let s = v.state;
            self.0.push((v.time, R - s.position[0].z, s.velocity[0].z));
        }
    }
}

/// Under the constant force F = m·g the contact sits at k2(t)·(δ − δ0) = F − γ·δ̇ (it unloads
/// as it stiffens, so it is on the un/re-loading line), with δ0 = (1 − k1/k2)·δ_max fixed while
/// every stiffness scales by the same s(t) = k(t)/k(0) = 2 − 1/(1 + t/(2·t0)) (targets ×2, the
/// closed form from k0 = K/2). With δ_max = F/k1(0) ≪ δ*_max, k2 ≈ k1 and δ ≈ F/k1(t), the
/// brief's δ(t) = F/k(t). Checked from 50 contact times on (after the start's transient), to
/// 1e-7 of δ_max (measured 2.1e-8): the damping term is kept, the inertia m·δ̈ (about 1e-7 of F)
/// is not.
#[test]
fn a_sphere_under_its_weight_follows_its_stiffening_contact() {
    let mut particles = ParticleState::default();
    let mut p = ParticleInit {
        position: Vec3::new(0.0, 0.0, R),
        velocity: Vec3::zeros(),
        angular_velocity: Vec3::zeros(),
        radius: R,
        density: 2000.0,
        material: 0,
    };
    let mass = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let force = mass * G;
    let delta_max = force / K1;
    p.position.z = R - delta_max;
    particles.push_sphere(p);
    let t_c = std::f64::consts::PI * (mass / K1).sqrt();
    let t0 = 1000.0 * t_c;
    let damping = (mass * K1).sqrt();
    let dt = t_c / 50.0;
    let steps = (5.0 * t0 / dt) as u64;
    let law = SinteringParams {
        k1: K1,
        k2_max: K2,
        kc: 0.0,
        phi_f: 0.05,
        damping,
        constant_k2: false,
        limit_force: false,
        time_scale: t0,
        stiffness: Targets::new(&[[300.0, 1.0, 1.0, 1.0], [900.0, 2.0, 2.0, 2.0]]).unwrap(),
        temperature: Program::new(&[[0.0, 300.0], [0.0, 900.0]]).unwrap(),
        adhesion: None,
    };
    let scene = Scene {
        particles,
        walls: vec![Wall::new("floor", Vec3::zeros(), Vec3::z(), 1).unwrap()],
        wall_controls: vec![WallControl::Fixed],
        meshes: Vec::new(),
        wall_stages: Vec::new(),
        dimension: Dimension::Three,
        elastic: vec![None, Some(engine::material::Elastic::RIGID)],
        gravity: Vec3::new(0.0, 0.0, -G),
        dt,
        steps,
        law: LawSpec::normal(NormalModel::Sintering(law)),
        skin: None,
        max_overlap_fraction: 0.5,
        integrator: Default::default(),
        precision: Default::default(),
        spatial_sort: Default::default(),
        periodic: None,
    };
    let mut seen = Overlaps(Vec::new());
    run(&scene, &mut seen).unwrap();
    // δ*_max = k̂2/(k̂2 − k1)·φ_f·2r; k2(δ_max) on the wall contact (a12 = 2r).
    let star = K2 / (K2 - K1) * 0.05 * 2.0 * R;
    let k2_0 = K1 + (K2 - K1) * delta_max / star;
    let delta0 = (1.0 - K1 / k2_0) * delta_max;
    let s = |t: f64| 2.0 - 1.0 / (1.0 + t / (2.0 * t0));
    let quasi_static = |t: f64| delta0 + force / (s(t) * k2_0);
    let mut worst = 0.0f64;
    for &(t, delta, _) in seen.0.iter().filter(|(t, _, _)| *t > 50.0 * t_c) {
        let h = 1e-3 * t0;
        let rate = (quasi_static(t + h) - quasi_static(t - h)) / (2.0 * h);
        let expected = delta0 + (force - damping * rate) / (s(t) * k2_0);
        worst = worst.max((delta - expected).abs() / delta_max);
    }
    assert!(worst < 1e-7, "worst {worst:e} of δ_max");
    // It has stiffened: at 5 t0, s = 2 − 1/3.5 and δ well below δ_max.
    let (_, last, _) = seen.0[seen.0.len() - 1];
    assert!(
        (last / quasi_static(5.0 * t0) - 1.0).abs() < 1e-3,
        "{last:e}"
    );
    assert!(last < 0.6 * delta_max);

    // Energy bookkeeping: the furnace does work W = ∫ ½(δ − δ0)²·dk2 on the contact as it
    // stiffens, the dashpot dissipates D = ∫ γ·δ̇² dt, and the rest changes the sphere's kinetic
    // and gravitational energy and the elastic energy ½·k2(t)·(δ − δ0)² on the un/re-loading line
    // (the loading line's ½·k1·δ² at the start is the same point): Δ(E_k + E_g + E_el) = W − D.
    let k2 = |t: f64| s(t) * k2_0;
    let energy = |t: f64, delta: f64, v: f64| {
        0.5 * mass * v * v + force * (R - delta) + 0.5 * k2(t) * (delta - delta0).powi(2)
    };
    let (mut work, mut dissipated) = (0.0, 0.0);
    for w in seen.0.windows(2) {
        let ((ta, da, va), (tb, db, vb)) = (w[0], w[1]);
        let spring = 0.25 * ((da - delta0).powi(2) + (db - delta0).powi(2));
        work += spring * (k2(tb) - k2(ta));
        dissipated += damping * 0.5 * (va * va + vb * vb) * (tb - ta);
    }
    let (t0_, d0_, v0_) = seen.0[0];
    let (t1_, d1_, v1_) = seen.0[seen.0.len() - 1];
    let change = energy(t1_, d1_, v1_) - energy(t0_, d0_, v0_);
    let imbalance = (change - (work - dissipated)) / work;
    // Measured 2.6e-9 of W (trapezoids over every 10th step); D is 1.3e-4 of W.
    assert!(
        imbalance.abs() < 1e-7,
        "ΔE = {change:e}, W = {work:e}, D = {dissipated:e}: {imbalance:e}"
    );
    assert!(
        dissipated < 1e-3 * work,
        "slow sintering dissipates little: {dissipated:e} of {work:e}"
    );
}
