//! The response of a cyclic triaxial test, cycle by cycle.
//!
//! The box and its columns are those of a biaxial case ([`BiaxialBox`]): strains compression
//! positive, σ_d = σ_a − σ_l the deviator (twice the Mohr radius q of the biaxial columns). The
//! axial wall follows [`engine::wall::WallMotion::Cyclic`] (strain control) or its pressure
//! [`engine::wall::Pressure::Cyclic`] (load control): a ramp to the low point, then N cycles of
//! period T, each a loading branch (its first half, ε_a or σ_a rising) and an unloading one.
//! Times are the profile's own, so every code's rows are cut at the same instants; each
//! branch's end points are the rows nearest to them, within one row spacing (a code whose
//! last row falls short of the run's last step still has its last cycle).
//!
//! Per cycle k = 1..N (keys `cycle_k.*`):
//! - `unloading_modulus`, `reloading_modulus` [Pa]: secant slopes Δσ_d/Δε_a of the branches;
//! - `unloading_tangent`, `reloading_tangent` [Pa]: the least-squares slope of σ_d(ε_a) over
//!   the first eighth of the period of each branch (from its reversal);
//! - `poisson_ratio`: −Δε_l/Δε_a over the unloading branch (the lateral stress is held, so
//!   this is the drained ratio of the axial and the first stress-controlled lateral axis);
//! - `loop_area` [Pa = J/m³]: ∮ σ_d dε_a over the cycle (trapezoids), the energy per volume the
//!   axial load dissipates in the cycle when it closes;
//! - `accumulated_volumetric_strain`: ε_v at the cycle's end less ε_v where the cycles began
//!   (compaction positive): the ratcheting of a strain-controlled test, whose axial strain
//!   closes by construction;
//! - `accumulated_axial_strain`, under load control only (the axial wall's pressure cycles,
//!   [`engine::wall::Pressure::Cyclic`]): ε_a at the cycle's end less ε_a where the cycles
//!   began, the axial ratcheting;
//! - `coordination` Z and `fabric_anisotropy` a_F ([`super::fabric`]) at the cycle's end, and
//!   `fabric_anisotropy_peak` at the end of its loading branch. They come from the frames of
//!   positions every code dumps every [`frame_every`] steps (the engine's own contacts give
//!   the same numbers at every row), and are read at the frame nearest to each instant, so
//!   every code is sampled at the same steps.
//!
//! And the first and last cycles' values without the cycle number (`unloading_modulus_first`,
//! `unloading_modulus_last`, ...), which the cases compare across codes, and
//! `lateral_pressure` and `wall_stress_balance` as for a biaxial case, over the cycles.

use super::biaxial::{slope, wall_balance, BiaxialBox};
use crate::series::Series;
use engine::simulation::Scene;
use engine::wall::{Cycles, Pressure, WallControl, WallMotion};
use std::collections::BTreeMap;

/// The per-cycle quantities with a title and an axis label each, in the report's order.
pub const PER_CYCLE: [(&str, &str, &str); 11] = [
    (
        "unloading_modulus",
        "Secant unloading modulus per cycle",
        "E_unload [Pa]",
    ),
    (
        "reloading_modulus",
        "Secant reloading modulus per cycle",
        "E_reload [Pa]",
    ),
    (
        "unloading_tangent",
        "Tangent modulus at the start of unloading",
        "E_t,unload [Pa]",
    ),
    (
        "reloading_tangent",
        "Tangent modulus at the start of reloading",
        "E_t,reload [Pa]",
    ),
    (
        "poisson_ratio",
        "Poisson ratio of the unloading branch",
        "ν = −Δε_l/Δε_a",
    ),
    (
        "loop_area",
        "Loop area ∮(σ_a − σ_l) dε_a per cycle",
        "W [J/m³]",
    ),
    (
        "accumulated_volumetric_strain",
        "Accumulated volumetric strain at each cycle's end",
        "ε_v − ε_v(first cycle)",
    ),
    (
        "accumulated_axial_strain",
        "Accumulated axial strain at each cycle's end (load control: ratcheting)",
        "ε_a − ε_a(first cycle)",
    ),
    (
        "coordination",
        "Coordination number at each cycle's end",
        "Z = 2C/N",
    ),
    (
        "fabric_anisotropy",
        "Fabric anisotropy at each cycle's end",
        "a_F = F_aa − mean F_ll",
    ),
    (
        "fabric_anisotropy_peak",
        "Fabric anisotropy at the end of each loading branch",
        "a_F = F_aa − mean F_ll",
    ),
];

