//! The response of a staged box: each stage's end state, and the stress–strain response of the
//! stages that drive the axial wall.
//!
//! The box is that of a biaxial case ([`BiaxialBox`]) with fixed roles: the axial wall is the
//! upper z wall, the lateral wall the upper x wall. Stresses are compressive positive (tension
//! negative), σ = −F·n/A; a stage's strain is of its own start, ε = (H_s − H)/H_s (shortening
//! positive). Per stage `name`:
//! - `name.solid_fraction`, `name.axial_stress`, `name.lateral_stress`, `name.coordination`:
//!   at the stage's end;
//! - `name.axial_strain`: the stage's strain at its end;
//! - where the axial wall is strain-controlled: `name.strength` [Pa], the largest stress in the
//!   direction of loading (compressive stress in compression, tensile in tension, both
//!   positive), `name.strain_at_peak` (|ε| there) and `name.initial_modulus` [Pa], the slope
//!   dσ/dε over |ε| ≤ [`INITIAL_STRAIN`] from the stage's start;
//! - `name.shrinkage`: the relative change of the box volume over the stage, (V_s − V_e)/V_s;
//! - a vibration stage (`vibration = true`, the top wall stress-controlled at a new load):
//!   `name.frequency` [Hz] and `name.damping_ratio` of the top wall's free oscillation about
//!   its new rest ([`ring_down`]): the sample's stiffness and dissipation against the wall's
//!   mass, including the wall's own dashpot.
//!
//! And over the whole run, the checks, each a mean over a stage's rows (without the row it
//! starts from):
//! - `pressure_held`: the largest |⟨σ_wall⟩/p − 1| of a stress-controlled wall over the part of
//!   its stage where its pressure p > 0 holds (after a ramp). The wall's equation of motion makes
//!   the mean force p·A − M·Δṡ/T − γ·Δs/T: the servo holds the pressure on average up to the
//!   wall's inertia and damping. (Along a ramp the packing cannot follow at once: a sample
//!   released from 100 kPa in 5 ms lags the falling pressure by 4 % of it, a dynamic response,
//!   not a servo error.)
//! - `wall_stress_balance`: the largest |⟨σ_c − σ_wall⟩|, axial and lateral, relative to the
//!   stage's largest |σ_wall|; σ_c is the contact stress tensor. The two differ at any instant
//!   by the virial of the particles' accelerations, (1/V)Σm·a⊗x, whose mean over a stage that
//!   starts and ends at rest is small: the check is of quasi-static equilibrium, stage by
//!   stage, not of every instant (and not of a vibration stage).

use super::biaxial::{self, slope, BiaxialBox, INITIAL_STRAIN};
use crate::case::build::Stage;
use crate::series::Series;
use engine::simulation::Scene;
use engine::wall::{Pressure, WallControl};
use std::collections::BTreeMap;

/// The further columns the engine writes for a staged case.
pub const STAGED_COLUMNS: [&str; 6] = [
    "stage",
    "solid_fraction",
    "temperature",
    "mean_k1",
    "mean_k2",
    "mean_kc",
];

/// The box of a staged scene: the upper z wall is the axial one, the upper x wall the lateral.
pub fn staged_box(scene: &Scene) -> Result<BiaxialBox, String> {
    let two_d = scene.dimension == engine::dimension::Dimension::Two;
    let walls = &scene.walls;
    let mut pairs = [None; 3];
    for (a, pair) in pairs.iter_mut().enumerate() {
        let find = |sign: f64| {
            walls
                .iter()
                .position(|w| w.axis() == Some(a) && w.normal[a] * sign > 0.0)
        };
        if let (Some(lo), Some(hi)) = (find(1.0), find(-1.0)) {
            *pair = Some([lo, hi]);
        }
    }
    for (a, pair) in pairs.iter().enumerate() {
        if pair.is_none() && !(two_d && a == 1) {
            return Err(format!("the box has no pair of walls across axis {a}"));
        }
    }
    let upper = |a: usize| pairs[a].map(|p| p[1]).ok_or("the box has no upper wall");
    Ok(BiaxialBox {
        two_d,
        pairs,
        axial_axis: 2,
        lateral_axis: 0,
        axial_wall: upper(2)?,
        lateral_wall: upper(0)?,
        pressure: 0.0,
    })
}

