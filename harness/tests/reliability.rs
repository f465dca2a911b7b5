//! Bounded and interruptible runs (issue 20): an external code's time limit ends its whole
//! process group, its output is capped, and SIGINT/SIGTERM stop `run` and `verify` with what
//! finished on disk and the shell's exit code.

mod common;

use common::{finish, gone, spawn, wait_for};

use assert_cmd::cargo::CommandCargoExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

fn fake_liggghts(dir: &Path, body: &str) -> String {
    common::fake_liggghts(dir, body, true)
}

/// A fake that starts a background grandchild (its pid in `grandchild.pid`) and hangs.
const HANGS: &str = "sleep 600 &\necho $! > grandchild.pid\nexec sleep 600";

fn grandchild(dir: &Path) -> i32 {
    let file = dir.join("grandchild.pid");
    wait_for(&file, Duration::from_secs(60));
    let start = Instant::now();
    loop {
        if let Ok(pid) = std::fs::read_to_string(&file).unwrap().trim().parse() {
            return pid;
        }
        assert!(start.elapsed() < Duration::from_secs(10));
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn case(name: &str) -> PathBuf {
    common::root().join("cases").join(name)
}

/// `dembench run` of `collision/linear-e0.9` in the engine and the fake LIGGGHTS of `path_env`.
fn spawn_collision_run(out: &Path, extra: &[&str], path_env: &str) -> Child {
    let (out, case) = (
        out.display().to_string(),
        case("collision/linear-e0.9.toml"),
    );
    let case = case.display().to_string();
    let mut args = vec!["run", "--codes", "engine,liggghts", "--out", &out, &case];
    args.extend_from_slice(extra);
    spawn(&args, Some(path_env))
}

/// `--timeout 2` ends a hanging code and the grandchild it started: the run says "timed out"
/// and exits 1, and no process is left behind.
#[test]
fn a_timed_out_code_is_ended_with_its_children() {
    let dir = tempfile::tempdir().unwrap();
    let path = fake_liggghts(dir.path(), HANGS);
    let out = dir.path().join("out");
    let child = spawn_collision_run(&out, &["--timeout", "2"], &path);
    let (code, stdout, _) = finish(child, Duration::from_secs(120));
    assert_eq!(code, Some(1), "{stdout}");
    assert!(stdout.contains("timed out after 2 s"), "{stdout}");
    let pid = grandchild(&out.join("liggghts"));
    assert!(gone(pid), "the grandchild {pid} outlived the timeout");
}

/// A code that prints 5 MB keeps the first DEMBENCH_OUTPUT_CAP bytes and a line that says so.
#[test]
fn a_chattering_code_s_output_is_capped() {
    let dir = tempfile::tempdir().unwrap();
    let path = fake_liggghts(dir.path(), "head -c 5000000 /dev/zero | tr '\\0' x\nexit 1");
    let out = dir.path().join("out");
    let output = Command::cargo_bin("dembench")
        .unwrap()
        .env("PATH", path)
        .env("DEMBENCH_OUTPUT_CAP", "100000")
        .args(["run", "--codes", "engine,liggghts", "--out"])
        .arg(&out)
        .arg(case("collision/linear-e0.9.toml"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let kept = std::fs::read_to_string(out.join("liggghts/stdout.txt")).unwrap();
    assert!(kept.len() < 100_200, "{} bytes kept", kept.len());
    assert!(
        kept.ends_with("[dembench: output cut at 100000 bytes; 4900000 more bytes were dropped]\n"),
        "{}",
        &kept[kept.len() - 120..]
    );
}

/// SIGTERM during an external run ends the code and its grandchild, and `dembench run` exits
/// 143 saying so; the engine's results, finished before, stay.
#[test]
fn sigterm_ends_an_external_run_and_its_process_group() {
    let dir = tempfile::tempdir().unwrap();
    let path = fake_liggghts(dir.path(), HANGS);
    let out = dir.path().join("out");
    let child = spawn_collision_run(&out, &[], &path);
    let pid = grandchild(&out.join("liggghts"));
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let (code, _, stderr) = finish(child, Duration::from_secs(30));
    assert_eq!(code, Some(143), "{stderr}");
    assert!(stderr.contains("interrupted by SIGTERM"), "{stderr}");
    assert!(gone(pid), "the grandchild {pid} outlived dembench");
    assert!(out.join("engine/summary.json").exists());
}

/// SIGINT during a long engine run stops it after the current step: the series on disk has its
/// header and rows, the summary says `incomplete` with the last step, and the exit is 130.
#[test]
fn sigint_stops_the_engine_with_its_series_and_an_incomplete_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = case("bench/settle-10k.toml");
    // Past the first flush of rows (once a second).
    let after = Duration::from_millis(2500);
    let (code, stderr) =
        common::signal_engine_run(case.to_str().unwrap(), &out, &[], libc::SIGINT, after);
    let series = out.join("engine/series.csv");
    assert_eq!(code, Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted by SIGINT after step"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&series).unwrap();
    assert!(
        text.starts_with("t,") && text.lines().count() >= 2,
        "{text}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("engine/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["incomplete"], true);
    assert_eq!(summary["signal"], "SIGINT");
    assert!(summary["last_step"].as_u64().unwrap() < summary["steps"].as_u64().unwrap());
}

/// An interrupted `verify` writes the verify.json of what ran, marked interrupted, and exits
/// 143; the cases after the signal do not start.
#[test]
fn an_interrupted_verify_writes_what_finished() {
    let dir = tempfile::tempdir().unwrap();
    let cases = dir.path().join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    std::fs::copy(case("collision/linear-e0.9.toml"), cases.join("a.toml")).unwrap();
    std::fs::copy(case("bench/settle-10k.toml"), cases.join("b.toml")).unwrap();
    std::fs::copy(case("collision/linear-e0.5.toml"), cases.join("c.toml")).unwrap();
    let out = dir.path().join("out");
    let child = spawn(
        &[
            "verify",
            "--codes",
            "engine",
            "--cases",
            cases.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        None,
    );
    wait_for(
        &out.join("bench/settle-10k/engine/series.csv"),
        Duration::from_secs(120),
    );
    std::thread::sleep(Duration::from_millis(500));
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let (code, _, stderr) = finish(child, Duration::from_secs(60));
    assert_eq!(code, Some(143), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verify.json")).unwrap()).unwrap();
    let names: Vec<&str> = report["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["collision/linear-e0.9", "bench/settle-10k"]);
    assert_eq!(report["cases"][0]["status"], "pass");
    let why = report["interrupted"].as_str().unwrap();
    assert!(why.starts_with("SIGTERM after 2 of 3 cases"), "{why}");
}

/// A code whose run panics (a bug in the harness) fails that case; the others' runs and the
/// verdicts still come, instead of verify waiting for the dead worker's status for ever.
#[test]
fn a_panic_in_a_code_s_run_fails_that_code_and_verify_goes_on() {
    use harness::backend::{Code, RunStatus};
    use harness::case::{Case, CaseKind};
    struct Panics;
    impl Code for Panics {
        fn name(&self) -> &'static str {
            "lammps"
        }
        fn installed(&self) -> Result<(), String> {
            Ok(())
        }
        fn version(&self) -> Option<String> {
            None
        }
        fn runs_kind(&self, _kind: CaseKind) -> Result<(), &'static str> {
            Ok(())
        }
        fn supports(&self, _: &Case, _: &harness::case::build::BuiltCase) -> Result<(), String> {
            Ok(())
        }
        fn run(&self, _: &Case, _: &harness::case::build::BuiltCase, _: &Path) -> RunStatus {
            panic!("index out of bounds, on purpose");
        }
    }
    let out = tempfile::tempdir().unwrap();
    let paths = [
        case("collision/linear-e0.5.toml"),
        case("collision/linear-e0.9.toml"),
    ];
    let (tx, rx) = std::sync::mpsc::channel();
    let dir = out.path().to_path_buf();
    std::thread::spawn(move || {
        let v = harness::verify::verify_paths(&paths, &dir, &[&Panics], |_| {});
        tx.send(v).unwrap();
    });
    let verdicts = rx
        .recv_timeout(Duration::from_secs(60))
        .expect("verify came back");
    assert_eq!(verdicts.len(), 2);
    for v in &verdicts {
        let text = format!("{v:?}");
        assert!(
            text.contains("the harness panicked running lammps"),
            "{text}"
        );
        assert!(text.contains("on purpose"), "{text}");
    }
}
