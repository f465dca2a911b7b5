//! The same cases in LIGGGHTS, LAMMPS and YADE, against the engine, for real.
//!
//! A code that is not installed fails the test in CI (`CI=true`) and is reported loudly, with
//! its install command, elsewhere.

mod common;

use harness::backend::{external_codes, Code, RunStatus};
use harness::case::build;
use harness::case::schema::Parameter;
use harness::outcome::{in_ci, Summary};

fn code(name: &str) -> Option<&'static dyn Code> {
    let c = external_codes().into_iter().find(|c| c.name() == name)?;
    let Err(install) = c.installed() else {
        return Some(c);
    };
    let line = format!("{name} is not installed; install it with: {install}");
    assert!(!in_ci(), "{line}");
    eprintln!("NOT INSTALLED: {line}: skipping its cross-code checks");
    None
}

fn run(name: &str, case: &str) -> Option<(Summary, Summary)> {
    let c = code(name)?;
    let case = common::shipped(case);
    let engine = common::run(&case);
    let built = build::build(&case).unwrap();
    let dir = tempfile::tempdir().unwrap();
    match c.run(&case, &built, dir.path()) {
        RunStatus::Finished(s) => Some((engine, *s)),
        other => panic!("{name} on {}: {other:?}", case.name()),
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Linear collisions: the same restitution to 1e-6 at the same Δt (the same integration
/// scheme, so in practice to round-off).
#[test]
fn linear_collisions_agree_to_1e6() {
    for name in ["liggghts", "lammps"] {
        for case in [
            "collision/linear-e0.5",
            "collision/linear-e0.9",
            "wall/linear-e0.5",
        ] {
            let Some((e, c)) = run(name, case) else {
                continue;
            };
            let (e, c) = (e.collision.unwrap(), c.collision.unwrap());
            let d = relative(c.restitution, e.restitution);
            println!(
                "{name} {case}: e = {} against {}: {d:.2e}",
                c.restitution, e.restitution
            );
            assert!(d < 1e-6, "{name} {case}: {d}");
            assert!(relative(c.max_normal_force, e.max_normal_force) < 1e-6);
        }
    }
    if let Some((e, c)) = run("yade", "collision/linear-e0.5-limited") {
        let d = relative(
            c.collision.unwrap().restitution,
            e.collision.unwrap().restitution,
        );
        println!("yade linear-e0.5-limited: {d:.2e}");
        assert!(d < 1e-6, "yade: {d}");
    }
}

/// Hertz collisions agree to 1e-4.
#[test]
fn hertz_collisions_agree_to_1e4() {
    for (name, case) in [
        ("liggghts", "collision/hertz-e0.5"),
        ("lammps", "collision/hertz-e0.5"),
        ("liggghts", "wall/hertz-elastic"),
        ("lammps", "wall/hertz-e0.5-glass-wall"),
        ("yade", "collision/hertz-elastic"),
    ] {
        let Some((e, c)) = run(name, case) else {
            continue;
        };
        let (e, c) = (e.collision.unwrap(), c.collision.unwrap());
        for (q, a, b) in [
            ("restitution", c.restitution, e.restitution),
            ("max_overlap", c.max_overlap, e.max_overlap),
            ("max_normal_force", c.max_normal_force, e.max_normal_force),
            ("contact_duration", c.contact_duration, e.contact_duration),
        ] {
            assert!(relative(a, b) < 1e-4, "{name} {case} {q}: {a} against {b}");
        }
    }
}

/// Luding's plastic law in YADE: peak force and restitution within the case's tolerance
/// (YADE's k2 lags the largest overlap by one step).
#[test]
fn luding_plastic_collision_in_yade() {
    let Some((e, c)) = run("yade", "luding/plastic-growing-k2") else {
        return;
    };
    let (e, c) = (e.collision.unwrap(), c.collision.unwrap());
    assert!(relative(c.restitution, e.restitution) < 1e-5);
    assert!(relative(c.max_normal_force, e.max_normal_force) < 1e-5);
}

/// The oblique impact with friction in all four codes: the normal rebound to round-off, the
/// tangential motion as stated in the case (LIGGGHTS shares the engine's contact point).
#[test]
fn oblique_impact_with_friction() {
    for (name, spin_tol) in [("liggghts", 1e-9), ("lammps", 2e-2), ("yade", 2e-2)] {
        let Some((e, c)) = run(name, "wall/oblique-friction") else {
            continue;
        };
        let (e, c) = (e.collision.unwrap(), c.collision.unwrap());
        println!(
            "{name}: e {:.3e}, v_t {:.3e}, spin {:.3e}",
            relative(c.restitution, e.restitution),
            relative(c.tangential_speed_after, e.tangential_speed_after),
            relative(c.spin_after, e.spin_after)
        );
        assert!(relative(c.restitution, e.restitution) < 1e-9);
        assert!(relative(c.spin_after, e.spin_after) < spin_tol);
    }
}

/// The stability sweep in the external codes that share the engine's velocity Verlet: the
/// resting sphere on an undamped linear floor goes unstable between Δt·ω = 1.98 and 2.02 in
/// LIGGGHTS and LAMMPS too.
#[test]
fn stability_boundary_in_liggghts_and_lammps() {
    let codes: Vec<&dyn Code> = ["liggghts", "lammps"]
        .iter()
        .filter_map(|n| code(n))
        .collect();
    if codes.is_empty() {
        return;
    }
    let path = common::root().join("cases/stability/resting-linear.toml");
    let out = tempfile::tempdir().unwrap();
    let r = harness::study::stability::sweep(
        &path,
        Parameter::DtOmega,
        &[1.9, 1.98, 2.02, 2.1],
        &codes,
        out.path(),
    )
    .unwrap();
    for c in &codes {
        let b = r
            .boundaries
            .iter()
            .find(|(n, _)| n == c.name())
            .and_then(|(_, b)| *b);
        assert_eq!(b, Some(2.02), "{}: {:?}", c.name(), r.boundaries);
    }
}