/// The particles' volume [m³] (area per unit thickness in 2D).
pub fn solid_volume(scene: &Scene) -> f64 {
    let two_d = scene.dimension == engine::dimension::Dimension::Two;
    scene
        .particles
        .radius
        .iter()
        .map(|r| {
            if two_d {
                std::f64::consts::PI * r * r
            } else {
                4.0 / 3.0 * std::f64::consts::PI * r * r * r
            }
        })
        .sum()
}

/// The controls of each stage, index by index (the first stage's are the scene's).
fn stage_controls(scene: &Scene, stages: &[Stage]) -> Vec<Vec<WallControl>> {
    let mut out = vec![scene.wall_controls.clone()];
    for s in stages.iter().skip(1) {
        let c = scene
            .wall_stages
            .iter()
            .find(|w| w.start_step == s.start_step)
            .map(|w| w.controls.clone())
            .unwrap_or_default();
        out.push(c);
    }
    for c in &mut out {
        c.resize(scene.walls.len(), WallControl::Fixed);
    }
    out
}

/// The measurements of a staged series (see the module docs).
pub fn measure(
    series: &Series,
    scene: &Scene,
    stages: &[Stage],
) -> Result<BTreeMap<String, f64>, String> {
    let geometry = staged_box(scene)?;
    let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
    let t = col("t")?;
    let (width, depth, height) = (col("width")?, col("depth")?, col("height")?);
    let (sa, sl) = (col("axial_stress")?, col("lateral_stress")?);
    let contact = |axis: usize| series.column(biaxial::contact_stress_column(axis));
    let (ca, cl) = (contact(geometry.axial_axis), contact(geometry.lateral_axis));
    let coordination = series.column("coordination");
    let solid = solid_volume(scene);
    let volume = |k: usize| width[k] * depth[k] * height[k];
    let controls = stage_controls(scene, stages);
    let dt = scene.dt;
    let mut out = BTreeMap::new();
    let mut pressure_held: Option<f64> = None;
    let mut balance: Option<f64> = None;
    for (s, control) in stages.iter().zip(&controls) {
        let (t0, t1) = s.span(dt);
        let eps = 1e-9 * dt;
        // The stage's rows, with the one at its start (the state it starts from).
        let rows: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= t0 - eps && t[k] <= t1 + eps)
            .collect();
        let (Some(&first), Some(&last)) = (rows.first(), rows.last()) else {
            return Err(format!("no rows in stage `{}`", s.name));
        };
        let name = |q: &str| format!("{}.{q}", s.name);
        out.insert(name("solid_fraction"), solid / volume(last));
        out.insert(name("axial_stress"), sa[last]);
        out.insert(name("lateral_stress"), sl[last]);
        if let Some(c) = &coordination {
            out.insert(name("coordination"), c[last]);
        }
        let strain = |k: usize| (height[first] - height[k]) / height[first];
        out.insert(name("axial_strain"), strain(last));
        out.insert(
            name("shrinkage"),
            (volume(first) - volume(last)) / volume(first),
        );
        if let WallControl::Prescribed(m) = &control[geometry.axial_wall] {
            // s > 0 moves the wall into the packing: compression.
            let sign = if m.displacement(f64::MAX) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let (k_peak, peak) = rows.iter().fold((first, f64::NEG_INFINITY), |m, &k| {
                if sign * sa[k] > m.1 {
                    (k, sign * sa[k])
                } else {
                    m
                }
            });
            out.insert(name("strength"), peak);
            out.insert(name("strain_at_peak"), strain(k_peak).abs());
            let early: Vec<usize> = rows
                .iter()
                .copied()
                .filter(|&k| strain(k).abs() <= INITIAL_STRAIN)
                .collect();
            let x: Vec<f64> = early.iter().map(|&k| strain(k)).collect();
            let y: Vec<f64> = early.iter().map(|&k| sa[k]).collect();
            if let Some(e) = slope(&x, &y) {
                out.insert(name("initial_modulus"), e);
            }
        }
        if s.vibration {
            let (tt, hh): (Vec<f64>, Vec<f64>) = rows.iter().map(|&k| (t[k], height[k])).unzip();
            if let Some((f, zeta)) = ring_down(&tt, &hh) {
                out.insert(name("frequency"), f);
                out.insert(name("damping_ratio"), zeta);
            }
        }
        // The stage's own rows.
        let tail: Vec<usize> = rows.iter().copied().filter(|&k| t[k] > t0 + eps).collect();
        let n = tail.len().max(1) as f64;
        for (w, c) in control.iter().enumerate() {
            let WallControl::Stress(c) = c else {
                continue;
            };
            let (held_from, p) = match c.pressure {
                Pressure::Constant(p) => (0.0, p),
                Pressure::Ramp { to, duration, .. } => (duration, to),
                // A cycled pressure is never held.
                Pressure::Cyclic { .. } => continue,
            };
            let held: Vec<usize> = tail
                .iter()
                .copied()
                .filter(|&k| t[k] - t0 >= held_from - eps)
                .collect();
            if p <= 0.0 || held.is_empty() {
                continue;
            }
            // The walls with a stress column: the axial and the lateral one.
            let stress = if w == geometry.axial_wall {
                &sa
            } else if w == geometry.lateral_wall {
                &sl
            } else {
                continue;
            };
            let mean = held.iter().map(|&k| stress[k]).sum::<f64>() / held.len() as f64;
            let gap = (mean / p - 1.0).abs();
            pressure_held = Some(pressure_held.map_or(gap, |g: f64| g.max(gap)));
        }
        // A vibration stage is dynamic by design: no quasi-static balance to check.
        if let (Some(ca), Some(cl), false) = (&ca, &cl, s.vibration) {
            let scale = rows
                .iter()
                .map(|&k| sa[k].abs().max(sl[k].abs()))
                .fold(0.0, f64::max);
            if scale > 0.0 {
                let diff = |c: &[f64], w: &[f64]| {
                    (tail.iter().map(|&k| c[k] - w[k]).sum::<f64>() / n).abs() / scale
                };
                let gap = diff(ca, &sa).max(diff(cl, &sl));
                balance = Some(balance.map_or(gap, |b: f64| b.max(gap)));
            }
        }
    }
    if let Some(g) = pressure_held {
        out.insert("pressure_held".into(), g);
    }
    if let Some(b) = balance {
        out.insert("wall_stress_balance".into(), b);
    }
    Ok(out)
}

