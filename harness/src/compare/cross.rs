//! Cross-code comparison: each code's summary and curves against the engine's.
//!
//! - Scalars: the relative difference of every quantity both summaries hold.
//! - Curves: the code's `normal_force(t)` and `overlap(t)` interpolated linearly onto the
//!   engine's output times (where both cover them), as the largest and the root-mean-square
//!   difference relative to the engine's largest |value|: `force_curve_max`, `force_curve_rms`,
//!   `overlap_curve_max`, `overlap_curve_rms`. Together they compare the force–overlap curves.
//!
//! - Motion cases (one sphere on a wall): the velocity and spin vectors instead, as the largest
//!   and the RMS length of the difference vector relative to the engine's largest speed of the
//!   sphere, V = max(|v|, r·|ω|) (and V/r for the spin): `velocity_curve_max`,
//!   `velocity_curve_rms`, `spin_curve_max`, `spin_curve_rms`. A sphere that only spins has no
//!   velocity scale of its own.
//!
//! - Biaxial cases: only the quantities in [`BIAXIAL_COMPARED`], and the curves q(ε_a) and
//!   ε_v(ε_a) on the engine's axial strains (`deviatoric_curve_*`, `volumetric_curve_*`): many-body
//!   trajectories diverge between codes, so the macroscopic response is what can agree.
//!
//! - Cyclic cases: only the quantities and curves with a tolerance in `[compare]` (set from the
//!   sample's own chaos), the curves σ_d(t), ε_v(t) and (the response under load control)
//!   ε_a(t) against time (ε_a goes back and forth), `deviatoric_curve_*`, `volumetric_curve_*`
//!   and `axial_curve_*`.
//!
//! - Cooling cases: only the quantities and curves with a tolerance in `[compare]` (set from the
//!   gas's own chaos), and the temperature curves as relative differences point by point,
//!   |T_code/T_engine − 1| (`temperature_curve_*`, `rotational_curve_*`): the temperature falls
//!   by decades, so a difference relative to T₀ would see the start only.
//!
//! - Silo cases: only the quantities and curves with a tolerance in `[compare]` (set from the
//!   flow's own chaos), and the discharged mass M(t) relative to the engine's largest
//!   (`discharged_curve_*`).
//!
//! Tolerances come from the case's `[compare]` table: a quantity under `[compare.<code>]`, else
//! that table's `tolerance`, else the quantity at the top level, else the top-level
//! `tolerance`, else a default by normal law.

use crate::case::Case;
use crate::outcome::Check;
use crate::series::Series;

/// The scalars a biaxial case compares across codes.
pub const BIAXIAL_COMPARED: [&str; 3] = [
    "peak_deviatoric_stress",
    "residual_deviatoric_stress",
    "initial_modulus",
];

/// The default cross-code tolerance of a normal law.
pub fn default_tolerance(model: &str) -> f64 {
    match model {
        "linear" => 1e-6,
        "hertz" => 1e-4,
        _ => 1e-3,
    }
}

/// The tolerance of one quantity for one code.
pub fn tolerance(case: &Case, code: &str, quantity: &str) -> f64 {
    let c = &case.file.compare;
    let float = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    c.get(code)
        .and_then(|t| t.as_table())
        .and_then(|t| t.get(quantity).or_else(|| t.get("tolerance")))
        .and_then(float)
        .or_else(|| c.get(quantity).and_then(float))
        .or_else(|| c.get("tolerance").and_then(float))
        .unwrap_or_else(|| default_tolerance(case.file.contact.normal.name()))
}

/// Validates a `[compare]` table: known codes, numbers only.
pub fn validate(case: &Case, codes: &[&str]) -> Result<(), String> {
    for (key, value) in &case.file.compare {
        match value {
            // `tolerance`, or a quantity's tolerance for every code.
            toml::Value::Float(_) | toml::Value::Integer(_) => tolerance_value(key, value)?,
            toml::Value::Table(t) if codes.contains(&key.as_str()) => {
                for (q, v) in t {
                    tolerance_value(&format!("{key}.{q}"), v)?;
                }
            }
            _ => {
                return Err(format!(
                    "compare.{key}: expected `tolerance` or a table named after one of {}",
                    codes.join(", ")
                ))
            }
        }
    }
    Ok(())
}

