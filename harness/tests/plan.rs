//! Suites split across jobs (issue 19): a plan's shares, run as parallel processes and merged,
//! give what the unsplit command gives; a missing share is named and the rest is merged.

mod common;

use common::{finish, root, spawn};
use std::path::Path;
use std::time::Duration;

fn dembench(args: &[&str]) -> (Option<i32>, String) {
    let (code, stdout, stderr) = finish(spawn(args, None), Duration::from_secs(600));
    (code, stdout + &stderr)
}

/// Runs shares 0/2 and 1/2 of `plan` at the same time, into `dir/s0` and `dir/s1`.
fn run_two_shares(dir: &Path, plan: &Path) {
    let children: Vec<_> = (0..2)
        .map(|i| {
            let out = dir.join(format!("s{i}"));
            let shard = format!("{i}/2");
            spawn(
                &[
                    "run-plan",
                    plan.to_str().unwrap(),
                    "--shard",
                    &shard,
                    "--out",
                    out.to_str().unwrap(),
                ],
                None,
            )
        })
        .collect();
    for child in children {
        let (code, stdout, stderr) = finish(child, Duration::from_secs(600));
        assert_eq!(code, Some(0), "{stdout}{stderr}");
    }
}

/// Runs the plan's two shares at once and merges them into `dir/merged`: its path and the
/// merge's output.
fn split_and_merge(dir: &Path, plan: &Path) -> (std::path::PathBuf, String) {
    run_two_shares(dir, plan);
    let merged = dir.join("merged");
    let (code, out) = dembench(&[
        "merge",
        dir.join("s0").to_str().unwrap(),
        dir.join("s1").to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{out}");
    (merged, out)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// What a sweep's result says, less its timings (each run's own).
fn without_timings(mut sweep: serde_json::Value) -> serde_json::Value {
    for run in sweep["runs"].as_array_mut().unwrap() {
        run.as_object_mut().unwrap().remove("cpu_seconds");
    }
    for c in sweep["cheapest"].as_array_mut().unwrap() {
        c.as_object_mut().unwrap().remove("cpu_seconds");
    }
    sweep
}

/// A dt sweep of five runs, planned, split into 2 shares run as 2 processes at once, and
/// merged: its sweep.json is the unsplit sweep's, value for value (every error, order and
/// cheapest setting; only the CPU seconds are each run's own), and every run's folder is there.
#[test]
fn a_sweep_in_two_shares_merges_into_the_unsplit_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = root().join("cases/collision/linear-e0.5.toml");
    let case = case.to_str().unwrap();
    let plan = d.join("plan.json");
    let sweep = ["sweep", "dt", case, "--divisions", "10,20,50,100,200"];
    let (code, out) = dembench(&[&sweep[..], &["--plan", plan.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("5 runs"), "{out}");
    let (merged, _) = split_and_merge(d, &plan);
    let whole = d.join("whole");
    let (code, out) = dembench(&[&sweep[..], &["--out", whole.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{out}");
    let (a, b) = (
        json(&merged.join("sweep.json")),
        json(&whole.join("sweep.json")),
    );
    assert_eq!(a["runs"].as_array().unwrap().len(), 5);
    assert_eq!(without_timings(a), without_timings(b));
    for n in [10, 20, 50, 100, 200] {
        let run = merged.join(format!("velocity_verlet/dt-tc-over-{n}/engine/series.csv"));
        assert!(run.exists(), "{}", run.display());
    }
    assert!(merged.join("index.html").exists());
}

/// A stability sweep of four values of Δt·ω, from stable to unstable, in the engine and LIGGGHTS, planned,
/// split into 2 shares run at once and merged: its stability.json is the unsplit sweep's,
/// class for class and boundary for boundary.
#[test]
fn a_stability_sweep_in_two_shares_merges_into_the_unsplit_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = root().join("cases/collision/linear-e0.5.toml");
    let sweep = [
        "sweep",
        "stability",
        case.to_str().unwrap(),
        "--parameter",
        "dt_omega",
        "--values",
        "0.5,1.9,2.1,3",
        "--codes",
        "engine,liggghts",
    ];
    let plan = d.join("plan.json");
    let (code, out) = dembench(&[&sweep[..], &["--plan", plan.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("4 runs"), "{out}");
    let (merged, out) = split_and_merge(d, &plan);
    for code in ["engine", "liggghts"] {
        let line = format!("boundary ({code}): unstable from dt_omega = ");
        assert!(out.contains(&line), "{out}");
    }
    let whole = d.join("whole");
    let (code, out) = dembench(&[&sweep[..], &["--out", whole.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{out}");
    let (a, b) = (
        json(&merged.join("stability.json")),
        json(&whole.join("stability.json")),
    );
    assert_eq!(a["runs"].as_array().unwrap().len(), 8, "{a}");
    assert_eq!(a, b);
    for v in ["0.5", "1.9", "2.1", "3"] {
        let run = merged.join(format!("dt_omega-{v}/engine/series.csv"));
        assert!(run.exists(), "{}", run.display());
    }
    assert!(merged.join("plots/stability-map.svg").exists());
}

/// A verify of three cases in 2 shares merges into the unsplit verify's verdicts, in the
/// same order; without its second share, the merge names the missing cases, reports the rest
/// and exits 1.
#[test]
fn a_verify_in_two_shares_merges_and_names_a_missing_share() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = d.join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    for (from, to) in [
        ("collision/linear-e0.9.toml", "a.toml"),
        ("collision/linear-e0.5.toml", "b.toml"),
        ("wall/linear-e0.5.toml", "c.toml"),
    ] {
        std::fs::copy(root().join("cases").join(from), cases.join(to)).unwrap();
    }
    let plan = d.join("plan.json");
    let verify = [
        "verify",
        "--codes",
        "engine",
        "--cases",
        cases.to_str().unwrap(),
    ];
    let (code, out) = dembench(&[&verify[..], &["--plan", plan.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{out}");
    run_two_shares(d, &plan);
    let merged = d.join("merged");
    let (s0, s1) = (d.join("s0"), d.join("s1"));
    let merge = |shares: &[&Path], out: &Path| {
        let mut args = vec!["merge".to_string()];
        args.extend(shares.iter().map(|s| s.display().to_string()));
        args.extend(["--out".into(), out.display().to_string()]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        dembench(&args)
    };
    let (code, out) = merge(&[&s0, &s1], &merged);
    assert_eq!(code, Some(0), "{out}");
    let whole = d.join("whole");
    let (code, out) = dembench(&[&verify[..], &["--out", whole.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{out}");
    let verdicts = |v: serde_json::Value| -> Vec<String> {
        v["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| format!("{} {} {}", c["name"], c["status"], c["checks"]))
            .collect()
    };
    let merged_verdicts = verdicts(json(&merged.join("verify.json")));
    assert_eq!(merged_verdicts.len(), 3);
    assert_eq!(merged_verdicts, verdicts(json(&whole.join("verify.json"))));
    assert!(merged.join("index.html").exists());

    std::fs::remove_dir_all(&s1).unwrap();
    let partial = d.join("partial");
    let (code, out) = merge(&[&s0, &s1], &partial);
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.contains("share 1/2 never reported") && out.contains("b.toml"),
        "{out}"
    );
    assert_eq!(
        json(&partial.join("verify.json"))["cases"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
}

/// A shard outside its plan's count, and a folder that is no share, are refused in one line.
#[test]
fn bad_shards_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let plan = d.join("plan.json");
    let case = root().join("cases/collision/linear-e0.9.toml");
    let (code, out) = dembench(&[
        "verify",
        "--cases",
        case.to_str().unwrap(),
        "--plan",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{out}");
    let (code, out) = dembench(&[
        "run-plan",
        plan.to_str().unwrap(),
        "--shard",
        "2/2",
        "--out",
        d.join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("expected i/N with 0 ≤ i < N"), "{out}");
    let y = d.join("y");
    let (code, out) = dembench(&["merge", d.to_str().unwrap(), "--out", y.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("no share to merge"), "{out}");
    assert!(
        !d.join("x").exists() && !y.exists(),
        "refused before writing"
    );
}

/// A case that counts the harness's heap runs before the engine's other cases (before any
/// external run starts, so it waits for none), and its verdict keeps its place among the
/// paths.
#[test]
fn a_heap_counting_case_runs_first_and_keeps_its_place() {
    let dir = tempfile::tempdir().unwrap();
    let root = common::root().join("cases");
    let (a, b) = (dir.path().join("a.toml"), dir.path().join("b.toml"));
    let soak = std::fs::read_to_string(root.join("stability/energy-drift-hertz.toml")).unwrap();
    assert!(soak.contains("\n[verify]\n"));
    std::fs::write(
        &a,
        soak.replace("\n[verify]\n", "\n[verify]\nheap_growth = 1.0\n"),
    )
    .unwrap();
    std::fs::copy(root.join("collision/linear-e0.9.toml"), &b).unwrap();
    let mut seen = Vec::new();
    let verdicts =
        harness::verify::verify_paths(&[b.clone(), a.clone()], &dir.path().join("out"), &[], |v| {
            seen.push(v.path.clone())
        });
    assert_eq!(seen, [a.clone(), b.clone()]);
    let paths: Vec<_> = verdicts.iter().map(|v| v.path.clone()).collect();
    assert_eq!(paths, [b, a]);
}
