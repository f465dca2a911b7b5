//! Hertz's elastic normal impact (Johnson, Contact Mechanics, 1985, §11.4; physics.md §1).
//!
//! With k = (4/3)·E*·√R*, the force is F = k·δ^{3/2} and, for an approach speed V:
//! - δ_max = (5·m*·V²/(4·k))^{2/5} = (15·m*·V²/(16·E*·√R*))^{2/5}
//! - F_max = k·δ_max^{3/2}
//! - t_c = 2·(δ_max/V)·∫₀¹ dx/√(1 − x^{5/2}) = 2·(δ_max/V)·(2/5)·B(2/5, 1/2) ≈ 2.9432·δ_max/V.

use super::gamma::beta;

/// An elastic Hertz impact.
#[derive(Clone, Copy, Debug)]
pub struct HertzImpact {
    pub effective_modulus: f64,
    pub reduced_radius: f64,
    pub reduced_mass: f64,
    pub speed: f64,
}

/// c = −2√(5/6)·β(e), β(e) = ln e/√(ln² e + π²): the factor of the damped Hertz law's
/// γ = c·√(m*·S_n) that LIGGGHTS derives from e (Tsuji et al. 1992), exact for a free contact.
pub fn liggghts_damping_factor(e: f64) -> f64 {
    let l = e.ln();
    let beta = l / (l * l + std::f64::consts::PI.powi(2)).sqrt();
    -2.0 * (5.0f64 / 6.0).sqrt() * beta
}

/// ∫₀¹ dx/√(1 − x^{5/2}) = (2/5)·B(2/5, 1/2).
pub fn duration_integral() -> f64 {
    0.4 * beta(0.4, 0.5)
}

impl HertzImpact {
    pub fn stiffness(&self) -> f64 {
        4.0 / 3.0 * self.effective_modulus * self.reduced_radius.sqrt()
    }

    pub fn max_overlap(&self) -> f64 {
        (5.0 * self.reduced_mass * self.speed.powi(2) / (4.0 * self.stiffness())).powf(0.4)
    }

    pub fn max_force(&self) -> f64 {
        self.stiffness() * self.max_overlap().powf(1.5)
    }

    pub fn contact_duration(&self) -> f64 {
        2.0 * self.max_overlap() / self.speed * duration_integral()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_published_constants_and_numbers() {
        // LAMMPS granular test doc and LIGGGHTS: t_c = 2.9432 δ_max / V.
        assert!((2.0 * duration_integral() - 2.9432).abs() < 1e-4);
        // liggghts-lammps.md §6.2: E = 5e7, ν = 0.3, 1 mm glass beads at 1 m/s.
        let m = 1.0471975511965976e-6;
        let h = HertzImpact {
            effective_modulus: 5.0e7 / (2.0 * 0.91),
            reduced_radius: 2.5e-4,
            reduced_mass: m / 2.0,
            speed: 1.0,
        };
        assert!((h.max_overlap() / 1.66433e-5 - 1.0).abs() < 1e-5);
        assert!((h.max_force() / 3.93249e-2 - 1.0).abs() < 1e-5);
        // The report's t_c = 4.89847e-5 s used the rounded constant 2.94320; the exact one is
        // 2.94327, which the LIGGGHTS run itself measured (4.89859e-5 s).
        assert!((h.contact_duration() / 4.89847e-5 - 1.0).abs() < 3e-5);
        assert!((h.contact_duration() / 4.89859e-5 - 1.0).abs() < 1e-5);
        // Energy balance: ½ m* V² = (2/5) F_max δ_max.
        let lhs = 0.5 * h.reduced_mass;
        assert!((lhs / (0.4 * h.max_force() * h.max_overlap()) - 1.0).abs() < 1e-12);
    }
}
