//! A high-accuracy solution of a two-body normal impact m*·δ̈ = −f_n(δ, δ̇), δ(0) = 0,
//! δ̇(0) = V, for laws without a closed form.
//!
//! Classical fourth-order Runge–Kutta with a fixed step h (a few hundred thousand steps per
//! contact, so the error is far below any tolerance used). Crossings of δ = 0 and f_n = 0 are
//! located by linear interpolation within one step of size h. With `clamp`, f_n is replaced by
//! max(f_n, 0), as LIGGGHTS `limitForce` and LAMMPS `limit_damping` do.

/// The quantities of one impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactSolution {
    pub restitution: f64,
    /// Until δ returns to zero.
    pub contact_duration: f64,
    /// Until f_n first reaches zero.
    pub force_duration: f64,
    pub max_overlap: f64,
    pub max_force: f64,
}

/// Integrates one impact with `steps` RK4 steps per `time_scale` (an estimate of the contact
/// duration).
pub fn solve(
    reduced_mass: f64,
    speed: f64,
    force: impl Fn(f64, f64) -> f64,
    clamp: bool,
    time_scale: f64,
    steps: usize,
) -> ImpactSolution {
    // δ = 0 counts as touching: a dashpot acts from the first instant (f_n(0⁺) = γ·V).
    let f = |d: f64, u: f64| {
        if d < 0.0 {
            return 0.0;
        }
        let v = force(d, u);
        if clamp {
            v.max(0.0)
        } else {
            v
        }
    };
    let h = time_scale / steps as f64;
    let accel = |d: f64, u: f64| -f(d, u) / reduced_mass;
    let (mut t, mut d, mut u) = (0.0, 0.0, speed);
    let (mut max_overlap, mut max_force) = (0.0f64, f64::NEG_INFINITY);
    let mut force_duration = None;
    let mut prev_force = f64::NAN;
    // Evaluate the force just inside the contact for the start value.
    let start_force = force(f64::MIN_POSITIVE, speed);
    max_force = max_force.max(if clamp {
        start_force.max(0.0)
    } else {
        start_force
    });
    for _ in 0..100 * steps {
        let k1 = (u, accel(d, u));
        let k2 = (
            u + 0.5 * h * k1.1,
            accel(d + 0.5 * h * k1.0, u + 0.5 * h * k1.1),
        );
        let k3 = (
            u + 0.5 * h * k2.1,
            accel(d + 0.5 * h * k2.0, u + 0.5 * h * k2.1),
        );
        let k4 = (u + h * k3.1, accel(d + h * k3.0, u + h * k3.1));
        let d1 = d + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        let u1 = u + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        let t1 = t + h;
        if d1 <= 0.0 {
            let frac = d / (d - d1);
            let tc = t + frac * h;
            let u_end = u + frac * (u1 - u);
            return ImpactSolution {
                restitution: -u_end / speed,
                contact_duration: tc,
                force_duration: force_duration.unwrap_or(tc),
                max_overlap,
                max_force,
            };
        }
        let raw = force(d1, u1);
        if force_duration.is_none() && raw <= 0.0 {
            force_duration = Some(if prev_force.is_finite() {
                t + h * prev_force / (prev_force - raw)
            } else {
                t1
            });
        }
        prev_force = raw;
        max_overlap = max_overlap.max(d1);
        max_force = max_force.max(f(d1, u1));
        t = t1;
        d = d1;
        u = u1;
    }
    panic!("the reference impact did not end within 100 time scales");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::linear_dashpot::LinearImpact;

    /// The ODE solver reproduces the closed forms of the linear dashpot, free and clamped.
    #[test]
    fn agrees_with_the_linear_closed_forms() {
        let c = LinearImpact {
            stiffness: 1000.0,
            damping: 9.86e-3,
            reduced_mass: 5.236e-7,
            speed: 1.0,
        };
        let law = |d: f64, u: f64| c.stiffness * d + c.damping * u;
        let free = solve(
            c.reduced_mass,
            1.0,
            law,
            false,
            c.contact_duration(),
            200_000,
        );
        assert!((free.restitution / c.restitution() - 1.0).abs() < 1e-8);
        assert!((free.contact_duration / c.contact_duration() - 1.0).abs() < 1e-8);
        assert!((free.force_duration / c.force_zero_time() - 1.0).abs() < 1e-8);
        assert!((free.max_overlap / c.max_overlap() - 1.0).abs() < 1e-8);
        assert!((free.max_force / c.max_force() - 1.0).abs() < 1e-8);
        let clamped = solve(
            c.reduced_mass,
            1.0,
            law,
            true,
            c.contact_duration(),
            200_000,
        );
        assert!((clamped.restitution / c.force_zero_restitution() - 1.0).abs() < 1e-8);
        assert!((clamped.force_duration / c.force_zero_time() - 1.0).abs() < 1e-8);
        assert!((clamped.contact_duration / c.clamped_contact_duration() - 1.0).abs() < 1e-8);
    }
}
