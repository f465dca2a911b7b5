//! The `dembench` CLI: bad input, instability, and the run/check/verify/list commands.

mod common;

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::{Path, PathBuf};

fn dembench() -> Command {
    Command::cargo_bin("dembench").unwrap()
}

/// The example case of the foundation issue, verbatim.
const EXAMPLE: &str = include_str!("../../cases/collision/linear-e0.5.toml");

fn write_case(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `dembench check` on a bad case and returns its single stderr line.
/// A case text that is refused with one line naming `field` and saying `says`.
fn rejected_at(text: String, field: &str, says: &str) {
    let (e, _) = rejected(&text);
    assert!(e.contains(&format!("field `{field}`")), "{field}: {e}");
    assert!(e.contains(says), "{field}: {e}");
}

fn rejected(text: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = write_case(dir.path(), "bad.toml", text);
    let out = dembench().arg("check").arg(&path).output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(&path.display().to_string()), "{stderr}");
    // `run` rejects it the same way, before writing anything.
    let out_dir = dir.path().join("out");
    dembench()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out_dir)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("error: "));
    assert!(!out_dir.exists());
    (stderr, path.display().to_string())
}

/// Values that passed `check` before (issue 20, "values accepted without a check" and
/// "diagnoses that blame the time step"): one line naming the field, from `check` and `run`.
#[test]
fn out_of_range_values_name_their_field() {
    rejected_at(
        EXAMPLE.to_string() + "\n[output]\nevery = 0\n",
        "output.every",
        "expected a positive number of steps between series rows, got 0",
    );
    rejected_at(
        EXAMPLE.to_string() + "\n[compare]\ntolerance = -1.0\n",
        "compare.tolerance",
        "expected a tolerance ≥ 0, got -1",
    );
    rejected_at(
        EXAMPLE.to_string() + "\n[compare.yade]\nrestitution = -0.1\n",
        "compare.yade.restitution",
        "expected a tolerance ≥ 0",
    );
    rejected_at(
        EXAMPLE.replacen("divisions = [50.0", "divisions = [-50.0", 1),
        "sweep.divisions[0]",
        "expected a positive n of Δt = t_c/n, got -50",
    );
    rejected_at(
        EXAMPLE.replacen(
            "orders = { restitution = 1.0, contact_duration = 1.0 }\n",
            "",
            1,
        ),
        "sweep",
        "expected `divisions` and `orders` together",
    );
    let biaxial =
        std::fs::read_to_string(common::root().join("cases/biaxial/2d-p100-mu0.1.toml")).unwrap();
    let packings = common::root().join("cases/packings");
    let biaxial = biaxial.replacen("\"../packings", &format!("\"{}", packings.display()), 1);
    let (e, _) = rejected(&biaxial.replacen("strain = 0.15", "strain = 2.0", 1));
    assert!(
        e.contains(".strain`") && e.contains("expected a strain below 1"),
        "{e}"
    );
    // A cyclic wall: each missing or bad part of its profile named, and the kinds kept apart.
    let cyclic =
        std::fs::read_to_string(common::root().join("cases/cyclic/triaxial-1728-mu0.3.toml"))
            .unwrap()
            .replacen("\"../packings", &format!("\"{}", packings.display()), 1);
    let top = "control = { mode = \"strain\", profile = \"cyclic\", strain = 4.0e-3, amplitude = 1.0e-3, duration = 3.0e-3, period = 3.0e-3, cycles = 3 }";
    assert!(cyclic.contains(top));
    let with = |new: &str| cyclic.replacen(top, new, 1);
    rejected_at(
        with(&top.replacen(", period = 3.0e-3", "", 1)),
        "wall[5].control.period",
        "`profile = \"cyclic\"` needs `period`",
    );
    rejected_at(
        with(&top.replacen("cycles = 3", "cycles = 0", 1)),
        "wall[5].control.cycles",
        "expected 1 or more cycles, got 0",
    );
    rejected_at(
        with(&top.replacen("amplitude = 1.0e-3", "amplitude = 0.999", 1)),
        "wall[5].control.amplitude",
        "expected |strain| + amplitude below 1",
    );
    rejected_at(
        with(&top.replacen(", duration = 3.0e-3", "", 1)),
        "wall[5].control.duration",
        "needs `duration`",
    );
    rejected_at(
        with(&top.replacen("profile = \"cyclic\"", "profile = \"cosine\"", 1)),
        "wall[5].control.amplitude",
        "belongs to `profile = \"cyclic\"` only",
    );
    rejected_at(
        cyclic.replacen("kind = \"cyclic\"", "kind = \"biaxial\"", 1),
        "wall[5].control.profile",
        "needs `kind = \"cyclic\"`",
    );
    rejected_at(
        with("control = { mode = \"strain\", strain = 4.0e-3 }"),
        "wall[5].control.profile",
        "expected `profile = \"cyclic\"`",
    );
    // A cycled pressure (load control): its parts named, and only in a cyclic case.
    let load = std::fs::read_to_string(
        common::root().join("studies/cyclic/triaxial-1728-mu0.3-load.toml"),
    )
    .unwrap()
    .replacen(
        "\"../../cases/packings",
        &format!("\"{}", packings.display()),
        1,
    );
    let top = "control = { mode = \"stress\", pressure = 1.0e4, pressure_end = 1.3e4, ramp = 3.0e-3, amplitude = 2.0e3, period = 3.0e-3, cycles = 3, mass = 1.0e-3, damping = 10.0 }";
    assert!(load.contains(top));
    let with = |new: &str| load.replacen(top, new, 1);
    rejected_at(
        with(&top.replacen(", period = 3.0e-3", "", 1)),
        "wall[5].control.period",
        "a cyclic pressure needs `period`",
    );
    rejected_at(
        with(&top.replacen(" pressure_end = 1.3e4,", "", 1)),
        "wall[5].control.pressure_end",
        "cyclic pressure needs `pressure_end`",
    );
    rejected_at(
        with(&top.replacen("amplitude = 2.0e3", "amplitude = 1.3e4", 1)),
        "wall[5].control.amplitude",
        "expected `amplitude` below `pressure_end`",
    );
    rejected_at(
        with(
            "control = { mode = \"stress\", pressure = 1.0e4, wave = \"triangle\", mass = 1.0e-3 }",
        ),
        "wall[5].control.wave",
        "`wave` belongs to a cyclic pressure",
    );
    rejected_at(
        load.replacen("kind = \"cyclic\"", "kind = \"biaxial\"", 1),
        "wall[5].control.amplitude",
        "a cyclic pressure needs `kind = \"cyclic\"`",
    );
    // A density whose reduced mass overflows is its fault, not the time step's.
    rejected_at(
        EXAMPLE.replacen("density = 2000.0", "density = 1e300", 1),
        "material.density",
        "expected finite values (an f64 overflow",
    );
    rejected_at(
        EXAMPLE.replacen("radius = 5.0e-4", "radius = 1e300", 1),
        "particle[0]",
        "its mass (density × volume) is inf kg",
    );
    // Inside the tagged [contact.normal] table, the key itself and its line.
    let (e, path) =
        rejected(&EXAMPLE.replacen("stiffness = 1000.0", "stiffness = \"1000\"  # N/m", 1));
    assert!(e.contains("field `contact.normal.stiffness`"), "{e}");
    let line = EXAMPLE
        .lines()
        .position(|l| l.starts_with("stiffness = "))
        .unwrap()
        + 1;
    assert!(e.contains(&format!("{path}:{line}:")), "{e}");
}

