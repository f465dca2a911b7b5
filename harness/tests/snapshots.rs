//! Snapshots of outputs people review: the verification table of the engine-only collision and
//! wall cases (references and measured values to seven digits).

mod common;

use harness::case::load::discover;
use harness::verify::{table, verify_path};

#[test]
fn verify_table_of_the_collision_cases() {
    let out = tempfile::tempdir().unwrap();
    let mut verdicts = Vec::new();
    for dir in ["collision", "wall"] {
        for path in discover(&common::root().join("cases").join(dir)).unwrap() {
            verdicts.push(verify_path(&path, out.path()));
        }
    }
    assert!(verdicts.iter().all(|v| v.status == "pass"));
    insta::assert_snapshot!(table(&verdicts));
}