/// The steps between two frames of positions in a cyclic case whose rows are `every` steps
/// apart: a whole number of rows, about a sixteenth of the period (and `every` itself for a
/// period of fewer than 16 rows), so frames fall on rows.
pub fn frame_every(every: u64, dt: f64, period: f64) -> u64 {
    let rows = (period / (16.0 * dt * every as f64)).floor();
    every * (rows as u64).max(1)
}

/// The cycles of a cyclic scene's axial wall, of its motion or of its pressure.
pub fn cycles(scene: &Scene, geometry: &BiaxialBox) -> Result<Cycles, String> {
    match &scene.wall_controls[geometry.axial_wall] {
        WallControl::Prescribed(WallMotion::Cyclic(c)) => Ok(*c),
        WallControl::Stress(s) => match s.pressure {
            Pressure::Cyclic { cycles, .. } => Ok(cycles),
            _ => Err("the axial wall of a cyclic case is not cycled".into()),
        },
        _ => Err("the axial wall of a cyclic case is not cycled".into()),
    }
}

/// Whether the axial wall's load cycles (load control), rather than its motion.
pub fn load_controlled(scene: &Scene, geometry: &BiaxialBox) -> bool {
    scene.wall_controls[geometry.axial_wall].cycles_pressure()
}

/// The measurements of a cyclic series (see the module docs).
pub fn measure(series: &Series, scene: &Scene) -> Result<BTreeMap<String, f64>, String> {
    let geometry = BiaxialBox::of(scene)?;
    let c = cycles(scene, &geometry)?;
    let per = per_cycle(series, &c, load_controlled(scene, &geometry), scene.dt)?;
    let mut out = BTreeMap::new();
    for (k, row) in per.iter().enumerate() {
        for (name, v) in row {
            out.insert(format!("cycle_{}.{name}", k + 1), *v);
        }
    }
    if let (Some(first), Some(last)) = (per.first(), per.last()) {
        for (name, v) in first {
            out.insert(format!("{name}_first"), *v);
        }
        for (name, v) in last {
            out.insert(format!("{name}_last"), *v);
        }
    }
    balance(series, &geometry, &c, &mut out)?;
    Ok(out)
}