#[test]
fn malformed_case() {
    let (e, _) = rejected(&EXAMPLE.replace("[contact.normal]", "[contact.normal"));
    assert!(e.contains("malformed TOML"), "{e}");
    assert!(e.contains("expected"), "{e}");
}

#[test]
fn negative_radius() {
    let text = EXAMPLE.replacen("radius = 5.0e-4", "radius = -5.0e-4", 2);
    let text = text.replacen("radius = -5.0e-4", "radius = 5.0e-4", 1);
    let (e, _) = rejected(&text);
    assert!(e.contains("field `particle[1].radius`"), "{e}");
    assert!(
        e.contains("expected a positive radius in m, got -0.0005"),
        "{e}"
    );
}

#[test]
fn unknown_model() {
    let (e, _) = rejected(&EXAMPLE.replace("model = \"linear\"", "model = \"hooke\""));
    assert!(e.contains("field `contact.normal.model`"), "{e}");
    assert!(
        e.contains("unknown variant `hooke`, expected one of `linear`, `hertz`, `luding`"),
        "{e}"
    );
}

#[test]
fn missing_density() {
    let (e, _) = rejected(&EXAMPLE.replace("density = 2000.0\n", ""));
    assert!(e.contains("field `material[0].density`"), "{e}");
    assert!(e.contains("missing field `density`"), "{e}");
}

