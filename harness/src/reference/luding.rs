//! References for Luding's adhesive elasto-plastic law, written independently of the engine.
//!
//! **The piecewise law** ([`forces`]) in clamp form:
//! f_hys = max(−kc·δ, min(k1·δ, k2·(δ − δ0))), δ0 = (1 − k1/k2)·δ_max, with δ_max raised to δ on
//! the loading line and reset to (k2 + kc)/(k2 − k1)·δ on the tensile line; f_n = f_hys + γ0·δ̇.
//!
//! **An undamped collision with constant k2** (velocity V, reduced mass m*), in four phases:
//! 1. loading on k1 for a quarter period: δ_max = V/ω1, ω1 = √(k1/m*);
//! 2. unloading on k2, harmonic about δ0 with amplitude A = δ_max − δ0 = (k1/k2)·δ_max and
//!    ω2 = √(k2/m*), down to δ_min = (k2 − k1)/(k2 + kc)·δ_max where it meets the tensile line;
//! 3. (kc > 0) on the tensile line m*·δ̈ = kc·δ: with ω_c = √(kc/m*) the energy
//!    ½δ̇² − ½ω_c²δ² is constant, so the bodies leave at δ̇_end² = v_min² − ω_c²·δ_min², or stick
//!    when that is ≤ 0; for kc = 0 they fly apart freely from δ0;
//! 4. e = |δ̇_end|/V, which gives e = √(k1/k2) for kc = 0 and
//!    e² = [k1²(k2 + kc) − (k2 − k1)²·kc]/[k1·k2·(k2 + kc)] in general (physics.md §2.2).
//!
//! With k2 growing with δ_max, the same holds with k2 = k2(δ_max) of the impact, since δ_max is
//! reached in phase 1 and only reset on the tensile line.

use engine::contact::normal::LudingParams;

/// k2(δ_max) for a12 = 2R*: k1 + (k̂2 − k1)·δ_max/δ*_max, capped at k̂2,
/// δ*_max = k̂2/(k̂2 − k1)·φ_f·a12.
pub fn k2(law: &LudingParams, max_overlap: f64, a12: f64) -> f64 {
    if law.constant_k2 {
        return law.k2_max;
    }
    let star = law.k2_max / (law.k2_max - law.k1) * law.phi_f * a12;
    (law.k1 + (law.k2_max - law.k1) * max_overlap / star).min(law.k2_max)
}

/// The normal force along a sequence of (δ, δ̇), from a fresh contact.
pub fn forces(law: &LudingParams, reduced_radius: f64, path: &[(f64, f64)]) -> Vec<f64> {
    let a12 = 2.0 * reduced_radius;
    let mut max_overlap = 0.0f64;
    path.iter()
        .map(|&(d, rate)| {
            if d <= 0.0 {
                max_overlap = 0.0;
                return 0.0;
            }
            max_overlap = max_overlap.max(d);
            let k2 = k2(law, max_overlap, a12);
            let d0 = (1.0 - law.k1 / k2) * max_overlap;
            let unloading = k2 * (d - d0);
            let f = (-law.kc * d).max((law.k1 * d).min(unloading));
            if unloading < -law.kc * d {
                max_overlap = (k2 + law.kc) / (k2 - law.k1) * d;
            }
            f + law.damping * rate
        })
        .collect()
}

/// The largest deviation of a loop case's force from the piecewise law along the same path,
/// relative to the largest force: max_k |f_k − f_ref,k| / max_k |f_ref,k|.
pub fn loop_force_error(
    case: &crate::case::Case,
    series: &crate::series::Series,
) -> Result<f64, String> {
    let engine::contact::NormalModel::Luding(law) = &case.file.contact.normal else {
        return Err("a loop reference needs Luding's law".into());
    };
    let pair = super::collision::pair(&case.file)?;
    let col = |name: &str| series.column(name).ok_or(format!("no column `{name}`"));
    let (d, rate, f) = (col("overlap")?, col("overlap_rate")?, col("normal_force")?);
    let path: Vec<(f64, f64)> = d.iter().copied().zip(rate).collect();
    let expected = forces(law, pair.reduced_radius, &path);
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = f
        .iter()
        .zip(&expected)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    Ok(worst / scale)
}

/// An undamped plastic collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LudingImpact {
    pub restitution: f64,
    /// Whether the bodies stick (e = 0).
    pub sticks: bool,
    pub max_overlap: f64,
    pub max_force: f64,
    /// Until the overlap returns to zero (None when the bodies stick).
    pub contact_duration: Option<f64>,
    /// Until the force first reaches zero.
    pub force_duration: f64,
}

