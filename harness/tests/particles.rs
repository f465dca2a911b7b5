//! Per-particle frames across codes (`dembench run --particles N`, `dembench particles DIR`):
//! 512 elastic Hertz spheres in a box, in the engine, LIGGGHTS and LAMMPS. The codes start from
//! the same data file, so the first frame agrees exactly, and a quarter of the run later they
//! still agree to round-off; the distances then grow (the case is chaotic), as the table shows.

mod common;

use common::{finish, root, spawn};
use harness::backend::external_codes;
use harness::outcome::in_ci;
use harness::particles::{self, compare, read};
use std::time::Duration;

fn dembench(args: &[&str]) -> (Option<i32>, String, String) {
    finish(spawn(args, None), Duration::from_secs(600))
}

#[test]
fn the_codes_particles_agree_with_the_engine_frame_by_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let case = root().join("cases/stability/energy-drift-hertz.toml");
    let (code, _, stderr) = dembench(&["particles", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("no engine frames"), "{stderr}");
    let (code, _, stderr) = dembench(&[
        "run",
        case.to_str().unwrap(),
        "--particles",
        "4",
        "--checkpoint-every",
        "100",
    ]);
    assert_eq!(code, Some(2), "{stderr}");
    let mut codes = vec!["engine"];
    for c in external_codes()
        .into_iter()
        .filter(|c| matches!(c.name(), "liggghts" | "lammps"))
    {
        match c.installed() {
            Ok(_) => codes.push(c.name()),
            Err(install) => {
                assert!(!in_ci(), "not installed: {}: {install}", c.name());
                eprintln!("NOT INSTALLED: {}; install it with: {install}", c.name());
            }
        }
    }
    let list = codes.join(",");
    let (code, stdout, stderr) = dembench(&[
        "run",
        case.to_str().unwrap(),
        "--particles",
        "4",
        "--codes",
        &list,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    let engine = read(&out.join("engine").join(particles::FILE)).unwrap();
    // Steps 0, 5000, …, 20000 of 512 spheres.
    assert_eq!(engine.len(), 5 * 512);
    assert_eq!(engine.last().map(|r| (r.step, r.id)), Some((20_000, 512)));
    for name in &codes[1..] {
        let theirs = read(&out.join(name).join(particles::FILE)).unwrap();
        let errors = compare(&engine, &theirs);
        assert_eq!(errors.len(), 5, "{name}");
        assert!(
            errors.iter().all(|e| e.matched == 512),
            "{name}: {errors:?}"
        );
        assert_eq!(
            (errors[0].max_dx, errors[0].max_dv),
            (0.0, 0.0),
            "{name}: the first frame is the data file's"
        );
        // A quarter of the run in, still round-off: 1e-7 of a radius.
        assert!(errors[1].max_dx < 5e-11, "{name}: {:?}", errors[1]);
    }
    let (code, stdout, stderr) = dembench(&["particles", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    for name in &codes[1..] {
        assert_eq!(stdout.matches(&format!("\n{name} ")).count(), 5, "{stdout}");
    }
    let table = std::fs::read_to_string(out.join("particles-vs-engine.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 5 * (codes.len() - 1), "{table}");
    assert!(out.join("plots/particles-dx.svg").exists());
}
