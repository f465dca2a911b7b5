//! The plots of cooling cases: every code's temperature against Haff's law.
//!
//! - √(T₀/T) − 1 against t, on which Haff's law is the straight line t/τ: a gas that stays
//!   homogeneous follows it, one that clusters bends below it;
//! - T/T₀ against t on log–log axes, where the law turns to t⁻² once t ≫ τ;
//! - T_rot/T against t, where the gas spins (friction couples rotation in).
//!
//! The reference τ is the case's Haff check; each code is drawn in its fixed colour, the law in
//! grey.

use super::plot::{code_curves, log_plot, thin, Curve, Extract, Figure, Plot};
use crate::outcome::CaseVerdict as Case;
use crate::series::Series;
use std::path::Path;

/// The name (and legend) of the law's curve.
pub const HAFF: &str = "Haff's law";

/// (t, T/T₀) of a series, and T₀.
fn scaled(s: &Series) -> Option<(Vec<f64>, Vec<f64>)> {
    let (t, temp) = (s.column("t")?, s.column("temperature")?);
    let t0 = *temp.first().filter(|v| **v > 0.0)?;
    Some((t, temp.iter().map(|v| v / t0).collect()))
}

/// The linear-axes plots of a cooling case.
pub(super) fn plots(case: &Case, series: &[(String, Series)], plots: &mut Vec<Plot>) {
    let tau = reference_tau(case);
    let per_code = |f: &Extract| code_curves(series, f, true);
    let mut linear = per_code(&|s| {
        let (t, r) = scaled(s)?;
        Some(
            t.iter()
                .zip(&r)
                .map(|(t, r)| (*t, (1.0 / r).sqrt() - 1.0))
                .collect(),
        )
    });
    if let (Some(tau), Some(end)) = (tau, last_time(series)) {
        linear.push(Curve {
            code: HAFF.into(),
            points: vec![(0.0, 0.0), (end, end / tau)],
        });
    }
    plots.push((
        "haff".into(),
        "√(T₀/T) − 1 against time: Haff's law is the straight line t/τ".into(),
        "t [s]",
        "√(T₀/T) − 1",
        linear,
    ));
    let ratio = per_code(&|s| {
        let (t, a, b) = (
            s.column("t")?,
            s.column("rotational_temperature")?,
            s.column("temperature")?,
        );
        Some(thin((0..t.len()).map(|k| (t[k], a[k] / b[k])).collect()))
    });
    // Smooth spheres spin only by round-off (1e-29 in YADE): no plot then.
    if ratio.iter().any(|c| c.points.iter().any(|p| p.1 > 1e-9)) {
        plots.push((
            "rotational".into(),
            "Rotational over translational temperature".into(),
            "t [s]",
            "T_rot/T",
            ratio,
        ));
    }
}

/// The log–log plot of T/T₀, every code and the law.
pub(super) fn log_figure(
    case: &Case,
    series: &[(String, Series)],
    plots_dir: &Path,
    stem: &str,
) -> Result<Option<Figure>, String> {
    let mut curves = code_curves(
        series,
        &|s| {
            let (t, r) = scaled(s)?;
            Some(t.into_iter().zip(r).filter(|(t, _)| *t > 0.0).collect())
        },
        true,
    );
    if curves.is_empty() {
        return Ok(None);
    }
    if let (Some(tau), Some(end)) = (reference_tau(case), last_time(series)) {
        let first = series
            .iter()
            .filter_map(|(_, s)| s.column("t")?.into_iter().find(|t| *t > 0.0))
            .fold(f64::INFINITY, f64::min);
        let points = (0..=60)
            .map(|k| {
                let t = first * (end / first).powf(k as f64 / 60.0);
                (t, 1.0 / (1.0 + t / tau).powi(2))
            })
            .collect();
        curves.push(Curve {
            code: HAFF.into(),
            points,
        });
    }
    let title = "Temperature against time (log–log): Haff's law turns to t⁻² for t ≫ τ";
    let file = format!("{stem}-haff-log.svg");
    log_plot(
        &plots_dir.join(&file),
        &format!("{}: {title}", case.name),
        "t [s]",
        "T/T₀",
        &curves,
    )?;
    Ok(Some(Figure {
        file: format!("plots/{file}"),
        caption: title.into(),
    }))
}

/// Haff's τ of the case's check, if it has one.
fn reference_tau(case: &Case) -> Option<f64> {
    case.checks
        .iter()
        .find(|c| c.quantity == "cooling_time")
        .map(|c| c.reference)
        .filter(|t| *t > 0.0)
}

/// The latest time any series reaches.
fn last_time(series: &[(String, Series)]) -> Option<f64> {
    series
        .iter()
        .filter_map(|(_, s)| s.column("t")?.last().copied())
        .reduce(f64::max)
}