/// The collision of two bodies of reduced mass m* at speed V (no damping).
pub fn impact(
    law: &LudingParams,
    reduced_mass: f64,
    reduced_radius: f64,
    speed: f64,
) -> LudingImpact {
    let (k1, kc, m) = (law.k1, law.kc, reduced_mass);
    let w1 = (k1 / m).sqrt();
    let d_max = speed / w1;
    let k2 = k2(law, d_max, 2.0 * reduced_radius);
    let w2 = (k2 / m).sqrt();
    let d0 = (1.0 - k1 / k2) * d_max;
    let amp = d_max - d0;
    let d_min = (k2 - k1) / (k2 + kc) * d_max;
    let t1 = std::f64::consts::FRAC_PI_2 / w1;
    // Unloading: δ − δ0 = A·cos(ω2·t); f = k2·(δ − δ0) is zero at the quarter period.
    let force_duration = t1 + std::f64::consts::FRAC_PI_2 / w2;
    let t2 = ((d_min - d0) / amp).clamp(-1.0, 1.0).acos() / w2;
    let v_min = amp * w2 * (w2 * t2).sin();
    let (restitution, sticks, duration) = if kc == 0.0 {
        // Free flight from δ0 at the speed A·ω2.
        let v = amp * w2;
        (v / speed, false, Some(force_duration + d0 / v))
    } else {
        let wc = (kc / m).sqrt();
        let end2 = v_min * v_min - wc * wc * d_min * d_min;
        if end2 <= 0.0 {
            (0.0, true, None)
        } else {
            let t3 = (d_min * wc / v_min).atanh() / wc;
            (end2.sqrt() / speed, false, Some(t1 + t2 + t3))
        }
    };
    LudingImpact {
        restitution,
        sticks,
        max_overlap: d_max,
        max_force: k1 * d_max,
        contact_duration: duration,
        force_duration,
    }
}

/// e² = [k1²(k2 + kc) − (k2 − k1)²·kc]/[k1·k2·(k2 + kc)], or 0 when that is ≤ 0.
pub fn adhesive_restitution(k1: f64, k2: f64, kc: f64) -> f64 {
    let e2 = (k1 * k1 * (k2 + kc) - (k2 - k1).powi(2) * kc) / (k1 * k2 * (k2 + kc));
    e2.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(k2: f64, kc: f64) -> LudingParams {
        LudingParams {
            k1: 1.0,
            k2_max: k2,
            kc,
            phi_f: 0.05,
            damping: 0.0,
            constant_k2: true,
            limit_force: false,
        }
    }

    /// physics.md §2.2: k1 = 1, k2 = 2: kc = 0.2 → e = 0.67420, kc = 0.5 → 0.63246;
    /// k1 = 1, k2 = 5, kc = 0.5 sticks; kc = 0: e = √(k1/k2) = 0.70711 (k2 = 2), 0.5 (k2 = 4).
    #[test]
    fn restitution_matches_the_published_numbers() {
        for (k2, kc, e) in [
            (2.0, 0.2, 0.67420),
            (2.0, 0.5, 0.63246),
            (2.0, 0.0, std::f64::consts::FRAC_1_SQRT_2),
            (4.0, 0.0, 0.5),
        ] {
            let i = impact(&law(k2, kc), 1.0, 1.0, 1.0);
            assert!(
                (i.restitution - e).abs() < 5e-6,
                "k2={k2} kc={kc}: {}",
                i.restitution
            );
            assert!((adhesive_restitution(1.0, k2, kc) - i.restitution).abs() < 1e-12);
        }
        let stuck = impact(&law(5.0, 0.5), 1.0, 1.0, 1.0);
        assert!(stuck.sticks && stuck.restitution == 0.0);
        assert_eq!(adhesive_restitution(1.0, 5.0, 0.5), 0.0);
    }

    /// The duration of nonzero force for kc = 0 is a quarter period on each branch.
    #[test]
    fn plastic_force_duration() {
        let i = impact(&law(4.0, 0.0), 1.0, 1.0, 1.0);
        let q = std::f64::consts::FRAC_PI_2;
        assert!((i.force_duration - q * (1.0 + 0.5)).abs() < 1e-12);
        assert_eq!(i.max_overlap, 1.0);
    }

    #[test]
    fn clamp_form_traces_the_textbook_loop() {
        let l = law(2.0, 0.5);
        let path: Vec<(f64, f64)> = [0.5, 1.0, 0.75, 0.5, 0.4, 0.2, 0.4, 1.2]
            .iter()
            .map(|&d| (d, 0.0))
            .collect();
        let f = forces(&l, 0.5, &path);
        let expect = [0.5, 1.0, 0.5, 0.0, -0.2, -0.1, 0.3, 1.2];
        for (a, b) in f.iter().zip(expect) {
            assert!((a - b).abs() < 1e-15, "{f:?}");
        }
    }
}