/// A tolerance: a finite number ≥ 0.
fn tolerance_value(field: &str, v: &toml::Value) -> Result<(), String> {
    match v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) {
        Some(t) if t >= 0.0 && t.is_finite() => Ok(()),
        Some(t) => Err(format!(
            "field `compare.{field}`: expected a tolerance ≥ 0, got {t}"
        )),
        None => Err(format!("field `compare.{field}`: expected a number")),
    }
}

/// Linear interpolation of (t, y) at time x; None outside the range.
fn interpolate(t: &[f64], y: &[f64], x: f64) -> Option<f64> {
    if t.is_empty() || x < t[0] || x > t[t.len() - 1] {
        return None;
    }
    let k = t.partition_point(|&v| v < x);
    // On a sample time, its value exactly (the line through its neighbours rounds); k = 0 is
    // x = t[0], or a NaN x, which passes the range test above.
    if k == 0 || t[k] == x {
        return Some(y[k]);
    }
    let (t0, t1) = (t[k - 1], t[k]);
    if t1 == t0 {
        return Some(y[k]);
    }
    Some(y[k - 1] + (y[k] - y[k - 1]) * (x - t0) / (t1 - t0))
}

/// Max and RMS difference of `column` of `other` against `engine` on the engine's times,
/// relative to the engine's largest |value|.
pub fn curve_difference(engine: &Series, other: &Series, column: &str) -> Option<(f64, f64)> {
    curve_difference_on(engine, other, "t", column)
}

/// The same on the abscissa `x` (increasing in both series).
pub fn curve_difference_on(
    engine: &Series,
    other: &Series,
    x: &str,
    column: &str,
) -> Option<(f64, f64)> {
    let (te, ye) = (engine.column(x)?, engine.column(column)?);
    let (to, yo) = (other.column(x)?, other.column(column)?);
    let scale = ye.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return None;
    }
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    for (t, y) in te.iter().zip(&ye) {
        if let Some(v) = interpolate(&to, &yo, *t) {
            let d = (v - y).abs() / scale;
            max = max.max(d);
            sum += d * d;
            n += 1;
        }
    }
    (n > 0).then(|| (max, (sum / n as f64).sqrt()))
}

fn vector_columns(s: &Series, prefix: &str) -> Option<Vec<Vec<f64>>> {
    ["x", "y", "z"]
        .iter()
        .map(|a| s.column(&format!("{prefix}{a}")))
        .collect()
}

