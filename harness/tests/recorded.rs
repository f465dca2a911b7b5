//! The engine against numbers recorded with LIGGGHTS 3.8.0 and LAMMPS (reference/).
//!
//! Both codes integrate with velocity Verlet and feed the half-step velocity to the dashpot, as
//! the engine does by default, so the engine must reproduce every digit they printed.

mod common;

use engine::contact::normal::calibrate::RestitutionRule;
use engine::contact::NormalModel;
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Deserialize)]
struct Recorded {
    run: Vec<Run>,
}

#[derive(Deserialize)]
struct Run {
    case: String,
    dt: f64,
    codes: String,
    #[serde(flatten)]
    values: BTreeMap<String, f64>,
}

/// Half a unit in the sixth significant digit: the precision the values were printed with.
fn print_precision(v: f64) -> f64 {
    0.5 * 10f64.powi(v.abs().log10().floor() as i32 - 5)
}

#[test]
fn engine_reproduces_liggghts_and_lammps_to_the_printed_digits() {
    let text = std::fs::read_to_string(common::root().join("reference/liggghts-lammps-2022.toml"))
        .unwrap();
    let recorded: Recorded = toml::from_str(&text).unwrap();
    let mut failures = Vec::new();
    for run in &recorded.run {
        let mut case = common::with_dt(&common::shipped(&run.case), run.dt);
        // The codes set the dashpot from e by the free contact's formula even when the force is
        // clamped (LIGGGHTS `limitForce`, LAMMPS `limit_damping`): the engine's
        // `restitution_rule = "unclamped"`.
        if let NormalModel::Linear(p) = &mut case.file.contact.normal {
            p.restitution_rule = RestitutionRule::Unclamped;
        }
        if let NormalModel::Hertz(p) = &mut case.file.contact.normal {
            p.restitution_rule = RestitutionRule::Unclamped;
        }
        let summary = common::run(&case);
        for (quantity, expected) in &run.values {
            let got = summary.get(quantity).expect("known quantity");
            let line = format!(
                "{} dt={:e} {quantity}: engine {got:.7e}, {} {expected:e}",
                run.case, run.dt, run.codes
            );
            println!("{line}");
            if (got - expected).abs() > print_precision(*expected) * 1.0001 {
                failures.push(line);
            }
        }
    }
    assert!(failures.is_empty(), "mismatches:\n{}", failures.join("\n"));
}
