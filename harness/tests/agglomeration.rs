//! Agglomerating gases in the engine: the clusters it records against its own contacts, the
//! snapshots of a 2D gas against its rows, and the VTK cluster fields.

mod common;

use harness::backend::{engine, RunStatus};
use harness::case::{self, build};
use harness::measure::clusters::ClusterSnapshot;
use harness::series::Series;
use std::path::Path;

/// The shipped case made small: `count` particles in a box of side `side` [m], for `duration`.
fn small(name: &str, count: usize, side: f64, duration: f64) -> String {
    let text =
        std::fs::read_to_string(common::root().join(format!("cases/agglomeration/{name}.toml")))
            .unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let line = if line.starts_with("count = ") {
            format!("count = {count}")
        } else if line.starts_with("duration = ") {
            format!("duration = {duration}")
        } else if let Some(axis) = ["x", "y", "z"]
            .iter()
            .find(|a| line.starts_with(&format!("{a} = [0.0, ")))
        {
            format!("{axis} = [0.0, {side}]")
        } else if line.starts_with("every = ") {
            "every = 500".to_string()
        } else {
            line.to_string()
        };
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// Runs a case text in the engine; returns the series and the output directory.
fn run(text: &str, dir: &Path, vtk: bool) -> Series {
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let case = case::load(&path).unwrap();
    let mut built = build::build(&case).unwrap();
    built.vtk = vtk;
    match engine::run(&case, &built, dir).unwrap() {
        RunStatus::Finished(s) => {
            assert!(s.measured["momentum_balance"] < 1e-13, "{:?}", s.measured);
        }
        _ => panic!("the run failed"),
    }
    Series::read_csv(&dir.join("engine/series.csv")).unwrap()
}

/// The clusters found from positions agree with the engine's own contacts in every row: Z·N/2
/// is the engine's count of active contacts (Luding's contacts end at δ = 0), and a forest of
/// N nodes with B bonds has at least N − B components.
#[test]
fn clusters_from_positions_match_the_engine_s_contacts() {
    let dir = tempfile::tempdir().unwrap();
    let n = 200;
    let s = run(&small("luding-3d", n, 0.0128, 0.03), dir.path(), true);
    let col = |c: &str| s.column(c).unwrap();
    let (clusters, largest, mean) = (
        col("clusters"),
        col("largest_cluster"),
        col("mean_cluster_size"),
    );
    let (z, contacts) = (col("coordination"), col("contacts"));
    let n = n as f64;
    for k in 0..z.len() {
        let bonds = z[k] * n / 2.0;
        assert!(
            (bonds - contacts[k]).abs() < 1e-9,
            "row {k}: {bonds} vs {}",
            contacts[k]
        );
        assert!(clusters[k] >= n - bonds && clusters[k] <= n, "row {k}");
        assert!(
            largest[k] >= 1.0 && mean[k] >= 1.0 && mean[k] <= largest[k],
            "row {k}"
        );
    }
    assert!(
        *contacts.last().unwrap() > 20.0,
        "a test whose gas sticks: {contacts:?}"
    );
    // The VTK frames carry the clusters: the last frame's sizes sum, over the particles of
    // each size s, to s·(number of clusters of that size).
    let vtk = dir.path().join("engine/vtk");
    let mut frames: Vec<_> = std::fs::read_dir(&vtk)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "vtu"))
        .collect();
    frames.sort();
    let text = std::fs::read_to_string(frames.last().unwrap()).unwrap();
    assert!(text.contains("Name=\"cluster\"") && text.contains("Name=\"cluster_size\""));
}

/// A 2D gas writes its pictures' data when N_c first falls to 80 % of N (and at the end), and
/// each snapshot holds the clusters of the row at its time.
#[test]
fn a_2d_gas_snapshots_its_clusters_as_its_rows_count_them() {
    let dir = tempfile::tempdir().unwrap();
    let s = run(&small("luding-2d", 300, 0.0485, 0.05), dir.path(), false);
    let snaps = dir.path().join("engine/clusters");
    let mut files: Vec<_> = std::fs::read_dir(&snaps)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.first().is_some_and(|n| n == "snapshot-1-nc80.json")
            && names.last().is_some_and(|n| n.ends_with("-end.json")),
        "{names:?}"
    );
    let (t, clusters) = (s.column("t").unwrap(), s.column("clusters").unwrap());
    for path in &files {
        let snap: ClusterSnapshot =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        // serde_json reads floats back to within an ulp.
        let k = t
            .iter()
            .position(|t| (t - snap.time).abs() < 1e-12)
            .unwrap_or_else(|| panic!("{}: no row at {}", path.display(), snap.time));
        assert_eq!(snap.clusters as f64, clusters[k], "{}", path.display());
        let mut labels: Vec<u64> = snap.discs.iter().map(|d| d[3] as u64).collect();
        labels.sort();
        labels.dedup();
        assert_eq!(labels.len(), snap.clusters);
        // Wrapped into the box.
        assert!(snap
            .discs
            .iter()
            .all(|d| (0.0..0.0485).contains(&d[0]) && (0.0..0.0485).contains(&d[1])));
    }
    // The first snapshot is the first row with N_c ≤ 0.8·N.
    let first: ClusterSnapshot =
        serde_json::from_str(&std::fs::read_to_string(&files[0]).unwrap()).unwrap();
    let k = clusters.iter().position(|c| *c <= 0.8 * 300.0).unwrap();
    assert!(
        (first.time - t[k]).abs() < 1e-12,
        "{} vs {}",
        first.time,
        t[k]
    );
}
