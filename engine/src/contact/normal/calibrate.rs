//! Dashpots calibrated so that a collision realises the restitution a case asks for.
//!
//! A dashpot's restitution depends on when the contact is taken to end. With attractive forces
//! allowed it ends at δ = 0; with the force clamped at zero (`limit_force`) it ends earlier, at
//! f_n = 0, and the bodies leave faster. The textbook formulas assume the first, so a clamped
//! contact damped by them rebounds at 0.550 for a requested 0.5 (Schwager & Pöschel, Granular
//! Matter 9 (2007) 465). The formulas here give the damping that realises e in either case.
//!
//! - **Linear**, γ = 2ζ·√(m*·k): free, e = exp(−πζ/√(1 − ζ²)), inverted in closed form;
//!   clamped, Schwager & Pöschel's e(ζ) = exp(−ζ·t_f) with
//!   t_f = [π − atan2(2ζω, ω² − ζ²)]/ω, ω = √(1 − ζ²) (ζ < 1) and
//!   t_f = ln((ζ + Ω)/(ζ − Ω))/Ω, Ω = √(ζ² − 1) (ζ > 1), inverted by bisection.
//! - **Hertz**, γ = c·√(m*·S_n), S_n = 2E*·√(R*·δ): in x = δ/δ_s, τ = t·V/δ_s with
//!   δ_s = (m*V²/K)^{2/5}, K = (4/3)E*√R*, the collision is x'' = −x^{3/2} − c·√(3/2)·x^{1/4}·x',
//!   x(0) = 0, x'(0) = 1, clamped or not: e depends on c alone, not on the speed. e(c) comes
//!   from RK4 on that equation and is inverted by bisection. LIGGGHTS's c = −2√(5/6)·β(e),
//!   β(e) = ln e/√(ln² e + π²), is exact for a free contact (e = 0.5 realises 0.4999999) and
//!   realises 0.5503 clamped, as the linear law does; the clamped c for 0.5 is 0.46607
//!   against 0.39336.
//!
//! [`RestitutionRule`] chooses between the realised e (the default) and the free-contact
//! formula whatever the clamp, which is LIGGGHTS's and LAMMPS's convention.

use serde::Deserialize;
use std::f64::consts::PI;

/// How a law's `restitution` sets its dashpot.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RestitutionRule {
    /// The dashpot that realises e, with or without `limit_force`.
    #[default]
    Realised,
    /// The free contact's formula even when the force is clamped (LIGGGHTS's and LAMMPS's
    /// convention: a clamped contact then rebounds faster, at 0.550 for a requested 0.5).
    Unclamped,
}

/// The linear damping factor c in γ = c·√(m*·k) = 2ζ·√(m*·k) for e.
pub fn linear_factor(e: f64, clamped: bool, rule: RestitutionRule) -> f64 {
    2.0 * if clamped && rule == RestitutionRule::Realised {
        linear_clamped_ratio(e)
    } else {
        linear_free_ratio(e)
    }
}

/// The Hertz damping factor c in γ = c·√(m*·S_n) for e.
pub fn hertz_damping_factor(e: f64, clamped: bool, rule: RestitutionRule) -> f64 {
    if clamped && rule == RestitutionRule::Realised {
        hertz_factor(e, true)
    } else {
        hertz_liggghts_factor(e)
    }
}

/// The restitution e' whose LIGGGHTS Hertz factor is c: β = −c/(2√(5/6)),
/// ln e' = π·β/√(1 − β²).
pub fn liggghts_restitution_of_factor(c: f64) -> f64 {
    let beta = -c / (2.0 * (5.0f64 / 6.0).sqrt());
    (PI * beta / (1.0 - beta * beta).sqrt()).exp()
}

/// ζ of a free linear contact that realises e ∈ (0, 1].
pub fn linear_free_ratio(e: f64) -> f64 {
    let l = e.ln();
    -l / (PI * PI + l * l).sqrt()
}

/// e of a clamped linear contact with damping ratio ζ ≥ 0 (Schwager & Pöschel 2007).
pub fn linear_clamped_restitution(zeta: f64) -> f64 {
    if zeta <= 0.0 {
        return 1.0;
    }
    let duration = if zeta < 1.0 {
        let w = (1.0 - zeta * zeta).sqrt();
        (PI - (2.0 * zeta * w).atan2(w * w - zeta * zeta)) / w
    } else if zeta > 1.0 {
        let big = (zeta * zeta - 1.0).sqrt();
        ((zeta + big) / (zeta - big)).ln() / big
    } else {
        // The critical limit of both branches: t_f = 2.
        2.0
    };
    (-zeta * duration).exp()
}

/// ζ of a clamped linear contact that realises e ∈ (0, 1].
pub fn linear_clamped_ratio(e: f64) -> f64 {
    decreasing_inverse(linear_clamped_restitution, e, 0.0, 1.0e6)
}

