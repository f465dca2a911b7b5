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
//!
//! **Past the plastic-flow limit** (k2 growing, V/ω1 > δ*_max): phase 1 ends at δ*_max, at the
//! speed v* = √(V² − ω1²·δ*²); from there the bodies move on the limit line k̂2·(δ − δ0),
//! δ0 = φ_f·a12, which they follow in and out: harmonic about δ0 with ω2 = √(k̂2/m*) and the
//! amplitude A = √((δ* − δ0)² + (v*/ω2)²). Phases 3 and 4 are as above from δ0, with
//! δ_min = (k̂2 − k1)/(k̂2 + kc)·δ*_max. For kc = 0 this gives e² = 1 − (1 − k1/k̂2)/χ²,
//! χ = V/(ω1·δ*_max).

use engine::contact::normal::LudingParams;

/// δ*_max = k̂2/(k̂2 − k1)·φ_f·a12, or infinity with a constant k2 (no plastic-flow limit).
pub fn plastic_limit(law: &LudingParams, a12: f64) -> f64 {
    if law.constant_k2 {
        f64::INFINITY
    } else {
        law.k2_max / (law.k2_max - law.k1) * law.phi_f * a12
    }
}

/// k2(δ_max) for a12 = 2R*: k1 + (k̂2 − k1)·δ_max/δ*_max, capped at k̂2.
pub fn k2(law: &LudingParams, max_overlap: f64, a12: f64) -> f64 {
    if law.constant_k2 {
        return law.k2_max;
    }
    let star = plastic_limit(law, a12);
    (law.k1 + (law.k2_max - law.k1) * max_overlap / star).min(law.k2_max)
}

/// How δ_max moves down on the adhesive branch f = −kc·δ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AdhesiveUpdate {
    /// With the old k2 kept: δ_max = (k2 + kc)/(k2 − k1)·δ (Luding 2008, MercuryDPM, YADE, the
    /// engine, LIGGGHTS `model luding`).
    #[default]
    KeepK2,
    /// The δ_max whose own k2(δ_max) line passes through (δ, −kc·δ): the root of
    /// k2(δ_max)·(δ − δ_max) + k1·δ_max = −kc·δ with k2 linear in δ_max,
    /// δ_max = ½[δ + √(δ² + 4(k1 + kc)·δ·δ*/(k̂2 − k1))] (LIGGGHTS `model hooke/hysteresis`,
    /// contact-mappings.md §1.4).
    Exact,
}

/// The normal force along a sequence of (δ, δ̇), from a fresh contact. Below δ*_max the clamp
/// form; at and above it the limit line k̂2·(δ − φ_f·a12), with δ_max held at δ*_max.
pub fn forces(law: &LudingParams, reduced_radius: f64, path: &[(f64, f64)]) -> Vec<f64> {
    forces_with(law, reduced_radius, path, AdhesiveUpdate::KeepK2)
}

/// [`forces`] with the given update of δ_max on the adhesive branch.
pub fn forces_with(
    law: &LudingParams,
    reduced_radius: f64,
    path: &[(f64, f64)],
    update: AdhesiveUpdate,
) -> Vec<f64> {
    forces_varying(|_| *law, reduced_radius, path, update)
}