fn length(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The largest length of the vector columns `prefix`x, y, z (0 without them).
pub fn largest_length(series: &Series, prefix: &str) -> f64 {
    vector_columns(series, prefix).map_or(0.0, |y| {
        (0..y[0].len())
            .map(|k| length([y[0][k], y[1][k], y[2][k]]))
            .fold(0.0, f64::max)
    })
}

/// Max and RMS of |other/engine − 1| of `column` on the engine's times (where the engine's
/// value is not zero).
pub fn relative_curve_difference(
    engine: &Series,
    other: &Series,
    column: &str,
) -> Option<(f64, f64)> {
    let (te, ye) = (engine.column("t")?, engine.column(column)?);
    let (to, yo) = (other.column("t")?, other.column(column)?);
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    for (t, y) in te.iter().zip(&ye) {
        if *y == 0.0 {
            continue;
        }
        if let Some(v) = interpolate(&to, &yo, *t) {
            let d = (v / y - 1.0).abs();
            max = max.max(d);
            sum += d * d;
            n += 1;
        }
    }
    (n > 0).then(|| (max, (sum / n as f64).sqrt()))
}

/// Max and RMS length of the difference of the vector columns `prefix`x, y, z of `other`
/// against `engine` on the engine's times, relative to `scale`.
pub fn vector_curve_difference(
    engine: &Series,
    other: &Series,
    prefix: &str,
    scale: f64,
) -> Option<(f64, f64)> {
    let (te, to) = (engine.column("t")?, other.column("t")?);
    let (ye, yo) = (
        vector_columns(engine, prefix)?,
        vector_columns(other, prefix)?,
    );
    if !(scale > 0.0) {
        return None;
    }
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    for (k, t) in te.iter().enumerate() {
        // Where the other series does not cover t, skip it, as curve_difference_on does.
        let Some(d) = (0..3)
            .map(|a| interpolate(&to, &yo[a], *t).map(|v| v - ye[a][k]))
            .collect::<Option<Vec<f64>>>()
        else {
            continue;
        };
        let d = length([d[0], d[1], d[2]]) / scale;
        max = max.max(d);
        sum += d * d;
        n += 1;
    }
    (n > 0).then(|| (max, (sum / n as f64).sqrt()))
}

/// The cross-code checks of one code against the engine.
pub fn checks(
    case: &Case,
    code: &str,
    engine: &[(String, f64)],
    other: impl Fn(&str) -> Option<f64>,
    curves: Option<(&Series, &Series)>,
) -> Vec<Check> {
    let mut out = Vec::new();
    let biaxial = case.file.case.kind == crate::case::CaseKind::Biaxial;
    let staged = case.file.case.kind == crate::case::CaseKind::Staged;
    let cyclic = case.file.case.kind == crate::case::CaseKind::Cyclic;
    let silo = case.file.case.kind == crate::case::CaseKind::Silo;
    let pile = case.file.case.kind == crate::case::CaseKind::Pile;
    let cooling = case.file.case.kind.is_gas();
    let agglomeration = case.file.case.kind == crate::case::CaseKind::Agglomeration;
    for (q, e) in engine {
        if biaxial && !BIAXIAL_COMPARED.contains(&q.as_str()) {
            continue;
        }
        // A staged case compares what its [compare] tables give a tolerance for (set from the
        // sample's measured divergence): its chaotic bulk has no default.
        if (staged || cyclic || cooling || silo || pile) && !has_tolerance(case, code, q) {
            continue;
        }
        let Some(m) = other(q) else { continue };
        out.push(Check::new(q, *e, m, tolerance(case, code, q), "engine"));
    }
    let motion = case.file.case.kind == crate::case::CaseKind::Motion;
    if let (Some((e, o)), true) = (curves, cooling) {
        for (column, short) in [
            ("temperature", "temperature"),
            ("rotational_temperature", "rotational"),
        ] {
            if let Some((max, rms)) = relative_curve_difference(e, o, column) {
                for (name, value) in [("max", max), ("rms", rms)] {
                    let q = format!("{short}_curve_{name}");
                    if has_tolerance(case, code, &q) {
                        let tol = tolerance(case, code, &q);
                        out.push(Check::new(&q, 0.0, value, tol, "engine curve"));
                    }
                }
            }
        }
        // The clusters against the engine's largest value: N for their number, the final
        // S_max and Z for the others.
        for (column, short) in [
            ("clusters", "clusters"),
            ("largest_cluster", "largest"),
            ("coordination", "coordination"),
        ] {
            let Some((max, rms)) = curve_difference(e, o, column).filter(|_| agglomeration) else {
                continue;
            };
            for (name, value) in [("max", max), ("rms", rms)] {
                let q = format!("{short}_curve_{name}");
                if has_tolerance(case, code, &q) {
                    let tol = tolerance(case, code, &q);
                    out.push(Check::new(&q, 0.0, value, tol, "engine curve"));
                }
            }
        }
    } else if let (Some((e, o)), true) = (curves, motion) {
        let r = case.file.particles.first().map_or(1.0, |p| p.radius);
        let speed = largest_length(e, "v1").max(r * largest_length(e, "w1"));
        for (prefix, short, scale) in [("v1", "velocity", speed), ("w1", "spin", speed / r)] {
            if let Some((max, rms)) = vector_curve_difference(e, o, prefix, scale) {
                for (name, value) in [("max", max), ("rms", rms)] {
                    let q = format!("{short}_curve_{name}");
                    let tol = tolerance(case, code, &q);
                    out.push(Check::new(&q, 0.0, value, tol, "engine curve"));
                }
            }
        }
    } else if let Some((e, o)) = curves {
        // A staged case's first row is the shared initial state, before any step: what a code
        // reports there is how it starts its contacts, not the response (YADE's Luding wall
        // contacts carry no force in their first step).
        let (e, o) = if staged {
            (after_start(e), after_start(o))
        } else if let (true, Some(spec)) = (pile, &case.file.pile) {
            // Piles are compared on the work done on the bed, ∫F dz (measure::pile).
            let work = |s: &Series| crate::measure::pile::with_work(s, spec.speed);
            match (work(e), work(o)) {
                (Some(e), Some(o)) => (e, o),
                _ => (e.clone(), o.clone()),
            }
        } else {
            (e.clone(), o.clone())
        };
        let (e, o) = (&e, &o);
        let (x, columns): (&str, &[&str]) = if biaxial {
            ("axial_strain", &["deviatoric_stress", "volumetric_strain"])
        } else if staged {
            ("t", &["axial_stress", "solid_fraction"])
        } else if silo {
            ("t", &["discharged_mass"])
        } else if pile {
            ("t", &["work"])
        } else if cyclic {
            // ε_a(t) too: under load control the axial strain is the response.
            (
                "t",
                &["deviatoric_stress", "volumetric_strain", "axial_strain"],
            )
        } else {
            ("t", &["normal_force", "overlap"])
        };
        for column in columns {
            if let Some((max, rms)) = curve_difference_on(e, o, x, column) {
                let short = if biaxial || staged || cyclic || silo || pile {
                    column.split('_').next().unwrap_or(column)
                } else {
                    column.split('_').next_back().unwrap_or(column)
                };
                for (name, value) in [("max", max), ("rms", rms)] {
                    let q = format!("{short}_curve_{name}");
                    if (staged || cyclic || silo || pile) && !has_tolerance(case, code, &q) {
                        continue;
                    }
                    let tol = tolerance(case, code, &q);
                    out.push(Check::new(&q, 0.0, value, tol, "engine curve"));
                }
            }
        }
    }
    out
}

/// The rows of a series after t = 0.
fn after_start(s: &Series) -> Series {
    let t = s.index("t");
    Series {
        columns: s.columns.clone(),
        rows: s
            .rows
            .iter()
            .filter(|r| t.is_none_or(|k| r[k] > 0.0))
            .cloned()
            .collect(),
    }
}

/// Whether the case's `[compare]` tables name a tolerance for this quantity (for every code or
/// for this one).
fn has_tolerance(case: &Case, code: &str, quantity: &str) -> bool {
    let c = &case.file.compare;
    c.contains_key(quantity)
        || c.get(code)
            .and_then(|t| t.as_table())
            .is_some_and(|t| t.contains_key(quantity))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_compare_on_the_engine_grid() {
        let mut a = Series::new(&["t", "normal_force"]);
        let mut b = Series::new(&["t", "normal_force"]);
        for k in 0..=10 {
            let t = k as f64;
            a.rows.push(vec![t, t]);
            b.rows
                .push(vec![t + 0.5, t + 0.5 + if k == 4 { 0.1 } else { 0.0 }]);
        }
        let (max, rms) = curve_difference(&a, &b, "normal_force").unwrap();
        assert!(vector_curve_difference(&a, &b, "v1", 1.0).is_none());
        // b is a shifted copy of a, except near t = 4.5, where it is 0.1 high.
        assert!((max - 0.05 / 10.0).abs() < 1e-12, "{max}");
        assert!(rms > 0.0 && rms < max);
    }

    /// A curve against itself differs by nothing, to the last bit: on a sample time the value
    /// is read, not interpolated (y0 + (y1 − y0)·1 rounds away from y1).
    #[test]
    fn a_curve_against_itself_differs_by_nothing() {
        let mut a = Series::new(&["t", "v1x"]);
        for k in 0..=1000 {
            let t = k as f64 * 1.0e-7;
            a.rows.push(vec![t, (t * 3.1e5).sin() * 1.0e-3 + 0.1 * t]);
        }
        assert_eq!(curve_difference(&a, &a, "v1x"), Some((0.0, 0.0)));
        // A NaN abscissa passes the range test; it reads the first sample, as before.
        assert_eq!(interpolate(&[0.0, 1.0], &[2.0, 3.0], f64::NAN), Some(2.0));
    }

    #[test]
    fn vector_curves_compare_the_length_of_the_difference() {
        let names = ["t", "v1x", "v1y", "v1z"];
        let (mut a, mut b) = (Series::new(&names), Series::new(&names));
        for k in 0..=4 {
            let t = k as f64;
            a.rows.push(vec![t, 2.0, 0.0, 0.0]);
            // 0.03 off in y and 0.04 in z at t = 2: a difference 0.05 long, of a largest 2.
            let off = if k == 2 { [0.03, 0.04] } else { [0.0, 0.0] };
            b.rows.push(vec![t, 2.0, off[0], off[1]]);
        }
        assert_eq!(largest_length(&a, "v1"), 2.0);
        let (max, rms) = vector_curve_difference(&a, &b, "v1", 2.0).unwrap();
        assert!((max - 0.025).abs() < 1e-15, "{max}");
        assert!((rms - 0.025 / 5f64.sqrt()).abs() < 1e-15, "{rms}");
    }
}
