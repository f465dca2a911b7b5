//! A discharging silo: its mass flow rate, the same for every code.
//!
//! The series holds the discharged mass M(t): the mass of the particles whose centre is below
//! the floor, z < 0. The flow rate W [kg/s] is the slope of the least-squares line through
//! M(t) over the steady part, the rows from `steady_from` of the run to its end: the start-up
//! transient (the arch forming over the orifice) is left out. Beverloo's rate does not depend on
//! the fill height while the fill stays above about one silo width, so a run must end well
//! before the silo empties: a run that discharges more than [`MOST`] of its mass is refused.
//!
//! Quantities:
//! - `flow_rate` [kg/s]: W;
//! - `discharged_fraction`: M at the end over the total mass;
//! - `flow_rate_linearity`: the largest |residual| of the fit over W·(the window's length), how
//!   steady the flow was (0 for a constant rate).

use crate::series::Series;
use std::collections::BTreeMap;

/// Columns every code's silo series has.
pub const COLUMNS: [&str; 3] = ["t", "discharged_mass", "kinetic_energy"];

/// The largest discharged fraction of a run whose rate is measured.
pub const MOST: f64 = 0.8;

/// The least-squares line y = a + b·x: (a, b).
pub(crate) fn line(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = x.len() as f64;
    if x.len() < 3 {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    (sxx > 0.0).then(|| (my - sxy / sxx * mx, sxy / sxx))
}

/// The rows of the steady window: t from `steady_from` of the run to its end.
fn window(series: &Series, steady_from: f64) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let (t, m) = (series.column("t")?, series.column("discharged_mass")?);
    let end = *t.last()?;
    let from = t[0] + steady_from * (end - t[0]);
    let (x, y) = t
        .iter()
        .zip(&m)
        .filter(|(t, _)| **t >= from)
        .map(|(t, m)| (*t, *m))
        .unzip();
    Some((from, x, y))
}

/// The fitted line's M at the start of the steady window, with the window's first and last
/// times: (t₀, M(t₀), t₁), where a reference line is anchored.
pub fn anchor(series: &Series, steady_from: f64) -> Option<(f64, f64, f64)> {
    let (_, x, y) = window(series, steady_from)?;
    let (a, b) = line(&x, &y)?;
    Some((x[0], a + b * x[0], x[x.len() - 1]))
}

/// Measures a silo series; `total_mass` is the mass of every particle.
pub fn measure(
    series: &Series,
    steady_from: f64,
    total_mass: f64,
) -> Result<BTreeMap<String, f64>, String> {
    let m = series
        .column("discharged_mass")
        .ok_or("no column `discharged_mass`")?;
    let (from, x, y) = window(series, steady_from).ok_or("no column `t`, or no rows")?;
    let (a, b) = line(&x, &y).ok_or(format!(
        "fewer than 3 rows after t = {from:?} s: no flow rate (write more rows)"
    ))?;
    let fraction = m[m.len() - 1] / total_mass;
    if fraction > MOST {
        return Err(format!(
            "the silo discharged {:.0} % of its mass: the fill fell below the height where the rate is steady; run a shorter time or fill higher",
            100.0 * fraction
        ));
    }
    let span = x[x.len() - 1] - x[0];
    let worst = x
        .iter()
        .zip(&y)
        .map(|(x, y)| (y - a - b * x).abs())
        .fold(0.0, f64::max);
    let mut out = BTreeMap::new();
    out.insert("flow_rate".into(), b);
    out.insert("discharged_fraction".into(), fraction);
    if b > 0.0 {
        out.insert("flow_rate_linearity".into(), worst / (b * span));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(rows: impl Iterator<Item = (f64, f64)>) -> Series {
        let mut s = Series::new(&COLUMNS);
        for (t, m) in rows {
            s.rows.push(vec![t, m, 0.0]);
        }
        s
    }

    #[test]
    fn a_constant_rate_after_a_transient_is_measured_exactly() {
        // Nothing flows for 0.05 s, then 2e-3 kg/s: the window from a quarter of 0.2 s on.
        let s = series((0..=200).map(|k| {
            let t = k as f64 * 1e-3;
            (t, 2e-3 * (t - 0.05).max(0.0))
        }));
        let m = measure(&s, 0.25, 1.0).unwrap();
        assert!((m["flow_rate"] / 2e-3 - 1.0).abs() < 1e-12);
        assert!(m["flow_rate_linearity"] < 1e-9);
        assert!((m["discharged_fraction"] - 3e-4).abs() < 1e-15);
        // The whole run, transient included, is not a straight line.
        let m = measure(&s, 0.0, 1.0).unwrap();
        assert!(m["flow_rate_linearity"] > 0.05);
    }

    #[test]
    fn a_silo_that_nearly_empties_is_refused() {
        let s = series((0..=10).map(|k| (k as f64, 0.09 * k as f64)));
        let e = measure(&s, 0.25, 1.0).unwrap_err();
        assert!(e.contains("90 %"), "{e}");
    }
}
