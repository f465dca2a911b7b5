//! The speed–accuracy sweeps: fitted convergence orders and the stability boundary.

mod common;

use harness::stability;
use harness::sweep;

/// The linear law at fixed stiffness becomes unstable where Δt·ω crosses 2, as velocity
/// Verlet's amplification factor predicts.
#[test]
fn linear_stability_boundary_sits_at_dt_omega_2() {
    let out = tempfile::tempdir().unwrap();
    let case = common::root().join("cases/stability/resting-linear.toml");
    let r = stability::sweep(&case, "dt_omega", &[1.9, 1.98, 2.02, 2.1], &[], out.path()).unwrap();
    let classes: Vec<&str> = r.runs.iter().map(|x| x.class.as_str()).collect();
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
    let order = |r: &sweep::SweepReport, q: &str| {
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
