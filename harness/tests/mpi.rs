//! External codes under MPI (issue 19): `--ranks 2` runs LIGGGHTS and LAMMPS under
//! `mpirun -np 2` with the same physics (a collision to the last bit, the 3D biaxial box within
//! its chaos tolerance), and a rank that crashes ends the run with a clear status and no
//! process left behind.
//!
//! A code (or mpirun) that is not installed fails the test in CI (`CI=true`) and is reported
//! loudly, with its install command, elsewhere.

mod common;

use common::{finish, gone, root, spawn};
use harness::backend::external_codes;
use harness::outcome::in_ci;
use std::path::Path;
use std::time::Duration;

/// Whether mpirun and the named codes are installed; a loud line, or a failure in CI, if not.
fn installed(names: &[&str]) -> bool {
    let mut missing = Vec::new();
    if !harness::backend::on_path("mpirun") {
        missing.push("mpirun; install it with: apt-get install -y openmpi-bin".to_string());
    }
    for c in external_codes()
        .into_iter()
        .filter(|c| names.contains(&c.name()))
    {
        if let Err(install) = c.installed() {
            missing.push(format!("{}; install it with: {install}", c.name()));
        }
    }
    for m in &missing {
        assert!(!in_ci(), "not installed: {m}");
        eprintln!("NOT INSTALLED: {m}: skipping the MPI checks");
    }
    missing.is_empty()
}

fn dembench(args: &[&str], path_env: Option<&str>) -> (Option<i32>, String, String) {
    finish(spawn(args, path_env), Duration::from_secs(900))
}

fn case(name: &str) -> String {
    root().join("cases").join(name).display().to_string()
}

/// A two-body collision on 2 ranks is the 1-rank run to the last bit, in LIGGGHTS and LAMMPS:
/// the two spheres' forces are summed in the same order wherever their ranks are.
#[test]
fn a_collision_on_two_ranks_is_the_serial_run_bit_for_bit() {
    if !installed(&["liggghts", "lammps"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let collision = case("collision/linear-e0.9.toml");
    let run = |ranks: &str| {
        let out = dir.path().join(format!("ranks-{ranks}"));
        let (code, stdout, stderr) = dembench(
            &[
                "run",
                "--codes",
                "liggghts,lammps",
                "--ranks",
                ranks,
                "--out",
                out.to_str().unwrap(),
                &collision,
            ],
            None,
        );
        assert_eq!(code, Some(0), "{stdout}{stderr}");
        out
    };
    let (one, two) = (run("1"), run("2"));
    for code in ["liggghts", "lammps"] {
        let read = |d: &Path, f: &str| std::fs::read(d.join(code).join(f)).unwrap();
        assert!(
            read(&one, "series.csv") == read(&two, "series.csv"),
            "{code}: the 2-rank series differs"
        );
        let summary: serde_json::Value =
            serde_json::from_slice(&read(&two, "summary.json")).unwrap();
        assert_eq!(summary["ranks"], 2, "{code}: {summary}");
        let log = String::from_utf8(read(&two, "log.txt")).unwrap();
        assert!(
            log.contains("2 by 1 by 1 MPI processor grid"),
            "{code}: {log}"
        );
    }
}

/// A case's `[run] ranks = 2` runs LIGGGHTS and LAMMPS on 2 ranks without `--ranks`, and
/// `--ranks 1` overrides it; `ranks = 0` is refused in one line that names the field.
#[test]
fn a_cases_own_ranks_are_used_unless_the_command_line_overrides_them() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(case("collision/linear-e0.9.toml")).unwrap();
    let write = |name: &str, ranks: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, format!("{text}\n[run]\nranks = {ranks}\n")).unwrap();
        path.display().to_string()
    };
    let zero = write("zero.toml", "0");
    let (code, stdout, stderr) = dembench(&["check", &zero], None);
    assert_eq!(code, Some(2), "{stdout}{stderr}");
    assert!(
        stderr.contains("zero.toml") && stderr.contains("run.ranks") && stderr.contains("nonzero"),
        "{stderr}"
    );
    if !installed(&["liggghts", "lammps"]) {
        return;
    }
    let two = write("two.toml", "2");
    let run = |extra: &[&str], out: &str| {
        let out = dir.path().join(out);
        let args = [
            &[
                "run",
                "--codes",
                "liggghts,lammps",
                "--out",
                out.to_str().unwrap(),
            ],
            extra,
            &[two.as_str()],
        ]
        .concat();
        let (code, stdout, stderr) = dembench(&args, None);
        assert_eq!(code, Some(0), "{stdout}{stderr}");
        out
    };
    let (own, overridden) = (run(&[], "own"), run(&["--ranks", "1"], "overridden"));
    for code in ["liggghts", "lammps"] {
        let ranks = |d: &Path| {
            let s: serde_json::Value =
                serde_json::from_slice(&std::fs::read(d.join(code).join("summary.json")).unwrap())
                    .unwrap();
            s["ranks"].clone()
        };
        assert_eq!(ranks(&own), 2, "{code}: the case's own ranks");
        assert!(
            ranks(&overridden).is_null(),
            "{code}: --ranks 1 overrides the case"
        );
    }
}

