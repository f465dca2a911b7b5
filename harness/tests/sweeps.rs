//! The speed–accuracy sweeps: fitted convergence orders and the stability boundary.

mod common;

use harness::case::schema::Parameter;
use harness::outcome::SweepReport;
use harness::study::{dt_sweep as sweep, stability};

/// The linear law at fixed stiffness becomes unstable where Δt·ω crosses 2, as velocity
/// Verlet's amplification factor predicts.
#[test]
fn linear_stability_boundary_sits_at_dt_omega_2() {
    let out = tempfile::tempdir().unwrap();
    let case = common::root().join("cases/stability/resting-linear.toml");
    let r = stability::sweep(
        &case,
        Parameter::DtOmega,
        &[1.9, 1.98, 2.02, 2.1],
        &[],
        out.path(),
    )
    .unwrap();
    let classes: Vec<&str> = r.runs.iter().map(|x| x.class.word()).collect();
    assert_eq!(
        classes,
        ["stable", "stable", "unstable", "unstable"],
        "{r:#?}"
    );
    assert_eq!(r.boundaries, vec![("engine".to_string(), Some(2.02))]);
    assert!(out.path().join("plots/stability-map.svg").exists());
}

/// The dt sweep fits first order for the damped linear restitution and second order for the
/// elastic Hertz contact duration, each within ±0.2, and the restitution converges to the
/// closed form.
#[test]
fn dt_sweep_orders_match_the_scheme() {
    let out = tempfile::tempdir().unwrap();
    let n = [50.0, 100.0, 200.0, 400.0, 800.0];
    let linear = sweep::dt_sweep(
        &common::root().join("cases/collision/linear-e0.5.toml"),
        &n,
        &[],
        &[],
        &out.path().join("linear"),
    )
    .unwrap();
    let order = |r: &SweepReport, q: &str| {
        r.orders
            .iter()
            .find(|o| o.code == "engine" && o.quantity == q)
            .unwrap()
            .order
    };
    assert!((order(&linear, "restitution") - 1.0).abs() < 0.2);
    let finest = linear
        .runs
        .iter()
        .min_by(|a, b| a.dt.total_cmp(&b.dt))
        .unwrap();
    let coarsest = linear
        .runs
        .iter()
        .max_by(|a, b| a.dt.total_cmp(&b.dt))
        .unwrap();
    assert!(finest.errors["restitution"] < coarsest.errors["restitution"] / 10.0);
    let hertz = sweep::dt_sweep(
        &common::root().join("cases/collision/hertz-elastic.toml"),
        &n,
        &[],
        &[],
        &out.path().join("hertz"),
    )
    .unwrap();
    assert!((order(&hertz, "contact_duration") - 2.0).abs() < 0.2);
    assert!(out.path().join("hertz/plots/sweep-error-dt.svg").exists());
    assert!(out.path().join("hertz/plots/sweep-error-cost.svg").exists());
}

/// The conservative Hertz gas keeps its total energy with velocity Verlet and Gear (|drift| per
/// step below 1e-9 of the total); symplectic Euler reports a larger drift because its velocities
/// are the half-step ones, out of phase with the positions the elastic energy comes from.
#[test]
fn energy_drift_of_each_integrator() {
    use harness::case::schema::Integrator;
    let base = common::shipped("stability/energy-drift-hertz");
    let drift = |i: Integrator| {
        let mut c = base.clone();
        c.file.time.integrator = i;
        c.file.time.duration = 0.004;
        common::run(&c).bulk.unwrap().energy_drift_per_step
    };
    let (verlet, euler, gear) = (
        drift(Integrator::VelocityVerlet),
        drift(Integrator::SymplecticEuler),
        drift(Integrator::Gear),
    );
    println!("drift per step: verlet {verlet:e}, symplectic Euler {euler:e}, gear {gear:e}");
    assert!(verlet.abs() < 1e-9 && gear.abs() < 1e-9);
    assert!(euler.abs() > 10.0 * verlet.abs());
}
