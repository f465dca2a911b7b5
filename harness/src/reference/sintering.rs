//! The sintering law's stiffness in time, independently of the engine: the closed form at a
//! constant target, and RK4 on the ODE itself where the target moves.
//!
//! dk/dt = ±(K − k)²/(K·t0) (+ while k < K, − while k > K), K = k(T(t)) the target at the
//! temperature of the moment. At constant K, with k(0) = k0:
//!
//!   k(t) = K + (k0 − K)/(1 + |k0 − K|·t/(K·t0))
//!
//! (1/(k − K) moves linearly in time, at ∓1/(K·t0)). [`relax_rk4`] integrates the ODE with the
//! classical fourth-order Runge–Kutta method and the target evaluated at each stage's time, so
//! it also holds across temperature ramps, where the closed form does not apply.

use engine::contact::normal::SinteringParams;

/// k(t) at constant target K from k0, time scale t0.
pub fn closed_form(k0: f64, target: f64, t: f64, time_scale: f64) -> f64 {
    target + (k0 - target) / (1.0 + (k0 - target).abs() * t / (target * time_scale))
}

/// dk/dt at stiffness k, target K.
fn rate(k: f64, target: f64, time_scale: f64) -> f64 {
    if target <= 0.0 {
        return 0.0;
    }
    let d = target - k;
    d.abs() * d / (target * time_scale)
}

/// k from t_a to t_b with target K(t), in `steps` RK4 steps.
pub fn relax_rk4(
    k: f64,
    target: impl Fn(f64) -> f64,
    time_scale: f64,
    t_a: f64,
    t_b: f64,
    steps: usize,
) -> f64 {
    let h = (t_b - t_a) / steps as f64;
    let mut k = k;
    for n in 0..steps {
        let t = t_a + n as f64 * h;
        let k1 = rate(k, target(t), time_scale);
        let k2 = rate(k + 0.5 * h * k1, target(t + 0.5 * h), time_scale);
        let k3 = rate(k + 0.5 * h * k2, target(t + 0.5 * h), time_scale);
        let k4 = rate(k + h * k3, target(t + h), time_scale);
        k += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    k
}

/// The stiffnesses (k1, k̂2, kc) of a contact at each of `times` (uniform steps Δt), given
/// whether it touches there: formed at the target of T(t − Δt/2) of its first touching sample
/// (the target of the step that brought it into contact, as the engine takes it), relaxed
/// between samples by RK4 on T(t), and forgotten when it separates. `None` where it does not
/// touch.
pub fn stiffness_along(
    p: &SinteringParams,
    times: &[f64],
    touching: &[bool],
    dt: f64,
    substeps: usize,
) -> Vec<Option<[f64; 3]>> {
    let mut k: Option<[f64; 3]> = None;
    let mut out = Vec::with_capacity(times.len());
    for (n, (&t, &touch)) in times.iter().zip(touching).enumerate() {
        if !touch {
            k = None;
            out.push(None);
            continue;
        }
        k = Some(match (k, n) {
            (Some(old), n) if n > 0 => {
                let t_prev = times[n - 1];
                let mut next = old;
                // Piece by piece between the program's points, so that no RK4 step straddles
                // a jump or a kink of T(t); at a piece's start, T just after it.
                let mut cuts = vec![t_prev];
                cuts.extend(
                    p.temperature
                        .points()
                        .iter()
                        .map(|q| q[0])
                        .filter(|&c| c > t_prev && c < t),
                );
                cuts.push(t);
                cuts.dedup();
                for w in cuts.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    for (i, slot) in next.iter_mut().enumerate() {
                        let target = |s: f64| {
                            let temperature = if s == a {
                                p.temperature.after(s)
                            } else {
                                p.temperature.at(s)
                            };
                            p.targets(temperature)[i]
                        };
                        *slot = relax_rk4(*slot, target, p.time_scale, a, b, substeps);
                    }
                }
                next
            }
            _ => p.targets(p.temperature.at(t - 0.5 * dt)),
        });
        out.push(k);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form solves the ODE: RK4 from k0 over 10·t0 for heating (k0 < K) and cooling
    /// (k0 > K), to 1e-9 relative.
    #[test]
    fn the_closed_form_solves_the_ode_for_both_signs() {
        for (k0, target) in [(0.5, 1.0), (2.0, 1.0), (1.0, 5.0), (5.0, 1.0)] {
            let t0 = 2.0;
            for t in [t0, 2.0 * t0, 10.0 * t0] {
                let rk = relax_rk4(k0, |_| target, t0, 0.0, t, 20_000);
                let exact = closed_form(k0, target, t, t0);
                assert!(
                    (rk / exact - 1.0).abs() < 1e-9,
                    "{k0}→{target} at {t}: {rk} {exact}"
                );
            }
        }
        // k0 = K/2: k(t0) = 2K/3, half the deviation left at t½ = 2·t0.
        assert!((closed_form(0.5, 1.0, 1.0, 1.0) - 2.0 / 3.0).abs() < 1e-15);
        assert!((closed_form(0.5, 1.0, 2.0, 1.0) - 0.75).abs() < 1e-15);
        // Cooling from 2K: 4/3·K at t = 2·t0 (applications.md §6.2).
        assert!((closed_form(2.0, 1.0, 2.0, 1.0) - 4.0 / 3.0).abs() < 1e-15);
    }
}