/// The 3D plane-strain biaxial box in LIGGGHTS on 2 ranks: every quantity within the case's
/// cross-code tolerances (twice the sample's own chaos, as on 1 rank).
#[test]
fn the_3d_biaxial_box_on_two_ranks_agrees_with_the_engine() {
    if !installed(&["liggghts"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let (code, stdout, stderr) = dembench(
        &[
            "run",
            "--codes",
            "liggghts",
            "--ranks",
            "2",
            "--out",
            out.to_str().unwrap(),
            &case("biaxial/3d-plane-strain.toml"),
        ],
        None,
    );
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    assert!(stdout.contains("[liggghts vs engine]"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("liggghts/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["ranks"], 2, "{summary}");
}

/// A fake `liggghts` run on 2 ranks by the real mpirun: `body` is each rank's script, in the
/// code's folder; rank 0 leaves its pid and its background child's in files there. Returns
/// the exit code, stdout, and whether every pid so recorded is gone.
fn fake_mpi_run(body: &str, extra: &[&str]) -> (Option<i32>, String, bool) {
    let dir = tempfile::tempdir().unwrap();
    let rank0 = "sleep 600 &\necho $! > grandchild.pid\necho $$ > rank0.pid\nexec sleep 600";
    let path = common::fake_liggghts(dir.path(), &format!("{body}\n{rank0}"), true);
    let out = dir.path().join("out");
    let collision = case("collision/linear-e0.9.toml");
    let mut args = vec![
        "run",
        "--codes",
        "engine,liggghts",
        "--ranks",
        "2",
        "--out",
        out.to_str().unwrap(),
        &collision,
    ];
    args.extend_from_slice(extra);
    let (code, stdout, stderr) = dembench(&args, Some(&path));
    let all_gone = ["grandchild.pid", "rank0.pid"].iter().all(|file| {
        let text = std::fs::read_to_string(out.join("liggghts").join(file))
            .unwrap_or_else(|e| panic!("{file}: {e}: {stdout}{stderr}"));
        gone(text.trim().parse().unwrap())
    });
    (code, stdout + &stderr, all_gone)
}

/// Rank 1 exits 3 while rank 0 hangs with a background child: mpirun aborts the job, the run
/// fails naming mpirun's exit status (exit 1), and neither rank 0 nor its child is left.
#[test]
fn a_crashed_rank_ends_the_run_and_every_rank() {
    if !installed(&[]) {
        return;
    }
    let crash = "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then sleep 1; exit 3; fi";
    let (code, output, all_gone) = fake_mpi_run(crash, &[]);
    assert_eq!(code, Some(1), "{output}");
    assert!(
        output.contains("failed: mpirun exited with exit status: 3"),
        "{output}"
    );
    assert!(all_gone, "a rank or its child outlived the run");
}

/// Both ranks hang: at `--timeout 2` the run says so, and no rank or child is left.
#[test]
fn hung_ranks_are_ended_at_the_time_limit() {
    if !installed(&[]) {
        return;
    }
    let (code, output, all_gone) = fake_mpi_run("", &["--timeout", "2"]);
    assert_eq!(code, Some(1), "{output}");
    assert!(output.contains("timed out after 2 s"), "{output}");
    assert!(all_gone, "a rank or its child outlived the run");
}