/// Each complete cycle's quantities; a cycle the rows do not reach is left out. Under load
/// control (`load`) also the accumulated axial strain. `dt` [s] is the time step, the rows'
/// spacing a whole number of steps.
pub fn per_cycle(
    series: &Series,
    c: &Cycles,
    load: bool,
    dt: f64,
) -> Result<Vec<BTreeMap<String, f64>>, String> {
    let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
    let (t, ea, el, ev) = (
        col("t")?,
        col("axial_strain")?,
        col("lateral_strain")?,
        col("volumetric_strain")?,
    );
    let (sa, sl) = (col("axial_stress")?, col("lateral_stress")?);
    let sd: Vec<f64> = sa.iter().zip(&sl).map(|(a, l)| a - l).collect();
    let fabric = ["coordination", "fabric_anisotropy"].map(|n| series.column(n));
    let dt_row = t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    if !(dt_row > 0.0) || dt_row > c.period / 16.0 {
        return Err(format!(
            "the rows are {dt_row:e} s apart; a cycle of {:e} s needs 16 or more (set [output] every)",
            c.period
        ));
    }
    let nearest = |time: f64| -> Option<usize> {
        let k = t.partition_point(|&x| x < time);
        let best = [k.saturating_sub(1), k.min(t.len() - 1)]
            .into_iter()
            .min_by(|&a, &b| (t[a] - time).abs().total_cmp(&(t[b] - time).abs()))?;
        ((t[best] - time).abs() <= dt_row + 1e-12 * c.period).then_some(best)
    };
    // The fabric at the frame nearest to `time`: at the same steps in every code.
    let every = ((dt_row / dt).round() as u64).max(1);
    let frame = frame_every(every, dt, c.period) as f64 * dt;
    let at_frame = |column: &[f64], time: f64| -> Option<f64> {
        let k = nearest((time / frame).round() * frame)?;
        column[k].is_finite().then_some(column[k])
    };
    let Some(start) = nearest(c.ramp) else {
        return Err("the rows do not reach the first cycle".into());
    };
    let mut out = Vec::new();
    for n in 0..c.cycles {
        let t0 = c.ramp + f64::from(n) * c.period;
        let (Some(k0), Some(km), Some(k1)) = (
            nearest(t0),
            nearest(t0 + 0.5 * c.period),
            nearest(t0 + c.period),
        ) else {
            break;
        };
        let secant = |a: usize, b: usize| (sd[b] - sd[a]) / (ea[b] - ea[a]);
        let tangent = |from: usize, to_time: f64| {
            let idx: Vec<usize> = (from..t.len())
                .take_while(|&k| t[k] <= to_time + 1e-12 * c.period)
                .collect();
            let x: Vec<f64> = idx.iter().map(|&k| ea[k]).collect();
            let y: Vec<f64> = idx.iter().map(|&k| sd[k]).collect();
            slope(&x, &y)
        };
        let mut m = BTreeMap::new();
        m.insert("unloading_modulus".to_string(), secant(k1, km));
        m.insert("reloading_modulus".to_string(), secant(k0, km));
        if let Some(s) = tangent(km, t[km] + c.period / 8.0) {
            m.insert("unloading_tangent".to_string(), s);
        }
        if let Some(s) = tangent(k0, t[k0] + c.period / 8.0) {
            m.insert("reloading_tangent".to_string(), s);
        }
        m.insert(
            "poisson_ratio".to_string(),
            -(el[k1] - el[km]) / (ea[k1] - ea[km]),
        );
        let area: f64 = (k0..k1)
            .map(|k| 0.5 * (sd[k] + sd[k + 1]) * (ea[k + 1] - ea[k]))
            .sum();
        m.insert("loop_area".to_string(), area);
        m.insert(
            "accumulated_volumetric_strain".to_string(),
            ev[k1] - ev[start],
        );
        if load {
            m.insert("accumulated_axial_strain".to_string(), ea[k1] - ea[start]);
        }
        for (column, name, time) in [
            (&fabric[0], "coordination", t0 + c.period),
            (&fabric[1], "fabric_anisotropy", t0 + c.period),
            (&fabric[1], "fabric_anisotropy_peak", t0 + 0.5 * c.period),
        ] {
            if let Some(v) = column.as_deref().and_then(|col| at_frame(col, time)) {
                m.insert(name.to_string(), v);
            }
        }
        out.push(m);
    }
    if out.is_empty() {
        return Err("the rows hold no complete cycle".into());
    }
    Ok(out)
}

