//! A pile pushed into a bed: its resistance against depth, the same for every code.
//!
//! The series holds the force of the particles on the pile along z (upward, the bed's
//! resistance) against time; the tip's depth below the bed's surface is z(t) = v·t − start
//! ([`crate::case::pile::depth`]). In a frictional bed pushed slowly the resistance rises about
//! linearly with depth after a transient of a fraction of the pile's radius (applications.md
//! §4.1: Kang et al. 2018; Brzinski, Mayor & Durian 2013; Liang, Liu & Ji 2021). A pile a few
//! particles wide feels single force chains: its force jumps by tens of per cent within a
//! particle's travel. The force is therefore averaged over depth bins one mean particle
//! diameter d wide, from `fit_from` to the deepest row (a last bin shorter than d/2 is left
//! out), and the straight line F = F₀ + K·z is fitted by least squares to the bins' mean
//! forces at their rows' mean depths.
//!
//! Quantities:
//! - `resistance_slope` K [N/m];
//! - `resistance_intercept` F₀ [N];
//! - `kappa`: K/(ρ_b·g·A), the slope over the hydrostatic weight gradient of the pile's
//!   projected area A, with ρ_b = φ·ρ_p the bed's bulk density (the geotechnical bearing
//!   factor N_q of q = N_q·ρ_b·g·z, were all the force on the tip);
//! - `force_linearity`: 1 − R² of that fit (0 for a straight line);
//! - `slope_ratio`: the slope of the deeper half of the bins over the shallower half's (1 for
//!   a straight line, above 1 for a rise that steepens);
//! - `final_force` [N]: the fitted line at the deepest row.
//!
//! Codes are compared on the work done on the bed, W(z) = ∫ F dz ([`with_work`]): the
//! integral keeps the force's level and trend and averages its chains out.

use crate::series::Series;
use std::collections::BTreeMap;

/// Columns every code's pile series has.
pub const COLUMNS: [&str; 3] = ["t", "force", "kinetic_energy"];

/// What the measure needs of the case.
#[derive(Clone, Copy, Debug)]
pub struct Setup {
    pub speed: f64,
    pub start: f64,
    pub fit_from: f64,
    /// ρ_b·g·A [N/m].
    pub weight_gradient: f64,
    /// The bins' width, the mean particle diameter [m].
    pub bin: f64,
}

impl Setup {
    /// The setup of a pile case's scene: ρ_b = φ_core·ρ_p from its particles.
    pub fn of(case: &crate::case::Case, scene: &engine::simulation::Scene) -> Result<Self, String> {
        let spec = case.file.pile.as_ref().ok_or("a pile case needs [pile]")?;
        let p = &scene.particles;
        let rows = crate::case::pile::rows(p);
        let (phi, _) = crate::prepare_silo::core_fraction(&rows, spec.width);
        let volume: f64 = p
            .radius
            .iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
            .sum();
        let density = p.mass.iter().sum::<f64>() / volume.max(f64::MIN_POSITIVE);
        let bin = 2.0 * p.radius.iter().sum::<f64>() / p.len().max(1) as f64;
        Ok(Setup {
            bin,
            speed: spec.speed,
            start: spec.start,
            fit_from: spec.fit_from(),
            weight_gradient: phi * density * scene.gravity.norm() * crate::case::pile::area(spec),
        })
    }
}

/// The depths and forces of a series.
pub fn depth_force(series: &Series, setup: &Setup) -> Option<(Vec<f64>, Vec<f64>)> {
    let (t, f) = (series.column("t")?, series.column("force")?);
    Some((t.iter().map(|t| setup.speed * t - setup.start).collect(), f))
}

/// The mean force in depth bins `bin` wide from `fit_from` on: (the rows' mean depth, their
/// mean force) for each bin that has rows.
pub fn bins(series: &Series, setup: &Setup) -> Option<Vec<(f64, f64)>> {
    let (z, f) = depth_force(series, setup)?;
    let deepest = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let count = ((deepest - setup.fit_from) / setup.bin + 0.5).floor();
    if !(count >= 1.0) {
        return Some(Vec::new());
    }
    let count = count as usize;
    let mut sums = vec![(0.0, 0.0, 0usize); count];
    for (z, f) in z.iter().zip(&f) {
        let k = ((z - setup.fit_from) / setup.bin).floor();
        if k >= 0.0 && (k as usize) < count {
            let b = &mut sums[k as usize];
            b.0 += z;
            b.1 += f;
            b.2 += 1;
        }
    }
    Some(
        sums.iter()
            .filter(|b| b.2 > 0)
            .map(|&(z, f, n)| (z / n as f64, f / n as f64))
            .collect(),
    )
}

/// The least-squares line through points and its 1 − R²: (F₀, K, 1 − R²).
fn fit_points(points: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
    let (a, b) = super::silo::line(&x, &y)?;
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let total: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let residual: f64 = x.iter().zip(&y).map(|(x, y)| (y - a - b * x).powi(2)).sum();
    Some((a, b, if total > 0.0 { residual / total } else { 1.0 }))
}

