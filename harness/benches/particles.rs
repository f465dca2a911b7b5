//! The per-particle comparison of two codes' frames, 1e5 particles in 4 frames (4e5 rows, about
//! 60 MB of CSV per code): the csv path (`particles::read` and the merge) against the polars
//! path (`columnar::compare_frames`, with `--features polars`), side by side in one run.
//!
//! `cargo bench -p dembench --bench particles [--features polars]`

use criterion::{criterion_group, criterion_main, Criterion};
use harness::particles::{self, HEADER};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const PARTICLES: u64 = 100_000;
const FRAMES: u64 = 4;

/// A table of frames, each value moved by `shift` × a deterministic pseudo-random number.
fn table(path: &Path, shift: f64) {
    let mut text = format!("{HEADER}\n");
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for step in 0..FRAMES {
        for id in 1..=PARTICLES {
            let base = id as f64 * 1e-3;
            let v: Vec<f64> = (0..6).map(|k| base + k as f64 + shift * next()).collect();
            let _ = writeln!(
                text,
                "{},{:?},{id},{:?},{:?},{:?},{:?},{:?},{:?}",
                step * 1000,
                step as f64 * 1e-3,
                v[0],
                v[1],
                v[2],
                v[3],
                v[4],
                v[5]
            );
        }
    }
    std::fs::write(path, text).unwrap();
}

fn tables(dir: &Path) -> (PathBuf, PathBuf) {
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    table(&a, 0.0);
    table(&b, 1e-9);
    (a, b)
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = tables(dir.path());
    let mut g = c.benchmark_group("particles-1e5x4");
    g.sample_size(10);
    g.bench_function("csv", |bench| {
        bench.iter(|| {
            particles::compare(&particles::read(&a).unwrap(), &particles::read(&b).unwrap())
        })
    });
    #[cfg(feature = "polars")]
    g.bench_function("polars", |bench| {
        bench.iter(|| harness::columnar::compare_frames(&a, &b).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