/// The free oscillation of a wall after a load step (a stage with `vibration = true`): its
/// damped frequency f_d [Hz] and damping ratio ζ, from the extrema of x(t).
///
/// The extrema of x_∞ + A·e^(−ζω_n·t)·cos(ω_d·t + φ) are T_d/2 apart and alternate in sign
/// about x_∞; the swings between successive extrema, s_k = |x_{k+1} − x_k|, fall by
/// exp(−ζω_n·T_d/2) each, whatever x_∞ is. So the logarithmic decrement per period is
/// δ = 2·⟨ln(s_k/s_{k+1})⟩ and ζ = δ/√(4π² + δ²); T_d is twice the mean spacing of the extrema.
/// Each extremum is refined by a parabola through its three samples; swings are used while
/// they exceed 5 % of the first (below, the packing's own noise); at least three are needed.
/// A slow drift of the rest (a sample still creeping from the stage before) is taken out
/// first: the least-squares line through x(t) over the stage's second half.
pub fn ring_down(t: &[f64], x: &[f64]) -> Option<(f64, f64)> {
    let n = x.len();
    if n < 8 || t.len() != n {
        return None;
    }
    let drift = slope(&t[n / 2..], &x[n / 2..]).unwrap_or(0.0);
    let x: Vec<f64> = t.iter().zip(x).map(|(t, x)| x - drift * t).collect();
    // Alternating extrema (time, value, +1 for a maximum, −1 for a minimum).
    let mut extrema: Vec<(f64, f64, f64)> = Vec::new();
    for k in 1..n - 1 {
        let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
        let kind = if b > a && b >= c {
            1.0
        } else if b < a && b <= c {
            -1.0
        } else {
            continue;
        };
        let curvature = a - 2.0 * b + c;
        let offset = if curvature != 0.0 {
            0.5 * (a - c) / curvature
        } else {
            0.0
        };
        let value = b - 0.25 * (a - c) * offset;
        let time = t[k] + offset * (t[k + 1] - t[k]);
        match extrema.last_mut() {
            // Two maxima (or minima) in a row: keep the more extreme.
            Some(last) if last.2 == kind => {
                if kind * value > kind * last.1 {
                    *last = (time, value, kind);
                }
            }
            _ => extrema.push((time, value, kind)),
        }
    }
    let swings: Vec<(f64, f64)> = extrema
        .windows(2)
        .map(|w| (w[1].0, (w[1].1 - w[0].1).abs()))
        .collect();
    let first = swings.first()?.1;
    let used: Vec<(f64, f64)> = swings
        .into_iter()
        .take_while(|s| s.1 > 0.05 * first)
        .collect();
    if used.len() < 3 {
        return None;
    }
    let m = (used.len() - 1) as f64;
    let half_period = (used[used.len() - 1].0 - used[0].0) / m;
    let decrement = 2.0 * used.windows(2).map(|w| (w[0].1 / w[1].1).ln()).sum::<f64>() / m;
    let zeta = decrement / (4.0 * std::f64::consts::PI.powi(2) + decrement * decrement).sqrt();
    Some((1.0 / (2.0 * half_period), zeta))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator's free response x = x_∞ + A·e^(−ζω_n·t)·cos(ω_d·t) gives back its f_d
    /// and ζ, for light and for stronger damping.
    #[test]
    fn ring_down_of_a_damped_oscillator() {
        for (f_d, zeta) in [(50.0, 0.02), (120.0, 0.15)] {
            let omega_d = 2.0 * std::f64::consts::PI * f_d;
            let omega_n = omega_d / (1.0f64 - zeta * zeta).sqrt();
            let (t, x): (Vec<f64>, Vec<f64>) = (0..20_000)
                .map(|k| {
                    let t = k as f64 * 2e-5;
                    let x = 0.03 + 1e-5 * (-zeta * omega_n * t).exp() * (omega_d * t).cos();
                    (t, x)
                })
                .unzip();
            let (f, z) = ring_down(&t, &x).unwrap();
            assert!((f / f_d - 1.0).abs() < 1e-4, "{f} against {f_d}");
            assert!((z / zeta - 1.0).abs() < 1e-3, "{z} against {zeta}");
            // The same on a rest that drifts by 2e-5 m/s (several amplitudes over the record).
            let drifting: Vec<f64> = t.iter().zip(&x).map(|(t, x)| x + 2e-5 * t).collect();
            let (f, z) = ring_down(&t, &drifting).unwrap();
            assert!((f / f_d - 1.0).abs() < 1e-3, "drifting: {f} against {f_d}");
            assert!(
                (z / zeta - 1.0).abs() < 1e-2,
                "drifting: {z} against {zeta}"
            );
        }
        // No oscillation, no measure.
        let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
        assert_eq!(ring_down(&t, &vec![1.0; 100]), None);
    }
}
