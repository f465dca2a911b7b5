//! The Coulomb spring shared by sliding, rolling and torsion resistance.
//!
//! Each of the three is a spring ξ with stiffness k, a dashpot γ and static and dynamic Coulomb
//! limits μ_s, μ_d on a normal load f (Luding, EJECE 12 (2008) 785, §2.2–2.4; physics.md §2.3).
//! One step with relative velocity v (tangential, rolling or torsion):
//!
//! 1. the old spring is projected into the current tangent plane (onto the normal for torsion),
//!    so it follows the contact as the bodies turn, and advanced: ξ = P(ξ_old) + v·Δt;
//! 2. the trial force is f⁰ = −k·ξ − γ·v;
//! 3. stick if |f⁰| ≤ μ·f: the force is f⁰;
//! 4. otherwise slip: f = μ_d·f·f⁰/|f⁰|, and the spring is reset to what that force needs,
//!    ξ = −(f + γ·v)/k.
//!
//! In step 3, μ is μ_s for a contact that sticks and μ_d for one that is already sliding: a
//! sliding contact stays on the dynamic limit until its trial force falls below μ_d·f, and only
//! a sticking contact can hold up to μ_s. Without this memory a contact with μ_s > μ_d would
//! reload to μ_s after every slip step and drag at a force between the two limits.

use crate::contact::param::{self, ParamError};
use crate::contact::real::Real;
use nalgebra::Vector3;
use serde::Deserialize;

/// The parameters of one Coulomb spring, as a case file gives them (`[contact.tangential]`,
/// `[contact.rolling]`, `[contact.torsion]`).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CoulombParams {
    /// k [N/m].
    pub stiffness: f64,
    /// γ [kg/s].
    #[serde(default)]
    pub damping: f64,
    /// μ_s [-].
    pub mu_static: f64,
    /// μ_d [-]; μ_s when absent.
    pub mu_dynamic: Option<f64>,
}

impl CoulombParams {
    /// μ_d, defaulting to μ_s.
    pub fn mu_dynamic(&self) -> f64 {
        self.mu_dynamic.unwrap_or(self.mu_static)
    }

    /// Checks every parameter: k > 0, γ ≥ 0, 0 ≤ μ_d ≤ μ_s.
    pub fn validate(&self) -> Result<(), ParamError> {
        param::positive("stiffness", self.stiffness, "stiffness in N/m")?;
        param::non_negative("damping", self.damping, "damping in kg/s")?;
        validate_coefficients(self.mu_static, self.mu_dynamic())
    }

    /// The spring in the laws' type S.
    pub fn spring<S: Real>(&self) -> CoulombSpring<S> {
        CoulombSpring {
            stiffness: S::of(self.stiffness),
            damping: S::of(self.damping),
            mu_static: S::of(self.mu_static),
            mu_dynamic: S::of(self.mu_dynamic()),
        }
    }
}

/// 0 ≤ μ_d ≤ μ_s, with the fields `mu_static` and `mu_dynamic` named.
pub fn validate_coefficients(mu_static: f64, mu_dynamic: f64) -> Result<(), ParamError> {
    param::non_negative("mu_static", mu_static, "friction coefficient")?;
    param::non_negative("mu_dynamic", mu_dynamic, "friction coefficient")?;
    if mu_dynamic > mu_static {
        return Err(ParamError::new(
            "mu_dynamic",
            format!("expected mu_dynamic ≤ mu_static = {mu_static}, got {mu_dynamic}"),
        ));
    }
    Ok(())
}

/// The per-contact state of one Coulomb spring.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
// Real is serialisable: no further bound.
#[serde(bound = "")]
pub struct SpringState<S: Real = f64> {
    /// The spring's elongation ξ [m] (for rolling and torsion, the arc length a·θ).
    pub elongation: Vector3<S>,
    /// Whether the contact slid at the last step.
    pub sliding: bool,
}

impl<S: Real> Default for SpringState<S> {
    fn default() -> Self {
        SpringState {
            elongation: Vector3::zeros(),
            sliding: false,
        }
    }
}

/// The parameters of one Coulomb spring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoulombSpring<S: Real = f64> {
    /// k [N/m].
    pub stiffness: S,
    /// γ [kg/s].
    pub damping: S,
    /// μ_s [-].
    pub mu_static: S,
    /// μ_d [-].
    pub mu_dynamic: S,
}