/// [`forces_with`] with the law of sample k given by `law_at(k)` (the sintering law's
/// stiffnesses change along the path); δ_max is kept from sample to sample.
pub fn forces_varying(
    law_at: impl Fn(usize) -> LudingParams,
    reduced_radius: f64,
    path: &[(f64, f64)],
    update: AdhesiveUpdate,
) -> Vec<f64> {
    let a12 = 2.0 * reduced_radius;
    let mut max_overlap = 0.0f64;
    path.iter()
        .enumerate()
        .map(|(k, &(d, rate))| {
            if d <= 0.0 {
                max_overlap = 0.0;
                return 0.0;
            }
            let law = &law_at(k);
            let star = plastic_limit(law, a12);
            if d >= star {
                max_overlap = star;
                return law.k2_max * (d - law.phi_f * a12) + law.damping * rate;
            }
            max_overlap = max_overlap.max(d);
            let k2 = k2(law, max_overlap, a12);
            let d0 = (1.0 - law.k1 / k2) * max_overlap;
            let unloading = k2 * (d - d0);
            let f = (-law.kc * d).max((law.k1 * d).min(unloading));
            if unloading < -law.kc * d {
                max_overlap = match update {
                    AdhesiveUpdate::KeepK2 => (k2 + law.kc) / (k2 - law.k1) * d,
                    AdhesiveUpdate::Exact => {
                        let c = (law.k2_max - law.k1) / star;
                        0.5 * (d + (d * d + 4.0 * (law.k1 + law.kc) * d / c).sqrt())
                    }
                };
            }
            f + law.damping * rate
        })
        .collect()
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
    use std::f64::consts::{FRAC_PI_2, PI};
    let (k1, kc, m) = (law.k1, law.kc, reduced_mass);
    let w1 = (k1 / m).sqrt();
    let star = plastic_limit(law, 2.0 * reduced_radius);
    // Phase 1 ends at the largest overlap the history keeps, δ_h; phase 2 is harmonic on the
    // line k2·(δ − δ0): δ − δ0 = A·sin(φ), φ growing from φ1 at the end of phase 1.
    let (t1, d_hist, k2, amp, phi1) = if speed / w1 <= star {
        let d_max = speed / w1;
        let k2 = k2(law, d_max, 2.0 * reduced_radius);
        (FRAC_PI_2 / w1, d_max, k2, (k1 / k2) * d_max, FRAC_PI_2)
    } else {
        let k2 = law.k2_max;
        let w2 = (k2 / m).sqrt();
        let d0 = (1.0 - k1 / k2) * star;
        let v_star = (speed * speed - (w1 * star).powi(2)).sqrt();
        let amp = ((star - d0).powi(2) + (v_star / w2).powi(2)).sqrt();
        let t1 = (w1 * star / speed).asin() / w1;
        (t1, star, k2, amp, ((star - d0) / amp).asin())
    };
    let w2 = (k2 / m).sqrt();
    let d0 = (1.0 - k1 / k2) * d_hist;
    let d_min = (k2 - k1) / (k2 + kc) * d_hist;
    // f = k2·(δ − δ0) is zero at φ = π; the line meets the tensile line at φ = π + θ_min.
    let force_duration = t1 + (PI - phi1) / w2;
    let theta_min = ((d0 - d_min) / amp).clamp(-1.0, 1.0).asin();
    let t2 = (PI + theta_min - phi1) / w2;
    let v_min = amp * w2 * theta_min.cos();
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
        max_overlap: d0 + amp,
        max_force: k2 * amp,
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
            wall_contacts: Default::default(),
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

    /// Past δ*_max, kc = 0: e² = 1 − (1 − k1/k̂2)/χ², continuous with √(k1/k̂2) at χ = 1;
    /// the peak overlap and force follow from energy on the limit line.
    #[test]
    fn restitution_past_the_plastic_flow_limit() {
        let mut l = law(3.0, 0.0);
        l.constant_k2 = false;
        // a12 = 2, δ* = 3/2 · 0.05 · 2 = 0.15, ω1 = 1.
        let star = 0.15;
        for chi in [1.0, 1.1, 1.4, 3.0] {
            let i = impact(&l, 1.0, 1.0, chi * star);
            let e = (1.0 - (1.0 - 1.0 / 3.0) / (chi * chi)).sqrt();
            assert!((i.restitution - e).abs() < 1e-12, "χ={chi}: {i:?}");
            // ½·m·V² = ½·k1·δ*² + ½·k̂2·(A² − (δ* − δ0)²), δ0 = 0.1.
            let a2 = ((chi * star).powi(2) - star * star) / 3.0 + 0.05f64.powi(2);
            assert!((i.max_overlap - (0.1 + a2.sqrt())).abs() < 1e-12, "χ={chi}");
            assert!((i.max_force - 3.0 * a2.sqrt()).abs() < 1e-12, "χ={chi}");
        }
        // Just below the limit the growing-k2 formula gives the same e: no jump at δ*.
        let below = impact(&l, 1.0, 1.0, 0.999_999 * star);
        assert!((below.restitution - (1.0f64 / 3.0).sqrt()).abs() < 1e-6);
        // With adhesion, the energy left after the tensile line (phases 3 and 4).
        l.kc = 0.5;
        let i = impact(&l, 1.0, 1.0, 1.4 * star);
        let d_min = 2.0 / 3.5 * star;
        let (a2, d0) = (
            ((1.4 * star).powi(2) - star * star) / 3.0 + 0.05f64.powi(2),
            0.1,
        );
        let v_min2 = 3.0 * (a2 - (d0 - d_min).powi(2));
        let e = ((v_min2 - 0.5 * d_min * d_min) / (1.4 * star).powi(2)).sqrt();
        assert!((i.restitution - e).abs() < 1e-12, "{i:?} vs {e}");
    }

    #[test]
    fn clamp_form_follows_the_limit_line_past_the_plastic_flow_limit() {
        let mut l = law(3.0, 0.5);
        l.constant_k2 = false;
        // a12 = 1: δ* = 0.075, φ_f·a12 = 0.05.
        let path: Vec<(f64, f64)> = [0.05, 0.075, 0.15, 0.1, 0.05, 0.02]
            .iter()
            .map(|&d| (d, 0.0))
            .collect();
        let f = forces(&l, 0.5, &path);
        let expect = [0.05, 0.075, 0.3, 0.15, 0.0, -0.01];
        for (a, b) in f.iter().zip(expect) {
            assert!((a - b).abs() < 1e-15, "{f:?}");
        }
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

    /// On the adhesive branch the exact update puts (δ, −kc·δ) on the line of its own k2,
    /// k2(δ_max)·(δ − δ_max) + k1·δ_max = −kc·δ; the linear one on the line of the old k2. Both
    /// give the same force while unloading along −kc·δ, and differ once the contact reloads.
    #[test]
    fn the_exact_adhesive_update_lies_on_its_own_k2_line() {
        let l = LudingParams {
            constant_k2: false,
            ..law(5.0, 0.5)
        };
        let (r, a12) = (0.5, 1.0);
        let star = plastic_limit(&l, a12);
        // Load to 0.02 (< δ* = 0.0625), unload into tension to 0.002, reload to 0.004.
        let path: Vec<(f64, f64)> = [0.02, 0.01, 0.004, 0.002, 0.003, 0.004]
            .iter()
            .map(|&d| (d, 0.0))
            .collect();
        let keep = forces_with(&l, r, &path, AdhesiveUpdate::KeepK2);
        let exact = forces_with(&l, r, &path, AdhesiveUpdate::Exact);
        for k in 0..4 {
            assert!(
                (keep[k] - exact[k]).abs() < 1e-15,
                "{k}: {keep:?} {exact:?}"
            );
        }
        assert!((keep[3] + 0.5 * 0.002).abs() < 1e-15, "on −kc·δ: {keep:?}");
        // After δ = 0.002 on the tensile line, the exact δ_max solves the quadratic.
        let d = 0.002;
        let c = (l.k2_max - l.k1) / star;
        let dm = 0.5 * (d + (d * d + 4.0 * (l.k1 + l.kc) * d / c).sqrt());
        let k2 = k2(&l, dm, a12);
        assert!((k2 * (d - dm) + l.k1 * dm + l.kc * d).abs() < 1e-15);
        // Reloading follows that line: f(0.003) = k2·(0.003 − δ0), δ0 = (1 − k1/k2)·δ_max.
        let expect = k2 * (0.003 - (1.0 - l.k1 / k2) * dm);
        assert!((exact[4] - expect).abs() < 1e-15, "{exact:?} {expect}");
        assert!((exact[4] - keep[4]).abs() > 1e-5, "{exact:?} {keep:?}");
    }
}
