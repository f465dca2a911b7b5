//! Checkpoint and restart (issue 20): a run killed after a checkpoint, or stopped by SIGINT,
//! and continued with `dembench run --resume DIR` writes the same series.csv (byte for byte),
//! snapshots and measured quantities as the run that never stopped; a checkpoint of another
//! case is refused with one line.

mod common;

use common::{finish, root, signal_engine_run, spawn, wait_for};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A shipped case with some lines replaced, written into `dir` (its packing path made
/// absolute, so that the copy finds it).
fn variant(dir: &Path, shipped: &str, edits: &[(&str, &str)]) -> String {
    let original = root().join("cases").join(shipped);
    let mut text = std::fs::read_to_string(&original).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{shipped} has no `{from}`");
        text = text.replace(from, to);
    }
    let packings = root().join("cases/packings");
    text = text.replace("\"../packings/", &format!("\"{}/", packings.display()));
    let path = dir.join(shipped.replace('/', "-"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn dembench(args: &[&str]) -> (Option<i32>, String) {
    let (code, _, stderr) = finish(spawn(args, None), Duration::from_secs(300));
    (code, stderr)
}

/// A run straight through: its output folder and exit code (a shortened case may miss its
/// checks, and exit 1).
struct Straight {
    out: PathBuf,
    exit: Option<i32>,
}

fn straight(case: &str, dir: &Path) -> Straight {
    let out = dir.join("straight");
    let (exit, stderr) = dembench(&[
        "run",
        "--codes",
        "engine",
        "--out",
        out.to_str().unwrap(),
        case,
    ]);
    assert!(matches!(exit, Some(0 | 1)), "{stderr}");
    Straight { out, exit }
}

/// Continues the run in `out` and asserts that it ends as the straight run did.
fn assert_resumed_as(case: &str, out: &Path, straight: &Straight) {
    let (code, stderr) = dembench(&["run", case, "--resume", out.to_str().unwrap()]);
    assert_eq!(code, straight.exit, "{stderr}");
    let reference = &straight.out;
    let read = |dir: &Path, f: &str| std::fs::read(dir.join("engine").join(f)).unwrap();
    assert!(
        read(out, "series.csv") == read(reference, "series.csv"),
        "the resumed series differs from the uninterrupted one"
    );
    let summary = |dir: &Path| -> serde_json::Value {
        serde_json::from_slice(&read(dir, "summary.json")).unwrap()
    };
    let (a, b) = (summary(out), summary(reference));
    let timings = [
        "wall_seconds",
        "cpu_seconds",
        "particle_steps_per_second",
        "particle_steps_per_cpu_second",
        "phases",
        "peak_memory_bytes",
        "heap_growth",
    ];
    let mut compared = 0;
    for (key, value) in b.as_object().unwrap() {
        if !timings.contains(&key.as_str()) {
            assert_eq!(a[key], *value, "{key}");
            compared += 1;
        }
    }
    assert!(compared > 10, "{b}");
    assert!(
        !out.join("engine/checkpoint.bin").exists(),
        "a finished run leaves no checkpoint"
    );
}

/// `dembench run` of `case` into `out` with `--checkpoint-every every`, killed outright
/// (SIGKILL) as soon as its first checkpoint is on disk.
fn killed_after_a_checkpoint(case: &str, out: &Path, every: &str) {
    let out_arg = out.to_str().unwrap();
    let args = [
        "run",
        "--codes",
        "engine",
        "--checkpoint-every",
        every,
        "--out",
        out_arg,
        case,
    ];
    let child = spawn(&args, None);
    wait_for(&out.join("engine/checkpoint.bin"), Duration::from_secs(120));
    unsafe { libc::kill(child.id() as i32, libc::SIGKILL) };
    let (code, _, stderr) = finish(child, Duration::from_secs(60));
    assert_eq!(code, None, "the run ended before it was killed: {stderr}");
}

/// The 2D biaxial box (servo wall, cosine strain drive, Luding's law with sliding friction,
/// snapshots at chosen strains), shortened to 50 000 steps, killed outright (SIGKILL) once its
/// first checkpoint is on disk, and resumed from it.
#[test]
fn a_killed_biaxial_run_resumes_from_its_last_checkpoint_bitwise() {
    let dir = tempfile::tempdir().unwrap();
    let case = variant(
        dir.path(),
        "biaxial/2d-p100-mu0.1.toml",
        &[("duration = 1.0", "duration = 0.2")],
    );
    let reference = straight(&case, dir.path());
    let out = dir.path().join("killed");
    killed_after_a_checkpoint(&case, &out, "5000");
    assert!(!out.join("engine/summary.json").exists());
    assert_resumed_as(&case, &out, &reference);
    let snapshots = |d: &Path| {
        let mut names: Vec<_> = std::fs::read_dir(d.join("engine/snapshots"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        names
    };
    let names = snapshots(&reference.out);
    assert_eq!(snapshots(&out), names);
    for name in names {
        let file = |d: &Path| std::fs::read(d.join("engine/snapshots").join(&name)).unwrap();
        assert!(file(&out) == file(&reference.out), "{name:?} differs");
    }
}

/// Luding's adhesive elasto-plastic law with sliding, rolling and torsion (every contact keeps
/// δ_max and three springs), 1000 spheres settling for 1e5 steps: SIGINT writes a checkpoint
/// after the last step, the console says how to continue, and the continued run is the
/// uninterrupted one.
#[test]
fn a_sigint_luding_run_resumes_bitwise() {
    let dir = tempfile::tempdir().unwrap();
    let case = variant(
        dir.path(),
        "bench/luding-10k.toml",
        &[
            ("count = [20, 20, 25]", "count = [10, 10, 10]"),
            ("duration = 0.02", "duration = 0.1"),
        ],
    );
    let reference = straight(&case, dir.path());
    let out = dir.path().join("stopped");
    let after = Duration::from_millis(1500);
    let (code, stderr) = signal_engine_run(&case, &out, &[], libc::SIGINT, after);
    assert_eq!(code, Some(130), "the run ended before the signal: {stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    let marker: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("engine/summary.json")).unwrap()).unwrap();
    assert_eq!(marker["checkpoint_step"], marker["last_step"]);
    assert_resumed_as(&case, &out, &reference);
}

/// A checkpoint continues only its own case: after an edit to the case file, `--resume` says
/// so in one line (exit 2) and leaves the folder as it was; so do `--resume` with another code
/// and a folder with no checkpoint.
#[test]
fn a_checkpoint_of_another_case_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let case = variant(
        dir.path(),
        "bench/luding-10k.toml",
        &[("count = [20, 20, 25]", "count = [10, 10, 10]")],
    );
    let out = dir.path().join("killed");
    killed_after_a_checkpoint(&case, &out, "2000");
    let series = std::fs::read(out.join("engine/series.csv")).unwrap();
    let (code, stderr) = dembench(&[
        "run",
        &case,
        "--resume",
        out.to_str().unwrap(),
        "--codes",
        "engine,yade",
    ]);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("--codes engine"), "{stderr}");
    let text = std::fs::read_to_string(&case).unwrap();
    std::fs::write(&case, text.replace("mu_static = 0.5", "mu_static = 0.4")).unwrap();
    let (code, stderr) = dembench(&["run", &case, "--resume", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("the case changed"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(std::fs::read(out.join("engine/series.csv")).unwrap() == series);
    let (code, stderr) = dembench(&["run", &case, "--resume", dir.path().to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("checkpoint-every"), "{stderr}");
}