#[test]
fn unknown_field() {
    let (e, _) = rejected(&EXAMPLE.replace("stiffness = 1000.0", "stifness = 1000.0"));
    assert!(e.contains("field `contact.normal`"), "{e}");
    assert!(e.contains("unknown field `stifness`"), "{e}");
}

#[test]
fn overlapping_initial_particles() {
    let (e, _) = rejected(&EXAMPLE.replace("5.01e-4, 0.0, 0.0]", "4.0e-4, 0.0, 0.0]"));
    assert!(e.contains("field `particle[1]`"), "{e}");
    assert!(e.contains("initial overlap with particle[0]"), "{e}");
    assert!(
        e.contains("expected at most scene.initial_overlap_tolerance"),
        "{e}"
    );
}

#[test]
fn time_step_above_the_stability_limit() {
    let (e, _) = rejected(&EXAMPLE.replace("dt = 1.0e-7", "dt = 6.0e-5"));
    assert!(e.contains("field `time.dt`"), "{e}");
    assert!(
        e.contains("expected at most the stability limit 2/ω = 4.5765e-5 s"),
        "{e}"
    );
    assert!(e.contains("recommended dt ≤"), "{e}");
}

#[test]
fn an_unstable_run_stops_with_a_diagnostic_and_keeps_its_series() {
    let dir = tempfile::tempdir().unwrap();
    let text = EXAMPLE
        .replace("dt = 1.0e-7", "dt = 6.0e-5\nunstable_dt = \"allow\"")
        .replace("duration = 1.5e-4", "duration = 6.0e-3");
    let path = write_case(dir.path(), "unstable.toml", &text);
    let out = dir.path().join("out");
    let assert = dembench()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(3);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("unstable at step"), "{stderr}");
    assert!(stderr.contains("particle 1"), "{stderr}");
    assert!(stderr.contains("time step too large"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let series = std::fs::read_to_string(out.join("engine/series.csv")).unwrap();
    assert!(series.lines().count() >= 2, "{series}");
    assert!(out.join("engine/error.txt").exists());
}

#[test]
fn run_writes_series_and_summary_and_prints_the_comparison() {
    let dir = tempfile::tempdir().unwrap();
    let case = common::root().join("cases/collision/linear-e0.5.toml");
    dembench()
        .arg("run")
        .arg(&case)
        .arg("--out")
        .arg(dir.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("restitution"))
        .stdout(predicate::str::contains("pass"));
    let series = std::fs::read_to_string(dir.path().join("engine/series.csv")).unwrap();
    let header = series.lines().next().unwrap();
    for column in ["t", "overlap", "normal_force", "v1x", "v2x"] {
        assert!(header.split(',').any(|c| c == column), "{header}");
    }
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("engine/summary.json")).unwrap(),
    )
    .unwrap();
    for key in [
        "restitution",
        "contact_duration",
        "max_overlap",
        "max_normal_force",
        "kinetic_energy_before",
        "kinetic_energy_after",
    ] {
        assert!(summary[key].is_number(), "{key}: {summary}");
    }
    assert_eq!(summary["limit_force"], false);
}

#[test]
fn check_prints_the_time_step_advice() {
    dembench()
        .arg("check")
        .arg(common::root().join("cases/collision/hertz-elastic.toml"))
        .assert()
        .success()
        .stdout(predicate::str::contains("stability limit 2/ω"))
        .stdout(predicate::str::contains("recommended ≤"))
        // Which tolerance the advice is for: stability, not the collision tolerances.
        .stdout(predicate::str::contains(
            "t_c/50 is stable with a margin, not accurate to the collision tolerances",
        ));
}

