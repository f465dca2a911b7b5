//! The fabric tensor F = (1/C) Σ n ⊗ n of lattices whose contact normals are known.

use engine::contact::normal::LinearParams;
use engine::contact::{LawSpec, NormalModel};
use engine::dimension::Dimension;
use engine::observe::{stress, Observer, StepView};
use engine::simulation::{run, Scene};
use engine::state::{ParticleInit, ParticleState};
use engine::Vec3;
use nalgebra::Matrix3;

const R: f64 = 5.0e-4;

fn scene(particles: ParticleState, dimension: Dimension) -> Scene {
    Scene {
        particles,
        walls: Vec::new(),
        wall_controls: Vec::new(),
        meshes: Vec::new(),
        wall_stages: Vec::new(),
        dimension,
        elastic: vec![None],
        gravity: Vec3::zeros(),
        dt: 1.0e-7,
        steps: 0,
        law: LawSpec::normal(NormalModel::Linear(LinearParams {
            stiffness: 1.0e4,
            damping: None,
            restitution: None,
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

fn particle(position: Vec3) -> ParticleInit {
    ParticleInit {
        position,
        velocity: Vec3::zeros(),
        angular_velocity: Vec3::zeros(),
        radius: R,
        density: 2000.0,
        material: 0,
    }
}

/// An n × n × n lattice (n × 1 × n discs in 2D) with spacings `a` [m] along x, y, z.
fn lattice(n: usize, a: Vec3, dimension: Dimension) -> ParticleState {
    let mut s = ParticleState::default();
    let ny = if dimension == Dimension::Two { 1 } else { n };
    for k in 0..n {
        for j in 0..ny {
            for i in 0..n {
                let p = particle(Vec3::new(i as f64 * a.x, j as f64 * a.y, k as f64 * a.z));
                match dimension {
                    Dimension::Two => s.push_disc(p),
                    Dimension::Three => s.push_sphere(p),
                }
            }
        }
    }
    s
}

#[derive(Default)]
struct First {
    fabric: Option<Matrix3<f64>>,
    coordination: f64,
}

impl Observer for First {
    fn observe(&mut self, v: &StepView<'_>) {
        if self.fabric.is_none() {
            self.fabric = Some(stress::fabric(v));
            self.coordination = stress::coordination(v);
        }
    }
}

fn measure(particles: ParticleState, dimension: Dimension) -> (Matrix3<f64>, f64) {
    let mut first = First::default();
    run(&scene(particles, dimension), &mut first).unwrap();
    (first.fabric.unwrap(), first.coordination)
}

fn assert_close(got: &Matrix3<f64>, want: &Matrix3<f64>, what: &str) {
    assert!(
        (got - want).abs().max() < 1e-14,
        "{what}: F = {got}, expected {want}"
    );
}

/// A cubic lattice overlapping by 1 % along every axis: the normals are ±x, ±y and ±z in equal
/// numbers, F = I/3, and each of the C = 3n²(n − 1) contacts counts twice in Z = 2C/N.
#[test]
fn a_cubic_lattice_is_isotropic() {
    let n = 4;
    let (f, z) = measure(
        lattice(n, Vec3::repeat(1.98 * R), Dimension::Three),
        Dimension::Three,
    );
    assert_close(&f, &(Matrix3::identity() / 3.0), "cubic");
    let c = 3 * n * n * (n - 1);
    assert!(
        (z - 2.0 * c as f64 / (n * n * n) as f64).abs() < 1e-12,
        "Z = {z}"
    );
}

/// Layers parted along z leave the in-plane contacts only: F = diag(½, ½, 0). Discs in the
/// x–z plane touch along x and z: F = diag(½, 0, ½).
#[test]
fn parted_layers_and_discs_have_the_closed_form_fabric() {
    let (f, _) = measure(
        lattice(3, Vec3::new(1.98 * R, 1.98 * R, 2.2 * R), Dimension::Three),
        Dimension::Three,
    );
    assert_close(
        &f,
        &Matrix3::from_diagonal(&Vec3::new(0.5, 0.5, 0.0)),
        "layers",
    );
    let (f, _) = measure(
        lattice(5, Vec3::repeat(1.98 * R), Dimension::Two),
        Dimension::Two,
    );
    assert_close(
        &f,
        &Matrix3::from_diagonal(&Vec3::new(0.5, 0.0, 0.5)),
        "discs",
    );
}

/// One contact along n = (1, 2, 2)/3 gives F = n ⊗ n; none gives zero.
#[test]
fn one_tilted_contact_gives_its_normal_dyad() {
    let n = Vec3::new(1.0, 2.0, 2.0) / 3.0;
    let mut s = ParticleState::default();
    s.push_sphere(particle(Vec3::zeros()));
    s.push_sphere(particle(n * 1.99 * R));
    let (f, z) = measure(s, Dimension::Three);
    assert_close(&f, &(n * n.transpose()), "tilted pair");
    assert_eq!(z, 1.0);
    let mut apart = ParticleState::default();
    apart.push_sphere(particle(Vec3::zeros()));
    apart.push_sphere(particle(n * 2.5 * R));
    let (f, z) = measure(apart, Dimension::Three);
    assert_eq!((f, z), (Matrix3::zeros(), 0.0));
}
