//! The `polars` feature (issue 18): the polars path of the per-particle comparison gives the
//! csv path's figures, through the library and through `dembench particles --with polars`, and
//! `dembench export DIR --format parquet` writes Parquet tables that read back to the CSV's
//! values. Built and run by `.ci/run` with `--features polars`.
#![cfg(feature = "polars")]

mod common;

use common::{finish, root, spawn};
use harness::particles::{self, FrameError, HEADER};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

fn dembench(args: &[&str]) -> (Option<i32>, String, String) {
    finish(spawn(args, None), Duration::from_secs(600))
}

/// 300 particles in 3 frames; `other` moves each particle of frame k by k·id·1e-9 m along x
/// and drops particle 7 from the last frame.
fn write_tables(dir: &Path) {
    for (code, moved) in [("engine", false), ("lammps", true)] {
        let d = dir.join(code);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("summary.json"), "{}").unwrap();
        let mut text = format!("{HEADER}\n");
        for k in 0..3u64 {
            for id in 1..=300u64 {
                if moved && k == 2 && id == 7 {
                    continue;
                }
                let dx = if moved { (k * id) as f64 * 1e-9 } else { 0.0 };
                let x = id as f64 * 1e-3 + dx;
                let _ = writeln!(
                    text,
                    "{},{:?},{id},{x:?},0.5,-0.25,{:?},0.0,1.0",
                    k * 10,
                    k as f64 * 1e-4,
                    dx * 1e3
                );
            }
        }
        std::fs::write(d.join(particles::FILE), text).unwrap();
    }
}

fn close(a: &FrameError, b: &FrameError) -> bool {
    let near = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
    a.step == b.step
        && a.matched == b.matched
        && near(a.t, b.t)
        && near(a.max_dx, b.max_dx)
        && near(a.rms_dx, b.rms_dx)
        && near(a.max_dv, b.max_dv)
        && near(a.rms_dv, b.rms_dv)
}

#[test]
fn the_polars_path_gives_the_csv_paths_figures() {
    let dir = tempfile::tempdir().unwrap();
    write_tables(dir.path());
    let (e, l) = (
        dir.path().join("engine").join(particles::FILE),
        dir.path().join("lammps").join(particles::FILE),
    );
    let by_csv = particles::compare(&particles::read(&e).unwrap(), &particles::read(&l).unwrap());
    let by_polars = harness::columnar::compare_frames(&e, &l).unwrap();
    assert_eq!(by_csv.len(), 3);
    assert_eq!(by_csv[2].matched, 299);
    // Frame 2: the largest shift is 2·300·1e-9 m, to the round-off of a position near 0.3 m.
    assert!((by_csv[2].max_dx - 6e-7).abs() < 1e-15, "{:?}", by_csv[2]);
    for (a, b) in by_csv.iter().zip(&by_polars) {
        assert!(close(a, b), "csv {a:?}\npolars {b:?}");
    }
    let run = |with: &str| {
        let (code, stdout, stderr) =
            dembench(&["particles", dir.path().to_str().unwrap(), "--with", with]);
        assert_eq!(code, Some(0), "{stdout}{stderr}");
        std::fs::read_to_string(dir.path().join("particles-vs-engine.csv")).unwrap()
    };
    let (csv, polars) = (run("csv"), run("polars"));
    assert_eq!(csv.lines().count(), 4, "{csv}");
    // The same rows to the last digit but the RMS's (a mean summed in another order).
    for (a, b) in csv.lines().zip(polars.lines()) {
        let (a, b): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        assert_eq!((&a[..5], a[6]), (&b[..5], b[6]), "{csv}\n{polars}");
    }
}

#[test]
fn an_exported_series_reads_back_to_the_csv_values() {
    let dir = tempfile::tempdir().unwrap();
    let case = root().join("cases/collision/linear-e0.9.toml");
    let out = dir.path().join("run");
    let (code, stdout, stderr) = dembench(&[
        "run",
        case.to_str().unwrap(),
        "--codes",
        "engine",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    let (code, stdout, stderr) = dembench(&["export", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    assert!(stdout.contains("series.parquet"), "{stdout}");
    let series = harness::series::Series::read_csv(&out.join("engine/series.csv")).unwrap();
    let df = harness::columnar::read_parquet(&out.join("engine/series.parquet")).unwrap();
    assert_eq!(df.height(), series.rows.len());
    for name in &series.columns {
        let parquet: Vec<f64> = df
            .column(name)
            .unwrap()
            .cast(&polars::prelude::DataType::Float64)
            .unwrap()
            .f64()
            .unwrap()
            .into_no_null_iter()
            .collect();
        assert_eq!(parquet, series.column(name).unwrap(), "{name}");
    }
}
