//! Snapshots of outputs people review: the verification table of the engine-only collision and
//! wall cases (references and measured values to seven digits).

mod common;

use harness::case::load::discover;
use harness::outcome::CaseStatus;
use harness::report::text::table;
use harness::verify::verify_path;

#[test]
fn verify_table_of_the_collision_cases() {
    let out = tempfile::tempdir().unwrap();
    let mut verdicts = Vec::new();
    for dir in ["collision", "wall"] {
        for path in discover(&common::root().join("cases").join(dir)).unwrap() {
            verdicts.push(verify_path(&path, out.path(), &[]));
        }
    }
    assert!(verdicts.iter().all(|v| v.status == CaseStatus::Pass));
    insta::assert_snapshot!(table(&verdicts));
}

/// The loop case's force–overlap series at fixed sample points (every 4 µs): the hysteresis
/// loop of Luding's law, branch by branch.
#[test]
fn luding_loop_series_at_fixed_points() {
    let out = tempfile::tempdir().unwrap();
    let path = common::root().join("cases/luding/loop.toml");
    let verdict = verify_path(&path, out.path(), &[]);
    assert_eq!(verdict.status, CaseStatus::Pass, "{:?}", verdict.message);
    let series =
        harness::series::Series::read_csv(&verdict.out_dir.join("engine/series.csv")).unwrap();
    let (t, d, f) = (
        series.column("t").unwrap(),
        series.column("overlap").unwrap(),
        series.column("normal_force").unwrap(),
    );
    let mut text = String::from("t [s]        overlap [m]   normal_force [N]\n");
    for k in (0..t.len()).step_by(40) {
        text.push_str(&format!("{:.4e}   {:+.5e}  {:+.5e}\n", t[k], d[k], f[k]));
    }
    insta::assert_snapshot!(text);
}
