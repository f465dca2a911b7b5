//! `dembench diff` (issue 18): two runs of one kind, what changed between them, and the exit
//! status a CI job reads; `bench --repeat` for the noise of a bench diff; `--json` on stdout.

mod common;

use common::{finish, root, spawn};
use std::path::Path;
use std::time::Duration;

fn dembench(args: &[&str]) -> (Option<i32>, String, String) {
    finish(spawn(args, None), Duration::from_secs(600))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Two verify runs, one with the linear stiffness moved from 1000 to 1001 N/m: the diff names
/// the case, the code and the quantities and exits 1; a run against itself changes nothing and
/// exits 0; a verify run against a sweep is refused in one line.
#[test]
fn a_verify_diff_names_what_a_changed_constant_moved() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = std::fs::read_to_string(root().join("cases/collision/linear-e0.9.toml")).unwrap();
    for (name, k) in [("a", "1000.0"), ("b", "1001.0")] {
        let case = d.join(format!("{name}.toml"));
        std::fs::write(
            &case,
            text.replace("stiffness = 1000.0", &format!("stiffness = {k}")),
        )
        .unwrap();
        let out = d.join(format!("run-{name}"));
        let (code, stdout, stderr) = dembench(&[
            "verify",
            "--codes",
            "engine",
            "--cases",
            s(&case),
            "--out",
            s(&out),
        ]);
        assert_eq!(code, Some(0), "{stdout}{stderr}");
    }
    let (a, b) = (d.join("run-a"), d.join("run-b"));
    let (code, stdout, _) = dembench(&["diff", s(&a), s(&b), "--out", s(&d.join("d1"))]);
    assert_eq!(code, Some(1), "{stdout}");
    assert!(
        stdout.contains("changed: collision/linear-e0.9 [engine] restitution: ")
            && stdout.contains("[engine] curve:normal_force: differs by")
            && stdout.contains("of A's largest |value| (RMS "),
        "{stdout}"
    );
    assert!(d.join("d1/diff.json").exists() && d.join("d1/index.html").exists());
    let (code, stdout, _) = dembench(&["diff", s(&a), s(&a), "--out", s(&d.join("d2"))]);
    assert_eq!(code, Some(0), "{stdout}");
    assert!(stdout.contains("diff (verify): 0 of "), "{stdout}");

    let sweep = d.join("sweep");
    let case = root().join("cases/collision/linear-e0.5.toml");
    let (code, stdout, stderr) = dembench(&[
        "sweep",
        "dt",
        s(&case),
        "--divisions",
        "10,20",
        "--out",
        s(&sweep),
    ]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    let (code, _, stderr) = dembench(&["diff", s(&a), s(&sweep)]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("is a verify run and") && stderr.contains("a dt sweep run"),
        "{stderr}"
    );
}

/// A dt sweep and a stability sweep each repeated: every value and class the same (the engine
/// is deterministic), so each diff exits 0 having compared them all; `--json` puts the diff
/// alone on stdout.
#[test]
fn repeated_sweeps_diff_to_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = root().join("cases/collision/linear-e0.5.toml");
    for (kind, extra) in [
        ("dt", ["--divisions", "10,20,50"]),
        ("stability", ["--values", "0.5,1,3"]),
    ] {
        for run in ["a", "b"] {
            let out = d.join(format!("{kind}-{run}"));
            let args = [&["sweep", kind, s(&case)], &extra[..], &["--out", s(&out)]].concat();
            let (code, stdout, stderr) = dembench(&args);
            assert_eq!(code, Some(0), "{stdout}{stderr}");
        }
        let (a, b) = (d.join(format!("{kind}-a")), d.join(format!("{kind}-b")));
        let out = d.join(format!("{kind}-diff"));
        let (code, stdout, stderr) = dembench(&["diff", s(&a), s(&b), "--out", s(&out), "--json"]);
        assert_eq!(code, Some(0), "{stdout}{stderr}");
        let json: serde_json::Value = serde_json::from_str(&stdout).expect(&stdout);
        assert_eq!(json["items"].as_array().unwrap().len(), 0, "{json}");
        assert!(json["compared"].as_u64().unwrap() >= 3, "{json}");
        assert!(
            stderr.contains("0 of "),
            "the lines for people go to stderr: {stderr}"
        );
    }
}

/// `bench --repeat 3` records each round's throughputs as the row's samples, the row's figures
/// being the median round's; a bench diffed against itself judges every row against that noise
/// and changes nothing; `--json` prints bench.json's suite.
#[test]
fn bench_repeats_give_the_noise_of_a_bench_diff() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let deck = root().join("cases/bench/settle-10k.toml");
    let (code, stdout, stderr) = dembench(&[
        "bench",
        "--case",
        s(&deck),
        "--steps",
        "50",
        "--repeat",
        "3",
        "--codes",
        "engine",
        "--out",
        s(&out),
        "--json",
    ]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    let suite: serde_json::Value = serde_json::from_str(&stdout).expect(&stdout);
    let rows = suite["cases"][0]["results"].as_array().unwrap();
    for row in rows {
        let samples: Vec<f64> = row["samples_cpu"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(samples.len(), 3, "{row}");
        let mut sorted = samples.clone();
        sorted.sort_by(f64::total_cmp);
        assert_eq!(
            row["particle_steps_per_cpu_second"].as_f64(),
            Some(sorted[1]),
            "{row}"
        );
    }
    let (code, stdout, _) =
        dembench(&["diff", s(&out), s(&out), "--out", s(&dir.path().join("d"))]);
    assert_eq!(code, Some(0), "{stdout}");
    assert!(stdout.contains("0.0 % slower, noise "), "{stdout}");
    assert!(!stdout.contains("not measured"), "{stdout}");
}

/// `verify --json`: the report and the baseline comparison as one JSON document on stdout.
#[test]
fn verify_json_is_one_document_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let case = root().join("cases/collision/linear-e0.9.toml");
    let out = dir.path().join("v");
    let (code, stdout, stderr) = dembench(&[
        "verify",
        "--codes",
        "engine",
        "--cases",
        s(&case),
        "--out",
        s(&out),
        "--json",
    ]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).expect(&stdout);
    assert_eq!(json["verify"]["passed"], 1, "{json}");
    assert!(json["baseline"].is_null());
    assert!(stderr.contains("1 passed, 0 failed"), "{stderr}");
}
