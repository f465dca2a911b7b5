//! A cooling gas: its temperature's decay against Haff's law, the same for every code.
//!
//! The series holds the granular temperatures, mass-weighted and mass-free:
//! T = Σ m|v − v_cm|²/(D·M) per translational degree of freedom (D = 3, or 2 for discs) and
//! T_rot = Σ I|ω|²/(D_rot·M) (D_rot = 3, or 1 for discs), M = Σ m. For equal particles these
//! are ⟨c²⟩/D and I⟨ω²⟩/(D_rot·m).
//!
//! Haff's law, T(t) = T₀/(1 + t/τ)² (Haff, J. Fluid Mech. 134 (1983) 401), makes √(T₀/T) − 1
//! proportional to t with slope 1/τ. The measured cooling time τ is 1/slope of the
//! least-squares line through the origin, Σt·(√(T₀/T) − 1)/Σt², over the rows with
//! T/T₀ ≥ `fit_until`. The line goes through the origin because T₀ is known exactly: a free
//! intercept fits the noise of a chaotic gas too (in `cooling/haff-3d` reruns with one sphere
//! moved by 1e-12 m its τ spread by ±3 %, through the origin by ±2 %).
//!
//! Quantities:
//! - `cooling_time` [s]: τ;
//! - `haff_deviation`: the largest |T/T_fit − 1| inside the fit window, how well the law holds;
//! - `fit_end_time` [s]: where the window ends;
//! - `rotational_ratio`: ⟨T_rot/T⟩ over the second half of the window, where the gas spins;
//! - `departure_time`: t/τ from which T stays more than 10 % above the fitted law to the end of
//!   the run (clusters and vortices cool more slowly than a homogeneous gas), where it does;
//! - `leaves_haff`: 1 where it does, 0 where not.
//!
//! A gas that does not cool (elastic) has no τ, and none of the quantities that hang on it.

use crate::series::Series;
use std::collections::BTreeMap;

/// Columns every code's cooling series has.
pub const COLUMNS: [&str; 5] = [
    "t",
    "temperature",
    "rotational_temperature",
    "kinetic_energy",
    "rotational_energy",
];

/// How far above the fitted law T must stay for the homogeneous state to count as ended.
const DEPARTURE: f64 = 0.1;