impl<S: Real> CoulombSpring<S> {
    /// Advances the spring by one step of length `dt` with relative velocity `velocity`, from the
    /// elongation already projected into the current plane or axis, under the normal load
    /// `load` ≥ 0. Returns the force.
    #[inline(always)]
    pub fn update(
        &self,
        state: &mut SpringState<S>,
        projected: Vector3<S>,
        velocity: Vector3<S>,
        load: S,
        dt: S,
    ) -> Vector3<S> {
        let xi = projected + velocity * dt;
        let trial = xi * (-self.stiffness) - velocity * self.damping;
        let mu = if state.sliding {
            self.mu_dynamic
        } else {
            self.mu_static
        };
        let limit = mu * load;
        let t2 = trial.norm_squared();
        if t2 <= limit * limit {
            state.elongation = xi;
            state.sliding = false;
            trial
        } else {
            let f = trial * (self.mu_dynamic * load / t2.sqrt());
            state.elongation = -(f + velocity * self.damping) / self.stiffness;
            state.sliding = true;
            f
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    const SPRING: CoulombSpring = CoulombSpring {
        stiffness: 100.0,
        damping: 0.0,
        mu_static: 0.5,
        mu_dynamic: 0.4,
    };

    #[test]
    fn sticks_below_the_static_limit_and_slides_at_the_dynamic_one() {
        let mut s = SpringState::default();
        let v = Vec3::new(1.0e-3, 0.0, 0.0);
        // Load 1 N: stick until k·ξ = 0.5 N, i.e. ξ = 5 mm, i.e. 5 steps of 1 s.
        for step in 1..=5 {
            let f = {
                let xi = s.elongation;
                SPRING.update(&mut s, xi, v, 1.0, 1.0)
            };
            assert!(!s.sliding, "step {step}");
            assert!((f.x + 100.0 * 1.0e-3 * step as f64).abs() < 1e-12);
        }
        let f = {
            let xi = s.elongation;
            SPRING.update(&mut s, xi, v, 1.0, 1.0)
        };
        assert!(s.sliding);
        assert!((f.x + 0.4).abs() < 1e-12, "{f}");
        assert!((s.elongation.x - 0.4 / 100.0).abs() < 1e-15);
        // Sliding on: the force stays at μ_d, not μ_s.
        for _ in 0..10 {
            let f = {
                let xi = s.elongation;
                SPRING.update(&mut s, xi, v, 1.0, 1.0)
            };
            assert!((f.norm() - 0.4).abs() < 1e-12);
        }
        // Reversal: the trial force drops below μ_d·f, the contact sticks again.
        let f = {
            let xi = s.elongation;
            SPRING.update(&mut s, xi, -v, 1.0, 1.0)
        };
        assert!(!s.sliding);
        assert!((f.x + 0.3).abs() < 1e-12, "{f}");
    }

    #[test]
    fn parameters_resolve_mu_dynamic_and_are_checked() {
        let p = CoulombParams {
            stiffness: 100.0,
            damping: 0.0,
            mu_static: 0.5,
            mu_dynamic: None,
        };
        assert!(p.validate().is_ok());
        assert_eq!(p.spring::<f64>().mu_dynamic, 0.5);
        let above = CoulombParams {
            mu_dynamic: Some(0.6),
            ..p
        };
        let e = above.validate().unwrap_err();
        assert_eq!(e.field, "mu_dynamic");
        assert!(e.message.contains("mu_static = 0.5"), "{}", e.message);
        let soft = CoulombParams {
            stiffness: -1.0,
            ..p
        };
        assert_eq!(soft.validate().unwrap_err().field, "stiffness");
    }

    #[test]
    fn slip_reset_accounts_for_the_dashpot() {
        let spring = CoulombSpring {
            damping: 10.0,
            ..SPRING
        };
        let mut s = SpringState::default();
        let v = Vec3::new(0.0, 1.0, 0.0);
        let f = spring.update(&mut s, Vec3::zeros(), v, 1.0, 1.0e-3);
        assert!(s.sliding);
        assert!((f.norm() - 0.4).abs() < 1e-12);
        // −k·ξ − γ·v reproduces the force just applied.
        let back = -spring.stiffness * s.elongation - spring.damping * v;
        assert!((back - f).norm() < 1e-12);
    }
}
