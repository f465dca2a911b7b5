//! Helpers shared by the integration tests.

#![allow(dead_code)]

use assert_cmd::cargo::CommandCargoExt;
use harness::backend::{engine, RunStatus};
use harness::case::{self, build, Case};
use harness::outcome::Summary;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Loads a shipped case by its path under `cases/`.
pub fn shipped(name: &str) -> Case {
    case::load(&root().join("cases").join(format!("{name}.toml"))).expect("shipped case loads")
}

/// Runs a case in the engine into a temporary directory and returns its summary.
pub fn run(case: &Case) -> Summary {
    let built = build::build(case).expect("case builds");
    let dir = tempfile::tempdir().unwrap();
    match engine::run(case, &built, dir.path()).expect("engine runs") {
        RunStatus::Finished(s) => *s,
        RunStatus::Failed { message, .. } => panic!("{}: {message}", case.name()),
        other => panic!("{}: {}", case.name(), other.status().word()),
    }
}

/// The same case with another time step (and the duration kept).
pub fn with_dt(case: &Case, dt: f64) -> Case {
    let mut c = case.clone();
    c.file.time.dt = dt;
    c
}

/// Least-squares slope of log(err) against log(dt).
pub fn order(dts: &[f64], errors: &[f64]) -> f64 {
    let xs: Vec<f64> = dts.iter().map(|d| d.ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// A PATH whose first entry holds a fake `liggghts`: a shell script running `body`, answering
/// the version probe (`-h`) first when `answers_probe`.
pub fn fake_liggghts(dir: &Path, body: &str, answers_probe: bool) -> String {
    use std::os::unix::fs::PermissionsExt;
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let fake = bin.join("liggghts");
    let probe = if answers_probe {
        "case \"$*\" in *-h*) echo 'LIGGGHTS (fake)'; exit 0;; esac\n"
    } else {
        ""
    };
    std::fs::write(&fake, format!("#!/bin/sh\n{probe}{body}\n")).unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    )
}

/// Waits until a file exists, failing past `limit`.
pub fn wait_for(path: &Path, limit: Duration) {
    let start = Instant::now();
    while !path.exists() {
        assert!(start.elapsed() < limit, "{} never appeared", path.display());
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Starts `dembench` with `args` (and `PATH` set to `path_env`), its output piped.
pub fn spawn(args: &[&str], path_env: Option<&str>) -> Child {
    let mut c = Command::cargo_bin("dembench").unwrap();
    c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    if let Some(p) = path_env {
        c.env("PATH", p);
    }
    c.spawn().unwrap()
}

/// Waits for a child with a limit; returns its exit code, stdout and stderr.
pub fn finish(child: Child, limit: Duration) -> (Option<i32>, String, String) {
    let pid = child.id() as i32;
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(limit) {
        Ok(Ok(out)) => (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        ),
        _ => {
            unsafe { libc::kill(pid, libc::SIGKILL) };
            panic!("dembench did not finish within {limit:?}");
        }
    }
}

/// `dembench run --codes engine` of `case` into `out` (with `extra` arguments), sent `signal`
/// once `engine/series.csv` is on disk and `after` has passed; its exit code and stderr.
pub fn signal_engine_run(
    case: &str,
    out: &Path,
    extra: &[&str],
    signal: i32,
    after: Duration,
) -> (Option<i32>, String) {
    let out_arg = out.to_str().unwrap();
    let mut args = vec!["run", "--codes", "engine", "--out", out_arg, case];
    args.extend_from_slice(extra);
    let child = spawn(&args, None);
    wait_for(&out.join("engine/series.csv"), Duration::from_secs(60));
    std::thread::sleep(after);
    unsafe { libc::kill(child.id() as i32, signal) };
    let (code, _, stderr) = finish(child, Duration::from_secs(60));
    (code, stderr)
}

/// Whether a process is gone (or a zombie waiting to be reaped).
pub fn gone(pid: i32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat
            .rsplit_once(')')
            .is_some_and(|(_, rest)| rest.trim_start().starts_with('Z')),
    }
}

/// `dembench check PATH`: its exit code and stderr, which never holds a panic.
pub fn check(path: &Path) -> (Option<i32>, String) {
    let out = Command::cargo_bin("dembench")
        .unwrap()
        .arg("check")
        .arg(path)
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code(), stderr)
}

/// A case's text as `<folder>/case.toml` in a copy of the cases' layout, its packing
/// `packings/<packing>` beside it; the temporary directory (kept alive) and the case's path.
pub fn layout(case: &str, folder: &str, packing: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let (cases, packings) = (dir.path().join(folder), dir.path().join("packings"));
    std::fs::create_dir_all(&cases).unwrap();
    std::fs::create_dir_all(&packings).unwrap();
    std::fs::copy(
        root().join("cases/packings").join(packing),
        packings.join(packing),
    )
    .unwrap();
    let path = cases.join("case.toml");
    std::fs::write(&path, case).unwrap();
    (dir, path)
}

/// `dembench check` refuses the case at `path` (exit 2) in one line that names the case file,
/// the field and says `says` (warnings aside).
pub fn refused_at(path: &Path, field: &str, says: &str) {
    let (code, e) = check(path);
    assert_eq!(code, Some(2), "{e}");
    let lines: Vec<&str> = e
        .trim_end()
        .lines()
        .filter(|l| !l.starts_with("warning:"))
        .collect();
    assert_eq!(lines.len(), 1, "one line: {e}");
    assert!(lines[0].contains("case.toml"), "names the case file: {e}");
    assert!(
        lines[0].contains(&format!("field `{field}`")),
        "{field}: {e}"
    );
    assert!(lines[0].contains(says), "{says}: {e}");
}