/// `lateral_pressure` and `wall_stress_balance` over the rows of the cycles.
fn balance(
    series: &Series,
    g: &BiaxialBox,
    c: &Cycles,
    out: &mut BTreeMap<String, f64>,
) -> Result<(), String> {
    let t = series.column("t").ok_or("no column `t`")?;
    let rows: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= c.ramp && t[k] <= c.end())
        .collect();
    wall_balance(series, g, &rows, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use engine::wall::Wave;

    /// A synthetic linear-hysteretic response with known branches: loading at E_l, unloading
    /// at E_u, the stress continuous across reversals; ε_l = −ν·ε_a; ε_v growing
    /// by a fixed amount per cycle. The measured moduli, ratio, loop area and accumulation are
    /// the closed forms.
    #[test]
    fn cycles_of_a_synthetic_loop() {
        let c = Cycles {
            low: 1e-3,
            ramp: 0.01,
            amplitude: 5e-4,
            period: 0.02,
            cycles: 3,
            wave: Wave::Triangle,
        };
        let m = WallMotion::Cyclic(c);
        let (e_l, e_u, nu, dv) = (2.0e7, 5.0e7, 0.25, 1e-5);
        let h = 2.0 * c.amplitude;
        let mut rows = Vec::new();
        let mut s0 = e_l * c.low;
        let mut cycle = 0.0;
        for k in 0..=2000 {
            let t = k as f64 * 5e-5;
            let ea = m.displacement(t);
            let (mut sd, mut el, mut ev) = (e_l * ea, 0.0, 0.0);
            if t >= c.ramp {
                let u = ((t - c.ramp) / c.period).min(f64::from(c.cycles));
                let n = u.floor().min(f64::from(c.cycles) - 1.0);
                if n > cycle {
                    s0 += (e_l - e_u) * h;
                    cycle = n;
                }
                let f = u - n;
                sd = if f <= 0.5 {
                    s0 + e_l * (ea - c.low)
                } else {
                    s0 + e_l * h - e_u * (c.low + h - ea)
                };
                el = -nu * ea;
                ev = dv * u;
            }
            rows.push(vec![t, ea, el, ev, sd + 1e4, 1e4]);
        }
        let series = Series {
            columns: [
                "t",
                "axial_strain",
                "lateral_strain",
                "volumetric_strain",
                "axial_stress",
                "lateral_stress",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        };
        let per = per_cycle(&series, &c, false, 5e-5).unwrap();
        assert_eq!(per.len(), 3);
        assert!(!per[0].contains_key("accumulated_axial_strain"));
        // Under load control the axial strain ratchets: here by 2e-5 per cycle.
        let mut drifting = series.clone();
        for r in &mut drifting.rows {
            if r[0] >= c.ramp {
                r[1] += 2e-5 * ((r[0] - c.ramp) / c.period).min(3.0);
            }
        }
        let ratchet = per_cycle(&drifting, &c, true, 5e-5).unwrap();
        for (k, p) in ratchet.iter().enumerate() {
            let want = 2e-5 * (k + 1) as f64;
            let got = p["accumulated_axial_strain"];
            assert!((got - want).abs() < 1e-12, "cycle {k}: {got}");
        }
        // Rows that miss the last cycle's end (LIGGGHTS prints every N steps, and N need not
        // divide the run) keep that cycle, from the row next to it.
        let mut short = series.clone();
        short.rows.retain(|r| (r[0] - c.end()).abs() > 1e-9);
        assert_eq!(short.rows.len(), series.rows.len() - 1);
        assert_eq!(per_cycle(&short, &c, false, 5e-5).unwrap().len(), 3);
        let area = 0.5 * (e_u - e_l) * h * h;
        for (k, p) in per.iter().enumerate() {
            let close = |name: &str, want: f64| {
                assert!(
                    (p[name] / want - 1.0).abs() < 1e-9,
                    "cycle {k} {name}: {p:?}"
                );
            };
            close("unloading_modulus", e_u);
            close("reloading_modulus", e_l);
            close("unloading_tangent", e_u);
            close("reloading_tangent", e_l);
            close("poisson_ratio", nu);
            close("loop_area", area);
            close("accumulated_volumetric_strain", dv * (k + 1) as f64);
            assert!(!p.contains_key("fabric_anisotropy"));
        }
        // The fabric, sampled at frames only (every 25 rows, T/16; NaN between), is read at the
        // frames of the cycles' ends and mid-points: here a_F = t and Z = 4 + t.
        let mut framed = series.clone();
        framed
            .columns
            .extend(["coordination", "fabric_anisotropy"].map(String::from));
        for (k, r) in framed.rows.iter_mut().enumerate() {
            let t = r[0];
            let (z, a) = if k % 25 == 0 {
                (4.0 + t, t)
            } else {
                (f64::NAN, f64::NAN)
            };
            r.extend([z, a]);
        }
        assert_eq!(frame_every(1, 5e-5, c.period), 25);
        for (k, p) in per_cycle(&framed, &c, false, 5e-5)
            .unwrap()
            .iter()
            .enumerate()
        {
            let end = c.ramp + (k + 1) as f64 * c.period;
            assert!((p["fabric_anisotropy"] - end).abs() < 1e-12, "{p:?}");
            assert!((p["fabric_anisotropy_peak"] - (end - 0.5 * c.period)).abs() < 1e-12);
            assert!((p["coordination"] - (4.0 + end)).abs() < 1e-12);
        }
    }
}