/// e of a Hertz contact with γ = c·√(m*·S_n), clamped at f_n ≥ 0 or not.
pub fn hertz_restitution(c: f64, clamped: bool) -> f64 {
    // RK4 on (x, u = x'); the elastic contact lasts τ = 3.2.
    let k = c * 1.5f64.sqrt();
    let force = |x: f64, u: f64| {
        if x <= 0.0 {
            return 0.0;
        }
        let f = x * x.sqrt() + k * x.sqrt().sqrt() * u;
        if clamped {
            f.max(0.0)
        } else {
            f
        }
    };
    let h = 2.0e-4;
    let (mut x, mut u) = (0.0f64, 1.0f64);
    for _ in 0..1_000_000 {
        let a1 = -force(x, u);
        let (x2, u2) = (x + 0.5 * h * u, u + 0.5 * h * a1);
        let a2 = -force(x2, u2);
        let (x3, u3) = (x + 0.5 * h * u2, u + 0.5 * h * a2);
        let a3 = -force(x3, u3);
        let (x4, u4) = (x + h * u3, u + h * a3);
        let a4 = -force(x4, u4);
        let (xn, un) = (
            x + h / 6.0 * (u + 2.0 * u2 + 2.0 * u3 + u4),
            u + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        );
        if xn <= 0.0 {
            return -un;
        }
        // Clamped: once the force is zero the bodies fly apart at this speed.
        if clamped && un < 0.0 && force(xn, un) == 0.0 {
            return -un;
        }
        (x, u) = (xn, un);
    }
    0.0
}

/// The Hertz damping factor c that realises e ∈ (0, 1], clamped or not.
pub fn hertz_factor(e: f64, clamped: bool) -> f64 {
    decreasing_inverse(|c| hertz_restitution(c, clamped), e, 0.0, 50.0)
}

/// LIGGGHTS's Hertz damping factor for e: c = −2√(5/6)·β(e).
pub fn hertz_liggghts_factor(e: f64) -> f64 {
    let l = e.ln();
    let beta = l / (l * l + PI.powi(2)).sqrt();
    -2.0 * (5.0f64 / 6.0).sqrt() * beta
}

/// The x in [lo, hi] where a decreasing f(x) equals `target` (bisection to round-off; `lo`
/// when target ≥ f(lo), `hi` when target ≤ f(hi)).
fn decreasing_inverse(f: impl Fn(f64) -> f64, target: f64, mut lo: f64, mut hi: f64) -> f64 {
    if target >= f(lo) {
        return lo;
    }
    // Widen the bracket geometrically from 1 while f stays above the target.
    let mut probe = 1.0f64.min(hi);
    while probe < hi && f(probe) > target {
        lo = probe;
        probe *= 2.0;
    }
    hi = probe.min(hi);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clamped_linear_contact_needs_less_damping_for_the_same_restitution() {
        // The plain formula's ζ for e = 0.5 realises 0.5503 when clamped (physics.md §4.2).
        let plain = linear_free_ratio(0.5);
        assert!((linear_clamped_restitution(plain) - 0.5503).abs() < 1e-4);
        for e in [0.1, 0.3, 0.5, 0.8, 0.95] {
            let z = linear_clamped_ratio(e);
            assert!((linear_clamped_restitution(z) - e).abs() < 1e-10, "e = {e}");
            assert!(z > linear_free_ratio(e), "e = {e}");
        }
        // Overdamped: e(ζ) keeps falling past ζ = 1 (e = 1/(4ζ²) for large ζ).
        assert!(linear_clamped_restitution(1.0 + 1e-9) < linear_clamped_restitution(0.999));
        assert!((linear_clamped_restitution(100.0) * 4.0e4 - 1.0).abs() < 1e-2);
        assert!(linear_clamped_ratio(0.05) > 1.0);
    }

    #[test]
    fn the_hertz_factor_realises_the_requested_restitution() {
        assert!((hertz_restitution(0.0, false) - 1.0).abs() < 1e-9);
        for clamped in [false, true] {
            for e in [0.3, 0.5, 0.8] {
                let c = hertz_factor(e, clamped);
                assert!(
                    (hertz_restitution(c, clamped) - e).abs() < 1e-9,
                    "{e} {clamped}"
                );
            }
        }
        // LIGGGHTS's factor is exact for a free contact and misses a clamped one.
        let l = hertz_liggghts_factor(0.5);
        let free = hertz_restitution(l, false);
        let clamped = hertz_restitution(l, true);
        assert!((free - 0.5).abs() < 1e-6, "{free}");
        assert!((clamped - 0.5503).abs() < 1e-4, "{clamped}");
        assert!((hertz_factor(0.5, true) - 0.46607).abs() < 1e-5);
        // The restitution LIGGGHTS needs for a given factor round-trips.
        for e in [0.3, 0.5, 0.9] {
            let back = liggghts_restitution_of_factor(hertz_liggghts_factor(e));
            assert!((back - e).abs() < 1e-12, "{e} {back}");
        }
    }
}