#[test]
fn verify_fails_when_a_quantity_is_out_of_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let cases = dir.path().join("cases");
    std::fs::create_dir(&cases).unwrap();
    write_case(&cases, "good.toml", EXAMPLE);
    let strict =
        EXAMPLE.replace("linear-e0.5\"", "strict\"") + "\n[verify]\nrestitution = 1.0e-9\n";
    write_case(&cases, "strict.toml", &strict);
    let out = dir.path().join("out");
    dembench()
        .arg("verify")
        .arg("--cases")
        .arg(&cases)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(1)
        .stdout(predicate::str::contains("FAIL"))
        .stdout(predicate::str::contains("1 passed, 1 failed"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verify.json")).unwrap()).unwrap();
    assert_eq!(report["passed"], 1);
    assert_eq!(report["failed"], 1);
}

/// verify queues every external run at the start and judges a case once its runs are done:
/// the report keeps the cases' order, and every code of every case is judged against the
/// engine.
#[test]
fn verify_keeps_the_order_of_the_cases_and_judges_every_code() {
    let dir = tempfile::tempdir().unwrap();
    let cases = dir.path().join("cases");
    std::fs::create_dir(&cases).unwrap();
    let root = common::root().join("cases");
    for (from, to) in [
        ("collision/linear-e0.9.toml", "a.toml"),
        ("wall/linear-e0.5.toml", "b.toml"),
        ("collision/linear-e0.5.toml", "c.toml"),
    ] {
        std::fs::copy(root.join(from), cases.join(to)).unwrap();
    }
    let out = dir.path().join("out");
    dembench()
        .arg("verify")
        .arg("--cases")
        .arg(&cases)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verify.json")).unwrap()).unwrap();
    let cases = report["cases"].as_array().unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c["path"].as_str().unwrap()).collect();
    assert!(
        names.len() == 3
            && names[0].ends_with("a.toml")
            && names[1].ends_with("b.toml")
            && names[2].ends_with("c.toml"),
        "{names:?}"
    );
    for case in cases {
        let codes = case["codes"].as_array().unwrap();
        assert_eq!(
            codes.len(),
            harness::backend::all_code_names().len() - 1,
            "{case}"
        );
        for code in codes.iter().filter(|c| c["status"] == "finished") {
            assert!(!code["cross"].as_array().unwrap().is_empty(), "{code}");
        }
    }
}

#[test]
fn list_shows_every_shipped_case() {
    dembench()
        .arg("list")
        .arg("--cases")
        .arg(common::root().join("cases"))
        .assert()
        .success()
        .stdout(predicate::str::contains("collision/linear-e0.5"))
        .stdout(predicate::str::contains("bench/settle-10k"))
        .stdout(predicate::str::contains("wall/hertz-elastic"));
}

/// Bad wall controls and a missing packing name their fields (the example plus a box of walls).
#[test]
fn bad_wall_control_and_packing() {
    let boxed = |control: &str| {
        format!(
            "{EXAMPLE}\n[[wall]]\nname = \"floor\"\npoint = [0.0, 0.0, -1.0e-3]\nnormal = [0.0, 0.0, 1.0]\n\
             [[wall]]\nname = \"lid\"\npoint = [0.0, 0.0, 1.0e-3]\nnormal = [0.0, 0.0, -1.0]\ncontrol = {control}\n"
        )
    };
    let (e, _) = rejected(&boxed(
        "{ mode = \"strain\", strain = 0.1, displacement = 1.0e-4 }",
    ));
    assert!(e.contains("field `wall[1].control`"), "{e}");
    assert!(
        e.contains("exactly one of `strain` and `displacement`"),
        "{e}"
    );
    let (e, _) = rejected(&boxed(
        "{ mode = \"stress\", pressure = 10.0, mass = -1.0 }",
    ));
    assert!(e.contains("field `wall[1].control.mass`"), "{e}");
    assert!(
        e.contains("expected a positive wall mass in kg, got -1"),
        "{e}"
    );
    let (e, _) = rejected(&boxed("{ mode = \"stress\", pressure = 10.0, mass = 1.0 }"));
    assert!(e.contains("field `wall[1].control`"), "{e}");
    assert!(e.contains("opposite axis-aligned walls"), "{e}");
    let (e, _) = rejected(&EXAMPLE.replacen(
        "[[particle]]",
        "[packing]\nfile = \"missing.json\"\nmaterial = \"glass\"\n\n[[particle]]",
        1,
    ));
    assert!(e.contains("field `packing.file`"), "{e}");
    assert!(e.contains("cannot read packing"), "{e}");
    let (e, _) = rejected(&EXAMPLE.replace("[time]", "[scene]\ndimension = 4\n\n[time]"));
    assert!(
        e.contains("field `scene.dimension`: expected 2 or 3, got 4"),
        "{e}"
    );
}

