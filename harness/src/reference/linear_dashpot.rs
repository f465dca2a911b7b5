//! The damped linear oscillator m*·δ̈ = −k·δ − γ·δ̇, δ(0) = 0, δ̇(0) = V
//! (physics.md §2.2, §4.1, §4.2).
//!
//! With ω0² = k/m*, β = γ/(2m*) and ω = √(ω0² − β²) (underdamped):
//! - δ(t) = (V/ω)·e^{−βt}·sin ωt, and f_n = k·δ + γ·δ̇.
//! - Contact ending at δ = 0 (attractive forces allowed): t_c = π/ω, e = exp(−β·t_c).
//! - Contact ending at f_n = 0 (forces clamped at zero; Schwager & Pöschel, Granular Matter 9
//!   (2007) 465): t_f = [π − atan2(2βω, ω² − β²)]/ω, e = exp(−β·t_f). For β > ω0, with
//!   Ω = √(β² − ω0²): t_f = ln((β + Ω)/(β − Ω))/Ω. After t_f the bodies fly apart freely, so the
//!   overlap closes at t_f + δ(t_f)/|δ̇(t_f)|.

/// A linear spring-dashpot impact.
#[derive(Clone, Copy, Debug)]
pub struct LinearImpact {
    pub stiffness: f64,
    /// γ [kg/s].
    pub damping: f64,
    pub reduced_mass: f64,
    pub speed: f64,
}

