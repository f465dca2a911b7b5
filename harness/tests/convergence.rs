//! The measured error shrinks with Δt at the order the scheme predicts.
//!
//! The dashpot sees the half-step velocity v(n+½) (as in LIGGGHTS and LAMMPS), so a damped
//! contact is integrated to first order: the restitution error is O(η·Δt). Without damping,
//! velocity Verlet is second order: the contact duration of an elastic collision is O(Δt²).

mod common;

use harness::reference::collision::references;

/// Errors of `quantity` against its closed-form reference at t_c/n for each n.
fn errors(case: &str, quantity: &str, divisions: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let base = common::shipped(case);
    let refs = references(&base.file).unwrap();
    let reference = refs.iter().find(|r| r.quantity == quantity).unwrap().value;
    let tc = refs
        .iter()
        .find(|r| r.quantity == "contact_duration")
        .unwrap()
        .value;
    let mut dts = Vec::new();
    let mut errs = Vec::new();
    for n in divisions {
        let dt = tc / n;
        let s = common::run(&common::with_dt(&base, dt));
        let err = (s.get(quantity).unwrap() - reference).abs() / reference;
        println!("{case} {quantity} dt = t_c/{n}: error {err:.3e}");
        dts.push(dt);
        errs.push(err);
    }
    (dts, errs)
}

#[test]
fn damped_linear_restitution_converges_at_first_order() {
    let (dts, errs) = errors(
        "collision/linear-e0.5",
        "restitution",
        &[100.0, 200.0, 400.0, 800.0, 1600.0],
    );
    let p = common::order(&dts, &errs);
    println!("fitted order {p:.3}");
    assert!((p - 1.0).abs() < 0.2, "order {p}");
}

/// With the force clamped at zero the contact ends between two steps at a phase that changes
/// with Δt, so the restitution error is first order with a scattered constant: it stays under
/// the first-order envelope (Δt/t_c), and the force duration converges cleanly at first order.
#[test]
fn clamped_linear_contact_converges_at_first_order() {
    let n = [100.0, 200.0, 400.0, 800.0, 1600.0];
    let (_, errs) = errors("collision/linear-e0.5-limited", "restitution", &n);
    for (e, n) in errs.iter().zip(n) {
        assert!(
            e * n < 1.0,
            "t_c/{n}: error {e} above the first-order envelope"
        );
    }
    let (dts, errs) = errors("collision/linear-e0.5-limited", "force_duration", &n);
    let p = common::order(&dts, &errs);
    println!("fitted order {p:.3}");
    assert!((p - 1.0).abs() < 0.2, "order {p}");
}

/// Without damping the contact duration, from interpolated zero crossings of δ, carries the
/// O((ω·Δt)²) period error of velocity Verlet.
#[test]
fn elastic_contact_duration_converges_at_second_order() {
    for case in ["collision/linear-e1.0", "collision/hertz-elastic"] {
        let (dts, errs) = errors(
            case,
            "contact_duration",
            &[50.0, 100.0, 200.0, 400.0, 800.0],
        );
        let p = common::order(&dts, &errs);
        println!("{case}: fitted order {p:.3}");
        assert!((p - 2.0).abs() < 0.2, "{case}: order {p}");
    }
}

/// At e = 1 the kinetic energy is conserved to 1e-5 relative at Δt = t_c/500.
#[test]
fn elastic_linear_energy_conserved_at_t_c_over_500() {
    let (_, errs) = errors("collision/linear-e1.0", "kinetic_energy_ratio", &[500.0]);
    assert!(errs[0] < 1e-5, "{}", errs[0]);
}

/// The acceptance figure: at Δt = t_c/1000 the linear restitution is within 1e-3 relative.
#[test]
fn linear_restitution_within_1e3_at_a_thousandth_of_the_contact() {
    for case in [
        "collision/linear-e0.5",
        "collision/linear-e0.9",
        "collision/linear-e0.5-limited",
        "wall/linear-e0.5",
    ] {
        let (_, errs) = errors(case, "restitution", &[1000.0]);
        assert!(errs[0] < 1e-3, "{case}: {}", errs[0]);
    }
}