/// `git status` of the work tree, untracked files included.
fn tree_status(root: &Path) -> String {
    let out = std::process::Command::new("git")
        .args(["status", "--porcelain", "--untracked-files=all"])
        .current_dir(root)
        .output()
        .expect("git runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// `dembench verify` in the workspace, with every installed code, writes only into its output
/// folder: the work tree is as it was (`liggghts -h` used to leave `log.liggghts` wherever it
/// was asked for its version).
#[test]
fn verify_leaves_the_work_tree_clean() {
    let root = common::root();
    let before = tree_status(&root);
    let out = tempfile::tempdir().unwrap();
    let junit = out.path().join("junit.xml");
    dembench()
        .current_dir(&root)
        .args([
            "verify",
            "--cases",
            "cases/collision/linear-e0.9.toml",
            "--out",
        ])
        .arg(out.path())
        .arg("--junit")
        .arg(&junit)
        .assert()
        .success();
    // One JUnit test case per code, the engine and each external code, none failing.
    let text = std::fs::read_to_string(&junit).unwrap();
    let report = quick_junit::Report::deserialize_from_str(&text).unwrap();
    let cases = &report.test_suites[0].test_cases;
    assert_eq!(
        cases.len(),
        harness::backend::all_code_names().len(),
        "{text}"
    );
    assert!(cases
        .iter()
        .all(|c| c.name.as_str() == "collision/linear-e0.9"));
    assert_eq!(report.failures + report.errors, 0, "{text}");
    dembench()
        .current_dir(&root)
        .arg("codes")
        .assert()
        .success();
    assert_eq!(tree_status(&root), before);
    assert!(out.path().join("verify.json").exists());
}

/// `dembench bench --threads 1,2`: one engine row per thread count, the speed-up, the series
/// byte-identical on both, and the engine's memory measured by the counting allocator.
#[test]
fn bench_runs_each_thread_count_and_compares_their_series() {
    let dir = tempfile::tempdir().unwrap();
    dembench()
        .args([
            "bench",
            "--codes",
            "engine",
            "--steps",
            "30",
            "--threads",
            "1,2",
        ])
        .arg("--case")
        .arg(common::root().join("cases/bench/settle-10k.toml"))
        .arg("--out")
        .arg(dir.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("byte-identical"));
    let text = std::fs::read_to_string(dir.path().join("bench.json")).unwrap();
    let suite = harness::outcome::BenchSuite::from_json(&text).unwrap();
    let [report] = suite.cases.as_slice() else {
        panic!("one deck expected, got {}", suite.cases.len())
    };
    let engine: Vec<_> = report
        .results
        .iter()
        .filter(|r| r.code == "engine")
        .collect();
    let threads: Vec<_> = engine.iter().map(|r| r.threads).collect();
    assert_eq!(threads, [Some(1), Some(2)]);
    assert_eq!(report.identical_across_threads, Some(true));
    assert_eq!(report.thread_speedup.len(), 2);
    assert!(report.thread_speedup[1].1 > 0.0);
    // The particle arrays alone are 10 000 × (17 f64 + …): well over 1 MB.
    for r in &engine {
        let bytes = r
            .peak_memory_bytes
            .expect("the engine's memory is measured");
        assert!(bytes > 1_000_000, "{bytes} B");
    }
    assert!(dir.path().join("index.html").is_file());
}

/// `verify --baseline`: a repeated run changes nothing, against the run or its saved baseline;
/// the same case with one law constant
/// changed on purpose (k = 1000 → 1001 N/m) fails, naming the case, the code and the quantity.
#[test]
fn verify_against_a_baseline_catches_a_changed_constant() {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let case = root.join("cases/collision/linear-e0.9.toml");
    let run = |cases: &std::path::Path, out: &str, baseline: Option<&str>| {
        let mut c = dembench();
        c.args(["verify", "--codes", "engine", "--cases"])
            .arg(cases)
            .arg("--out")
            .arg(dir.path().join(out));
        if let Some(b) = baseline {
            c.arg("--baseline").arg(dir.path().join(b));
        }
        c.assert()
    };
    run(&case, "first", None).success();
    run(&case, "again", Some("first"))
        .success()
        .stdout(predicate::str::contains("baseline: 0 of"));
    // A saved baseline (verify.json and downsampled series) judges the same.
    dembench()
        .args(["baseline", "save"])
        .arg(dir.path().join("first"))
        .arg("--out")
        .arg(dir.path().join("saved"))
        .args(["--rows", "50"])
        .assert()
        .success()
        .stdout(predicate::str::contains("baseline: 1 series"));
    run(&case, "again-saved", Some("saved"))
        .success()
        .stdout(predicate::str::contains("baseline: 0 of"));
    let changed = dir.path().join("changed/collision");
    std::fs::create_dir_all(&changed).unwrap();
    let text = std::fs::read_to_string(&case).unwrap();
    assert!(text.contains("stiffness = 1000.0"));
    let path = changed.join("linear-e0.9.toml");
    std::fs::write(
        &path,
        text.replace("stiffness = 1000.0", "stiffness = 1001.0"),
    )
    .unwrap();
    run(&path, "third", Some("first"))
        .code(1)
        .stdout(predicate::str::contains(
            "changed against the baseline: collision/linear-e0.9 [engine] restitution",
        ));
    let json = std::fs::read_to_string(dir.path().join("third/baseline.json")).unwrap();
    assert!(json.contains("\"quantity\": \"max_overlap\""), "{json}");
}

/// A code's folder starts empty: with a fake `liggghts` that exits 0 and writes nothing, a run
/// into a folder that holds an earlier real run fails (before, the old dump was parsed and every
/// check passed), `dembench run` exits 1 as `verify` would, and no old summary stays behind.
#[test]
fn a_rerun_never_reads_the_files_of_an_earlier_run() {
    if !harness::backend::on_path("liggghts") {
        eprintln!("LIGGGHTS not installed (apt-get install -y liggghts): test skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let case = common::root().join("cases/collision/linear-e0.9.toml");
    dembench()
        .args(["run", "--codes", "engine,liggghts", "--out"])
        .arg(&out)
        .arg(&case)
        .assert()
        .success();
    assert!(out.join("liggghts/dump.txt").exists());
    assert!(out.join("liggghts/summary.json").exists());
    let path = common::fake_liggghts(dir.path(), "exit 0", false);
    dembench()
        .env("PATH", path)
        .args(["run", "--codes", "engine,liggghts", "--out"])
        .arg(&out)
        .arg(&case)
        .assert()
        .code(1)
        .stdout(predicate::str::contains("[liggghts]").and(predicate::str::contains("unparsable")));
    assert!(!out.join("liggghts/dump.txt").exists());
    assert!(!out.join("liggghts/summary.json").exists());
}

/// A hanging binary cannot stall a run: `dembench codes` with a `liggghts` that sleeps for ten
/// minutes kills its version probe after DEMBENCH_PROBE_TIMEOUT (1 s here) and goes on.
#[test]
fn a_hanging_version_probe_is_cut_off() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::fake_liggghts(dir.path(), "exec sleep 600", false);
    let start = std::time::Instant::now();
    dembench()
        .env("PATH", path)
        .env("DEMBENCH_PROBE_TIMEOUT", "1")
        .arg("codes")
        .timeout(std::time::Duration::from_secs(120))
        .assert()
        .success()
        .stdout(predicate::str::is_match(r"(?m)^liggghts +yes +\?$").unwrap());
    // Two probes (liggghts and liggghts-hysteresis) of 1 s each, and the rest of the table.
    assert!(start.elapsed() < std::time::Duration::from_secs(60));
}

/// The staged cases' and the sintering law's bad input: one line naming the field.
#[test]
fn bad_stages_and_sintering_tables() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let packings = root.join("cases/packings").display().to_string();
    let base = std::fs::read_to_string(root.join("cases/staged/sintering-2d.toml"))
        .unwrap()
        .replace("../packings", &packings);
    rejected_at(
        base.replacen(
            "duration = 0.1\ntemperature = 900.0",
            "temperature = 900.0",
            1,
        ),
        "stage[1].duration",
        "missing: expected the stage's simulated time in s",
    );
    rejected_at(
        base.replacen(
            "walls.top = { mode = \"strain\"",
            "walls.lid = { mode = \"strain\"",
            1,
        ),
        "stage[6].walls.lid",
        "no wall of that name; the walls are left, right, bottom, top",
    );
    rejected_at(
        base.replacen("duration = 1.05", "duration = 1.1", 1),
        "time.duration",
        "expected the stages' total, 1.05 s",
    );
    rejected_at(
        base.replacen("temperature = 900.0", "temperature = -900.0", 1),
        "stage[1].temperature",
        "expected a positive temperature in K",
    );
    rejected_at(
        base.replacen("time_scale = 2.0e-2", "time_scale = -2.0e-2", 1),
        "contact.normal.time_scale",
        "expected a positive sintering time t0 in s",
    );
    rejected_at(
        base.replacen(
            "temperature = [[0.0, 300.0]]",
            "temperature = [[1.0, 300.0], [0.5, 400.0]]",
            1,
        ),
        "contact.normal.temperature",
        "expected times in order",
    );
    rejected_at(
        base.replacen("[900.0, 0.5, 1.0, 3.0]", "[900.0, 0.0, 1.0, 3.0]", 1),
        "contact.normal.stiffness",
        "k1 factor > 0",
    );
    rejected_at(
        base.replacen(
            "name = \"top\"\nnormal = [0.0, 0.0, -1.0]",
            "name = \"top\"\nnormal = [0.0, 0.0, -1.0]\ncontrol = { mode = \"strain\", strain = 0.1 }",
            1,
        ),
        "wall[3].control",
        "a staged case sets the wall controls per stage",
    );
    // A stage's temperature needs the sintering law.
    let luding = std::fs::read_to_string(root.join("cases/staged/pct-2d.toml"))
        .unwrap()
        .replace("../packings", &packings)
        .replacen(
            "name = \"relaxation\"",
            "name = \"relaxation\"\ntemperature = 600.0",
            1,
        );
    rejected_at(
        luding,
        "stage[1].temperature",
        "needs [contact.normal] model = \"sintering\"",
    );
    rejected_at(
        base.replacen(
            "walls.top = { mode = \"stress\", pressure = 120.0",
            "walls.bottom = { mode = \"stress\", pressure = 120.0",
            1,
        ),
        "stage[5].vibration",
        "a vibration test needs the top wall stress-controlled",
    );
    rejected_at(
        base.replacen("kind = \"staged\"", "kind = \"biaxial\"", 1),
        "stage",
        "only a kind = \"staged\" case has stages",
    );
}

/// Sizes are checked before anything runs (issue 20): steps, particles (with checked
/// arithmetic) and series rows, each naming its field and the limit that can be raised.
#[test]
fn sizes_are_checked_before_anything_runs() {
    let (e, _) = rejected(&EXAMPLE.replace("duration = 1.5e-4", "duration = 1.0e300"));
    assert!(e.contains("field `time.duration`"), "{e}");
    assert!(
        e.contains("expected at most 1000000000 time steps (scene.max_steps)"),
        "{e}"
    );
    let lattice = |count: &str| {
        EXAMPLE.replacen(
            "[[particle]]",
            &format!(
                "[[lattice]]\nmaterial = \"glass\"\nradius = 5.0e-4\norigin = [0.0, 0.0, 0.0]\n\
                 spacing = 1.2e-3\ncount = {count}\n\n[[particle]]"
            ),
            1,
        )
    };
    let (e, _) = rejected(&lattice("[1000, 1000, 1000]"));
    assert!(e.contains("field `lattice[0].count`"), "{e}");
    assert!(e.contains("got 1000000000 from [1000, 1000, 1000]"), "{e}");
    let (e, _) = rejected(&lattice("[4294967296, 4294967296, 1]"));
    assert!(e.contains("got 2^64 or more"), "{e}");
    // A collision writes every step: 1.5e7 rows are too many, unless asked for.
    let long = EXAMPLE.replace("duration = 1.5e-4", "duration = 1.5");
    let (e, _) = rejected(&long);
    assert!(e.contains("field `output.every`"), "{e}");
    assert!(
        e.contains("15000001 rows, expected at most 10000000"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let raised = long.replace("[time]", "[scene]\nmax_rows = 20000000\n\n[time]");
    let path = write_case(dir.path(), "raised.toml", &raised);
    dembench().arg("check").arg(&path).assert().success();
}

/// Bad `[scene.periodic]` and `[gas]` tables get one line naming the field.
#[test]
fn bad_periodic_boxes_and_gases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let base = std::fs::read_to_string(root.join("cases/cooling/haff-3d.toml")).unwrap();
    rejected_at(
        base.replacen("y = [0.0, 0.0276]", "y = [0.0276, 0.0]", 1),
        "scene.periodic.y",
        "expected [lo, hi] in m with lo < hi",
    );
    // Longer than twice the reach 2·(2r + skin) = 2.4 mm, but too crowded for 2000 spheres.
    rejected_at(
        base.replacen("z = [0.0, 0.0276]", "z = [0.0, 0.0025]", 1),
        "gas",
        "too dense for random sequential addition",
    );
    rejected_at(
        base.replacen("z = [0.0, 0.0276]", "z = [0.0, 0.0023]", 1)
            .replacen("count = 2000", "count = 10", 1),
        "scene.periodic.z",
        "not above twice the reach",
    );
    rejected_at(
        base.replacen("z = [0.0, 0.0276]\n", "", 1),
        "gas",
        "a gas fills a box periodic along x, y, z",
    );
    rejected_at(
        base.replacen("temperature = 1.0", "temperature = -1.0", 1),
        "gas.temperature",
        "expected a positive temperature in m²/s²",
    );
    rejected_at(
        base.replacen("count = 2000", "count = 0", 1),
        "gas.count",
        "expected 1 to",
    );
    rejected_at(
        base.replacen(
            "[scene.periodic]",
            "[scene]\ngravity = [0.0, 0.0, -9.81]\n\n[scene.periodic]",
            1,
        ),
        "scene.gravity",
        "expected none in a gas (cooling or agglomeration)",
    );
    rejected_at(
        base.replacen(
            "[scene.periodic]",
            "[scene]\ndimension = 2\n\n[scene.periodic]",
            1,
        ),
        "scene.periodic.y",
        "expected no y in 2D",
    );
    rejected_at(
        base.replacen("[gas]", "[[particle]]\nmaterial = \"glass\"\nradius = 5.0e-4\nposition = [0.03, 0.01, 0.01]\n\n[gas]", 1),
        "particle[0]",
        "outside the periodic box [0, 0.0276) of scene.periodic.x",
    );
    // Two spheres 0.4 mm apart through the x faces (27.2 mm inside the box): 0.6 mm deep.
    let pair = "[[particle]]\nmaterial = \"glass\"\nradius = 5.0e-4\nposition = [0.0002, 0.01, \
                0.01]\n\n[[particle]]\nmaterial = \"glass\"\nradius = 5.0e-4\nposition = \
                [0.0274, 0.01, 0.01]\n\n[gas]";
    rejected_at(
        base.replacen("[gas]", pair, 1),
        "particle[1]",
        "initial overlap with particle[0] is 6.0000e-4 m",
    );
    rejected_at(
        base.replacen(
            "[gas]",
            "[[wall]]\nname = \"side\"\npoint = [0.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\n\n[gas]",
            1,
        ),
        "wall[0].normal",
        "cuts x, which is periodic",
    );
}
