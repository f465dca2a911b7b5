//! Columnar data with polars (the `polars` cargo feature, off by default): the per-particle
//! comparison as a lazy query, and Parquet copies of the CSV tables for analysis in Python.
//!
//! - [`compare_frames`] is [`crate::particles::compare`] over two `particles.csv` files:
//!   polars' multi-threaded CSV reader, an inner join on (step, id), and per step the count, the
//!   largest and the mean of |Δx|² and |Δv|² (the largest and RMS distances are their square
//!   roots). `dembench particles DIR --with polars` uses it; `tests/polars.rs` checks that it
//!   gives the csv path's figures, and `benches/particles.rs` times the two side by side.
//! - [`to_parquet`] writes `NAME.parquet` beside a `NAME.csv` (`dembench export DIR --format
//!   parquet`: every series and particle table of a run), read back with `pandas.read_parquet`
//!   or `polars.read_parquet`.

use crate::particles::FrameError;
use polars::prelude::*;
use std::path::{Path, PathBuf};

fn scan(path: &Path) -> Result<LazyFrame, String> {
    let p = PlRefPath::try_from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    LazyCsvReader::new(p)
        .with_has_header(true)
        .finish()
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn squared_distance(prefix: &str) -> Expr {
    let axes = ["x", "y", "z"].map(|a| {
        let name = if prefix.is_empty() {
            a.to_string()
        } else {
            format!("{prefix}{a}")
        };
        let d = col(name.as_str()) - col(format!("{name}_right").as_str());
        d.clone() * d
    });
    let [a, b, c] = axes;
    a + b + c
}

/// How far the frames of `other` are from those of `reference`, frame by frame.
pub fn compare_frames(reference: &Path, other: &Path) -> Result<Vec<FrameError>, String> {
    let keys = [col("step"), col("id")];
    let joined = scan(reference)?.join(
        scan(other)?,
        keys.clone(),
        keys,
        JoinArgs::new(JoinType::Inner),
    );
    let df = joined
        .with_columns([
            squared_distance("").alias("dx2"),
            squared_distance("v").alias("dv2"),
        ])
        .group_by([col("step")])
        .agg([
            col("t").first(),
            len().alias("matched"),
            col("dx2").max().alias("max_dx2"),
            col("dx2").mean().alias("mean_dx2"),
            col("dv2").max().alias("max_dv2"),
            col("dv2").mean().alias("mean_dv2"),
        ])
        .sort(["step"], Default::default())
        .select(
            [
                "step", "t", "matched", "max_dx2", "mean_dx2", "max_dv2", "mean_dv2",
            ]
            .map(|c| col(c).cast(DataType::Float64)),
        )
        .collect()
        .map_err(|e| format!("{} against {}: {e}", other.display(), reference.display()))?;
    let column = |name: &str| -> Result<Vec<f64>, String> {
        let c = df.column(name).map_err(|e| e.to_string())?;
        Ok(c.f64()
            .map_err(|e| e.to_string())?
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect())
    };
    let (step, t, n) = (column("step")?, column("t")?, column("matched")?);
    let (mx, ax, mv, av) = (
        column("max_dx2")?,
        column("mean_dx2")?,
        column("max_dv2")?,
        column("mean_dv2")?,
    );
    Ok((0..step.len())
        .map(|k| FrameError {
            step: step[k] as u64,
            t: t[k],
            matched: n[k] as usize,
            max_dx: mx[k].sqrt(),
            rms_dx: ax[k].sqrt(),
            max_dv: mv[k].sqrt(),
            rms_dv: av[k].sqrt(),
        })
        .collect())
}

/// Writes `NAME.parquet` beside `NAME.csv`, every column as the CSV reader types it.
pub fn to_parquet(csv: &Path) -> Result<PathBuf, String> {
    let mut df = scan(csv)?
        .collect()
        .map_err(|e| format!("{}: {e}", csv.display()))?;
    let out = csv.with_extension("parquet");
    let file = std::fs::File::create(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    ParquetWriter::new(file)
        .finish(&mut df)
        .map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

/// Reads a Parquet file back (for the tests and for users' checks).
pub fn read_parquet(path: &Path) -> Result<DataFrame, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    ParquetReader::new(file)
        .finish()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Every `*.csv` under `dir`, recursively, in name order.
pub fn csv_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).map_err(|e| format!("{}: {e}", d.display()))? {
            let path = entry.map_err(|e| e.to_string())?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "csv") {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}