/// γ = −2·ln e·√(m*·k)/√(π² + ln² e): the damping that gives restitution e when the contact
/// ends at δ = 0.
pub fn damping_for_restitution(stiffness: f64, reduced_mass: f64, e: f64) -> f64 {
    let l = e.ln();
    -2.0 * l * (reduced_mass * stiffness).sqrt() / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// The damping that gives restitution e when forces are clamped at zero (the contact ends at
/// f_n = 0): Schwager & Pöschel's e(γ) below, inverted by bisection over the underdamped range.
pub fn clamped_damping_for_restitution(stiffness: f64, reduced_mass: f64, e: f64) -> f64 {
    let critical = 2.0 * (reduced_mass * stiffness).sqrt();
    let e_of = |damping: f64| {
        LinearImpact {
            stiffness,
            damping,
            reduced_mass,
            speed: 1.0,
        }
        .force_zero_restitution()
    };
    let (mut lo, mut hi) = (0.0, critical * (1.0 - 1e-12));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if e_of(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl LinearImpact {
    pub fn omega0(&self) -> f64 {
        (self.stiffness / self.reduced_mass).sqrt()
    }

    /// β = γ/(2m*) [1/s].
    pub fn beta(&self) -> f64 {
        self.damping / (2.0 * self.reduced_mass)
    }

    pub fn underdamped(&self) -> bool {
        self.beta() < self.omega0()
    }

    /// ω = √(ω0² − β²), for an underdamped contact.
    pub fn omega(&self) -> f64 {
        (self.omega0().powi(2) - self.beta().powi(2)).sqrt()
    }

    pub fn overlap(&self, t: f64) -> f64 {
        let w = self.omega();
        self.speed / w * (-self.beta() * t).exp() * (w * t).sin()
    }

    pub fn overlap_rate(&self, t: f64) -> f64 {
        let (w, b) = (self.omega(), self.beta());
        self.speed * (-b * t).exp() * ((w * t).cos() - b / w * (w * t).sin())
    }

    pub fn force(&self, t: f64) -> f64 {
        self.stiffness * self.overlap(t) + self.damping * self.overlap_rate(t)
    }

    /// t_c = π/ω: the contact ends at δ = 0.
    pub fn contact_duration(&self) -> f64 {
        std::f64::consts::PI / self.omega()
    }

    /// e = exp(−β·π/ω).
    pub fn restitution(&self) -> f64 {
        (-self.beta() * self.contact_duration()).exp()
    }

    /// t_f: the first zero of f_n (Schwager & Pöschel 2007), any damping.
    pub fn force_zero_time(&self) -> f64 {
        let (b, w0) = (self.beta(), self.omega0());
        if b < w0 {
            let w = self.omega();
            (std::f64::consts::PI - (2.0 * b * w).atan2(w * w - b * b)) / w
        } else {
            let big = (b * b - w0 * w0).sqrt();
            ((b + big) / (b - big)).ln() / big
        }
    }

    /// e = exp(−β·t_f): the restitution when forces are clamped at zero.
    pub fn force_zero_restitution(&self) -> f64 {
        (-self.beta() * self.force_zero_time()).exp()
    }

    /// The time the overlap closes when forces are clamped: t_f + δ(t_f)/|δ̇(t_f)|
    /// (underdamped contacts).
    pub fn clamped_contact_duration(&self) -> f64 {
        let tf = self.force_zero_time();
        tf + self.overlap(tf) / -self.overlap_rate(tf)
    }

    /// δ_max, at tan ωt = ω/β.
    pub fn max_overlap(&self) -> f64 {
        let t = self.omega().atan2(self.beta()) / self.omega();
        self.overlap(t)
    }

    /// The largest f_n: at t = 0 (the dashpot's jump, γ·V) or at the stationary point of
    /// f_n(t) = m*·V·e^{−βt}·(a·sin ωt + b·cos ωt), a = (ω0² − 2β²)/ω, b = 2β, which lies at
    /// tan ωt = (ω·a − β·b)/(β·a + ω·b).
    pub fn max_force(&self) -> f64 {
        let (w, b0) = (self.omega(), self.beta());
        let a = (self.omega0().powi(2) - 2.0 * b0 * b0) / w;
        let b = 2.0 * b0;
        let mut theta = (w * a - b0 * b).atan2(b0 * a + w * b);
        if theta < 0.0 {
            theta += std::f64::consts::PI;
        }
        self.force(theta / w).max(self.force(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_beta(beta: f64) -> LinearImpact {
        // ω0 = 1: k = m* = 1.
        LinearImpact {
            stiffness: 1.0,
            damping: 2.0 * beta,
            reduced_mass: 1.0,
            speed: 1.0,
        }
    }

    /// physics.md §4.2, the table of classical and force-zero durations and restitutions.
    #[test]
    fn schwager_poeschel_table() {
        for (beta, tc, e, tf, ef) in [
            (0.05, 3.1455, 0.8545, 3.0454, 0.8588),
            (0.20, 3.2064, 0.5266, 2.7954, 0.5717),
            (0.50, 3.6276, 0.1630, 2.4184, 0.2984),
            (
                std::f64::consts::FRAC_1_SQRT_2,
                4.4428,
                0.0432,
                2.2214,
                0.2079,
            ),
            (0.80, 5.2360, 0.0152, 2.1450, 0.1798),
        ] {
            let c = with_beta(beta);
            assert!((c.contact_duration() - tc).abs() < 6e-4, "β={beta}");
            assert!((c.restitution() - e).abs() < 6e-5, "β={beta}");
            assert!((c.force_zero_time() - tf).abs() < 6e-4, "β={beta}");
            assert!((c.force_zero_restitution() - ef).abs() < 6e-5, "β={beta}");
        }
    }

    #[test]
    fn force_zero_restitution_is_the_speed_at_force_zero() {
        for beta in [0.05, 0.2, 0.5, 0.9] {
            let c = with_beta(beta);
            let tf = c.force_zero_time();
            assert!(c.force(tf).abs() < 1e-12);
            assert!((-c.overlap_rate(tf) - c.force_zero_restitution()).abs() < 1e-12);
        }
        // Overdamped: still a finite force-zero time, and e > 0.
        let c = with_beta(1.5);
        assert!(c.force_zero_time().is_finite() && c.force_zero_restitution() > 0.0);
    }

    #[test]
    fn restitution_round_trips_through_the_damping() {
        let m = 5.235987755982988e-7;
        for e in [0.1, 0.5, 0.9, 0.99] {
            let c = LinearImpact {
                stiffness: 1000.0,
                damping: damping_for_restitution(1000.0, m, e),
                reduced_mass: m,
                speed: 1.0,
            };
            assert!((c.restitution() - e).abs() < 1e-12);
        }
    }

    #[test]
    fn extrema_are_stationary() {
        let c = with_beta(0.2);
        let h = 1e-6;
        let t_star = c.omega().atan2(c.beta()) / c.omega();
        assert!(c.overlap_rate(t_star).abs() < 1e-12);
        let m = c.max_force();
        for k in 1..1000 {
            assert!(c.force(k as f64 * c.contact_duration() / 1000.0) <= m + h);
        }
        // Elastic: δ_max = V/ω0 and F_max = k·δ_max.
        let el = with_beta(0.0);
        assert!((el.max_overlap() - 1.0).abs() < 1e-12);
        assert!((el.max_force() - 1.0).abs() < 1e-12);
    }
}