/// The slope b of the least-squares line y = b·x through the origin.
fn slope_through_origin(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() < 3 {
        return None;
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    let sxx: f64 = x.iter().map(|a| a * a).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Measures a cooling series.
pub fn measure(series: &Series, fit_until: f64) -> Result<BTreeMap<String, f64>, String> {
    let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
    let (t, temp) = (col("t")?, col("temperature")?);
    let t0 = *temp.first().ok_or("empty series")?;
    if !(t0 > 0.0) {
        return Err(format!("the initial temperature is {t0}, expected > 0"));
    }
    // The window: from the start to the first row below fit_until·T₀.
    let end = temp
        .iter()
        .position(|&x| !(x >= fit_until * t0))
        .unwrap_or(temp.len());
    let (x, y): (Vec<f64>, Vec<f64>) = (0..end)
        .map(|k| (t[k] - t[0], (t0 / temp[k]).sqrt() - 1.0))
        .unzip();
    let b = slope_through_origin(&x, &y).ok_or(format!(
        "{end} rows with T/T₀ ≥ {fit_until}: too few to fit Haff's law"
    ))?;
    let mut out = BTreeMap::new();
    if let Some(rot) = series.column("rotational_temperature") {
        if rot.iter().any(|&r| r > 0.0) {
            let half = end / 2;
            let ratios: Vec<f64> = (half..end).map(|k| rot[k] / temp[k]).collect();
            out.insert(
                "rotational_ratio".into(),
                ratios.iter().sum::<f64>() / ratios.len() as f64,
            );
        }
    }
    // An elastic gas does not cool: it has no τ.
    if !(b > 0.0) {
        return Ok(out);
    }
    let tau = 1.0 / b;
    let fitted = |k: usize| t0 / (1.0 + b * (t[k] - t[0])).powi(2);
    let deviation = (0..end)
        .map(|k| (temp[k] / fitted(k) - 1.0).abs())
        .fold(0.0, f64::max);
    out.insert("cooling_time".into(), tau);
    out.insert("haff_deviation".into(), deviation);
    out.insert("fit_end_time".into(), t[end - 1]);
    // From the last row that is not above the law by DEPARTURE, onwards.
    let last_on_law = (0..t.len())
        .rev()
        .find(|&k| !(temp[k] > (1.0 + DEPARTURE) * fitted(k)));
    let departure = match last_on_law {
        Some(k) if k + 1 < t.len() && k + 1 >= end => Some(t[k + 1] / tau),
        Some(_) => None,
        // Above the law from the first row past the window: it left at once.
        None => Some(t[end.min(t.len() - 1)] / tau),
    };
    if let Some(d) = departure {
        out.insert("departure_time".into(), d);
    }
    out.insert(
        "leaves_haff".into(),
        if departure.is_some() { 1.0 } else { 0.0 },
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn haff(tau: f64, rows: usize, until: f64) -> Series {
        let mut s = Series::new(&COLUMNS);
        for k in 0..rows {
            let t = until * k as f64 / (rows - 1) as f64;
            let temp = 2.0 / (1.0 + t / tau).powi(2);
            s.rows.push(vec![t, temp, 0.3 * temp, 0.0, 0.0]);
        }
        s
    }

    #[test]
    fn haff_s_law_gives_its_cooling_time_back() {
        let s = haff(0.02, 200, 0.1);
        let m = measure(&s, 0.1).unwrap();
        assert!((m["cooling_time"] / 0.02 - 1.0).abs() < 1e-12, "{m:?}");
        assert!(m["haff_deviation"] < 1e-12);
        assert!((m["rotational_ratio"] - 0.3).abs() < 1e-12);
        // T/T₀ = 0.1 at t = τ(√10 − 1) = 0.0432 s: the window ends there.
        assert!(
            (m["fit_end_time"] - 0.0432).abs() < 1e-3,
            "{}",
            m["fit_end_time"]
        );
        assert!(!m.contains_key("departure_time"));
        assert_eq!(m["leaves_haff"], 0.0);
    }

    #[test]
    fn a_gas_that_stops_cooling_departs_from_the_law() {
        let mut s = haff(0.02, 400, 0.3);
        // From t = 0.2 s the temperature stays at its value there.
        let k0 = s.rows.iter().position(|r| r[0] >= 0.2).unwrap();
        let held = s.rows[k0][1];
        for r in &mut s.rows[k0..] {
            r[1] = held;
        }
        let m = measure(&s, 0.1).unwrap();
        assert_eq!(m["leaves_haff"], 1.0);
        let d = m["departure_time"] * 0.02;
        // T is held at T_H(t_h), t_h the first row at 0.2 s or after; it is 10 % above the law
        // from (1 + t/τ) = √1.1·(1 + t_h/τ) on, and the rows are 0.3/399 s apart.
        let t_h = s.rows[k0][0];
        let crossing = 0.02 * (1.1f64.sqrt() * (1.0 + t_h / 0.02) - 1.0);
        assert!(
            d > crossing && d <= crossing + 0.3 / 399.0,
            "departs at {d} s, not {crossing}"
        );
    }

    #[test]
    fn a_gas_that_does_not_cool_has_no_cooling_time() {
        let mut s = Series::new(&COLUMNS);
        for k in 0..10 {
            s.rows
                .push(vec![k as f64, 1.0 + 1e-3 * (k % 2) as f64, 0.0, 0.0, 0.0]);
        }
        let m = measure(&s, 0.1).unwrap();
        assert!(
            !m.contains_key("cooling_time") && !m.contains_key("leaves_haff"),
            "{m:?}"
        );
    }
}
