//! Verification reports: `index.html` with plots beside it and `summary.md`, from a verify
//! run's directory (its `verify.json` and each case's `series.csv`).
//!
//! - [`input`]: what a report reads back from a run directory.
//! - [`plot`]: the SVG plots (plotters' SVG backend: text is drawn by the browser, so no font
//!   library is needed on the machine that writes the report).
//! - [`staged`]: the plots of staged cases and the overlays across a family of them.
//! - [`cooling`], [`clusters`]: the plots of cooling and agglomerating gases (Haff's law, cluster
//!   growth, 2D pictures coloured by cluster).
//! - [`packing`]: pictures of 2D packings (discs by rotation or kinetic energy, force chains).
//! - [`page`]: the one HTML writer every page uses (verify, sweeps, bench).
//! - [`html`], [`markdown`]: the two documents of a verify run; [`text`] the terminal table.
//!
//! Every code keeps one colour throughout ([`plot::code_colour`]).

pub mod clusters;
pub mod colour;
pub mod cooling;
pub mod cyclic;
pub mod html;
pub mod input;
pub mod junit;
pub mod markdown;
pub mod packing;
pub mod page;
pub mod pile;
pub mod plot;
pub mod semilog;
pub mod silo;
pub mod staged;
pub mod text;

use std::path::{Path, PathBuf};

/// Writes `index.html`, `plots/*.svg` and `summary.md` into a verify run's directory, and
/// points `latest` beside it at it when the directory sits in a `reports/` folder.
pub fn write(run_dir: &Path) -> Result<PathBuf, String> {
    let run = input::read(run_dir)?;
    let plots_dir = run_dir.join("plots");
    std::fs::create_dir_all(&plots_dir).map_err(|e| format!("{}: {e}", plots_dir.display()))?;
    let mut figures = Vec::new();
    for case in &run.verify.cases {
        let baseline = run.baseline.as_ref().map(|b| b.baseline_dir.as_path());
        figures.push(plot::case_figures(case, &plots_dir, baseline)?);
    }
    figures.extend(staged::family_figures(&run.verify.cases, &plots_dir)?);
    figures.extend(silo::sweep_figures(&run.verify.cases, &plots_dir)?);
    figures.extend(pile::friction_figures(&run.verify.cases, &plots_dir)?);
    let index = run_dir.join("index.html");
    std::fs::write(&index, html::page(&run, &figures))
        .map_err(|e| format!("{}: {e}", index.display()))?;
    let md = run_dir.join("summary.md");
    std::fs::write(&md, markdown::summary(&run)).map_err(|e| format!("{}: {e}", md.display()))?;
    link_latest(run_dir);
    Ok(index)
}

/// `reports/latest` → the newest report, when the run directory is inside `reports/`.
fn link_latest(run_dir: &Path) {
    let Some(parent) = run_dir.parent() else {
        return;
    };
    if parent.file_name().is_none_or(|n| n != "reports") {
        return;
    }
    let Some(name) = run_dir.file_name() else {
        return;
    };
    let latest = parent.join("latest");
    let _ = std::fs::remove_file(&latest);
    #[cfg(unix)]
    let _ = std::os::unix::fs::symlink(name, &latest);
}
