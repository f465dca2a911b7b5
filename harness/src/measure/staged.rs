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
//! - `name.shrinkage`: the relative change of the box volume over the stage, (V_s − V_e)/V_s.
//!
//! And over the whole run, the checks, each a mean over a stage's rows (without the row it
//! starts from):
//! - `pressure_held`: the largest |⟨σ_wall − p(t)⟩|/p_max of a stress-controlled wall (p_max,
//!   the stage's largest pressure, > 0). The wall's equation of motion makes the mean force
//!   p·A − M·Δṡ/T − γ·Δs/T: the servo holds the pressure on average up to the wall's inertia
//!   and damping over the stage;
//! - `wall_stress_balance`: the largest |⟨σ_c − σ_wall⟩|, axial and lateral, relative to the
//!   stage's largest |σ_wall|; σ_c is the contact stress tensor. The two differ at any instant
//!   by the virial of the particles' accelerations, (1/V)Σm·a⊗x, whose mean over a stage that
//!   starts and ends at rest is small: the check is of quasi-static equilibrium, stage by
//!   stage, not of every instant.

use super::biaxial::{BiaxialBox, INITIAL_STRAIN};
use crate::case::build::Stage;
use crate::series::Series;
use engine::simulation::Scene;
use engine::wall::WallControl;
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

/// Least-squares slope of y against x.
fn slope(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() < 3 {
        return None;
    }
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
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
    let contact = |axis: usize| {
        series.column(
            [
                "contact_stress_xx",
                "contact_stress_yy",
                "contact_stress_zz",
            ][axis],
        )
    };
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
        // The stage's own rows.
        let tail: Vec<usize> = rows.iter().copied().filter(|&k| t[k] > t0 + eps).collect();
        let n = tail.len().max(1) as f64;
        for (w, c) in control.iter().enumerate() {
            let WallControl::Stress(c) = c else {
                continue;
            };
            let p_max = c.pressure.at(0.0).max(c.pressure.at(t1 - t0));
            if p_max <= 0.0 {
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
            let gap = (tail
                .iter()
                .map(|&k| stress[k] - c.pressure.at(t[k] - t0))
                .sum::<f64>()
                / n
                / p_max)
                .abs();
            pressure_held = Some(pressure_held.map_or(gap, |g: f64| g.max(gap)));
        }
        if let (Some(ca), Some(cl)) = (&ca, &cl) {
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

/// The stage a time belongs to: the last stage that has started (a stage's end row belongs to
/// it).
pub fn stage_at(stages: &[Stage], dt: f64, t: f64) -> usize {
    stages
        .iter()
        .rposition(|s| s.span(dt).0 < t - 1e-9 * dt)
        .unwrap_or(0)
}