/// The fit F = F₀ + K·z to the bins' means: (F₀, K, 1 − R², deepest z).
pub fn fit(series: &Series, setup: &Setup) -> Option<(f64, f64, f64, f64)> {
    let points = bins(series, setup)?;
    let (a, b, unexplained) = fit_points(&points)?;
    let (z, _) = depth_force(series, setup)?;
    Some((
        a,
        b,
        unexplained,
        z.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    ))
}

/// A series with the work done on the bed, W = ∫ F dz (trapezoids in z = v·t − start), as
/// the column `work` [J].
pub fn with_work(series: &Series, speed: f64) -> Option<Series> {
    let (t, f) = (series.column("t")?, series.column("force")?);
    let mut out = Series::new(&["t", "work"]);
    let mut w = 0.0;
    for k in 0..t.len() {
        if k > 0 {
            w += 0.5 * (f[k] + f[k - 1]) * speed * (t[k] - t[k - 1]);
        }
        out.rows.push(vec![t[k], w]);
    }
    Some(out)
}

/// Measures a pile series.
pub fn measure(series: &Series, setup: &Setup) -> Result<BTreeMap<String, f64>, String> {
    let (a, b, unexplained, deepest) = fit(series, setup).ok_or(format!(
        "fewer than 3 depth bins (one particle diameter each) deeper than fit_from = {:?} m: no resistance slope (push deeper)",
        setup.fit_from
    ))?;
    let mut out = BTreeMap::new();
    out.insert("resistance_slope".into(), b);
    out.insert("resistance_intercept".into(), a);
    out.insert("force_linearity".into(), unexplained);
    out.insert("final_force".into(), a + b * deepest);
    let points = bins(series, setup).unwrap_or_default();
    let half = points.len() / 2;
    if half >= 2 {
        let (lo, hi) = (
            fit_points(&points[..half]),
            fit_points(&points[points.len() - half..]),
        );
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if lo.1 > 0.0 {
                out.insert("slope_ratio".into(), hi.1 / lo.1);
            }
        }
    }
    if setup.weight_gradient > 0.0 {
        out.insert("kappa".into(), b / setup.weight_gradient);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> Setup {
        Setup {
            speed: 0.05,
            start: 5e-4,
            fit_from: 4e-3,
            weight_gradient: 0.2,
            bin: 1e-3,
        }
    }

    fn series(force: impl Fn(f64) -> f64) -> Series {
        let mut s = Series::new(&COLUMNS);
        for k in 0..=300 {
            let t = k as f64 * 1e-3;
            s.rows.push(vec![t, force(0.05 * t - 5e-4), 0.0]);
        }
        s
    }

    #[test]
    fn a_linear_rise_after_a_transient_is_measured_exactly() {
        // Nothing above the surface, a steep transient (10 N/m) to 2 mm, then 3 N/m.
        let s = series(|z| {
            if z < 0.0 {
                0.0
            } else if z < 2e-3 {
                0.02 * z / 2e-3
            } else {
                0.02 + 3.0 * (z - 2e-3)
            }
        });
        let m = measure(&s, &setup()).unwrap();
        assert!((m["resistance_slope"] / 3.0 - 1.0).abs() < 1e-9, "{m:?}");
        assert!((m["resistance_intercept"] - 0.014).abs() < 1e-12, "{m:?}");
        assert!(m["force_linearity"] < 1e-12);
        assert!((m["slope_ratio"] - 1.0).abs() < 1e-9, "{m:?}");
        assert!((m["kappa"] - 15.0).abs() < 1e-8);
        let end = 0.05 * 0.3 - 5e-4;
        assert!((m["final_force"] - (0.014 + 3.0 * end)).abs() < 1e-12);
        // From the surface on, the transient bends the line.
        let all = Setup {
            fit_from: 0.0,
            ..setup()
        };
        assert!(measure(&s, &all).unwrap()["force_linearity"] > 1e-3);
    }

    #[test]
    fn a_quadratic_rise_is_not_linear() {
        let s = series(|z| (z.max(0.0) / 1e-3).powi(2));
        let m = measure(
            &s,
            &Setup {
                fit_from: 0.0,
                ..setup()
            },
        )
        .unwrap();
        assert!(m["force_linearity"] > 0.02, "{m:?}");
        // Its deeper half rises about three times as steeply as its shallower half.
        assert!(m["slope_ratio"] > 2.0, "{m:?}");
    }

    #[test]
    fn the_work_is_the_force_integrated_over_depth() {
        // F = 3 N/m · z from the surface: W = 1.5·z², exact for trapezoids of a linear force.
        let s = series(|z| 3.0 * z.max(0.0));
        let w = with_work(&s, 0.05).unwrap();
        let last = w.rows.last().unwrap();
        let z = 0.05 * 0.3 - 5e-4;
        assert!((last[1] / (1.5 * z * z) - 1.0).abs() < 1e-9, "{last:?}");
        assert_eq!(w.rows[0][1], 0.0);
    }
}
