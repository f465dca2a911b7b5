//! The plots of cyclic cases: the stress–strain loops of every code overlaid, the engine's
//! loops with each cycle in its own colour, σ_d and ε_v against time, and the per-cycle
//! quantities (moduli, Poisson ratio, loop area, accumulated strain, coordination and fabric)
//! against the cycle number, each code in its colour; the fabric anisotropy and the coordination
//! number against time.

use super::plot::{code_curves, columns, thin, Curve, Extract, Plot};
use crate::measure::cyclic::PER_CYCLE;
use crate::outcome::CaseVerdict as Case;
use crate::series::Series;

/// σ_d = σ_a − σ_l against ε_a.
fn loop_points(s: &Series) -> Option<Vec<(f64, f64)>> {
    let (e, a, l) = (
        s.column("axial_strain")?,
        s.column("axial_stress")?,
        s.column("lateral_stress")?,
    );
    Some((0..e.len()).map(|k| (e[k], a[k] - l[k])).collect())
}

/// Each code's value of `cycle_k.<quantity>` against k.
fn per_cycle(case: &Case, quantity: &str) -> Vec<Curve> {
    let summaries = case
        .summary
        .iter()
        .map(|s| ("engine".to_string(), s))
        .chain(
            case.codes
                .iter()
                .filter_map(|c| Some((c.code.clone(), c.summary.as_ref()?))),
        );
    summaries
        .filter_map(|(code, s)| {
            let points: Vec<(f64, f64)> = (1..)
                .map_while(|k| {
                    s.measured
                        .get(&format!("cycle_{k}.{quantity}"))
                        .map(|v| (k as f64, *v))
                })
                .collect();
            (!points.is_empty()).then_some(Curve { code, points })
        })
        .collect()
}

/// The engine's loops, one curve per cycle (`engine cycle k`), cut at the cycle's times.
fn engine_cycles(case: &Case, series: &[(String, Series)]) -> Vec<Curve> {
    let Some((_, s)) = series.iter().find(|(c, _)| c == "engine") else {
        return Vec::new();
    };
    let (Some(t), Some(points)) = (s.column("t"), loop_points(s)) else {
        return Vec::new();
    };
    // The cycles' times from the case: the axial wall's profile.
    let Ok(cycles) = crate::case::load(&case.path)
        .and_then(|c| crate::case::build::build(&c))
        .map_err(|e| e.to_string())
        .and_then(|b| {
            let g = crate::measure::biaxial::BiaxialBox::of(&b.scene)?;
            crate::measure::cyclic::cycles(&b.scene, &g)
        })
    else {
        return Vec::new();
    };
    (0..cycles.cycles)
        .map(|n| {
            let t0 = cycles.ramp + f64::from(n) * cycles.period;
            let t1 = t0 + cycles.period;
            Curve {
                code: format!("engine cycle {}", n + 1),
                points: (0..t.len())
                    .filter(|&k| t[k] >= t0 - 1e-12 && t[k] <= t1 + 1e-12)
                    .map(|k| points[k])
                    .collect(),
            }
        })
        .collect()
}

/// The plots of a cyclic case.
pub(super) fn plots(case: &Case, series: &[(String, Series)], plots: &mut Vec<Plot>) {
    let curves = |f: &Extract| code_curves(series, f, false);
    plots.push((
        "loops".into(),
        "Deviator σ_a − σ_l against axial strain, every code".into(),
        "axial strain ε_a",
        "σ_a − σ_l [Pa]",
        curves(&|s| loop_points(s).map(thin)),
    ));
    plots.push((
        "engine-cycles".into(),
        "The engine's loops, one colour per cycle".into(),
        "axial strain ε_a",
        "σ_a − σ_l [Pa]",
        engine_cycles(case, series),
    ));
    plots.push((
        "deviatoric-time".into(),
        "Mohr radius q = (σ_a − σ_l)/2 against time".into(),
        "t [s]",
        "q [Pa]",
        curves(&|s| columns(s, "t", "deviatoric_stress")),
    ));
    plots.push((
        "volumetric-time".into(),
        "Volumetric strain against time (compaction: ε_v > 0)".into(),
        "t [s]",
        "ε_v",
        curves(&|s| columns(s, "t", "volumetric_strain")),
    ));
    // The fabric: every row in the engine, at the frames of positions in the other codes.
    let sampled = |column: &'static str| {
        move |s: &Series| {
            let (t, y) = (s.column("t")?, s.column(column)?);
            let points: Vec<(f64, f64)> = t
                .into_iter()
                .zip(y)
                .filter(|(_, y)| y.is_finite())
                .collect();
            (!points.is_empty()).then(|| thin(points))
        }
    };
    plots.push((
        "fabric-time".into(),
        "Fabric anisotropy a_F = F_aa − mean F_ll against time".into(),
        "t [s]",
        "a_F",
        curves(&sampled("fabric_anisotropy")),
    ));
    plots.push((
        "coordination-time".into(),
        "Coordination number against time".into(),
        "t [s]",
        "Z = 2C/N",
        curves(&sampled("coordination")),
    ));
    // A quantity no code measured (the axial ratcheting under strain control) has no plot.
    for (quantity, title, unit) in PER_CYCLE {
        let curves = per_cycle(case, quantity);
        if !curves.is_empty() {
            plots.push((
                format!("cycle-{}", quantity.replace('_', "-")),
                title.into(),
                "cycle number",
                unit,
                curves,
            ));
        }
    }
}
