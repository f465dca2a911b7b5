//! The plots of staged cases: density, stresses, stiffness and temperature against time, the
//! stress–strain curve of every driven stage, and overlays across a family of cases.

use super::input;
use super::plot::{
    code_curves, columns, line_plot, stem, thin, CaseFigures, Curve, Extract, Figure, Plot,
};
use crate::outcome::CaseVerdict as Case;
use crate::series::Series;
use std::path::Path;

/// σ_a against the axial strain since the last row before `stage` (shortening positive): that
/// stage's rows, or (`through_end`) every row from it to the end of the run.
fn axial_response(s: &Series, stage: usize, through_end: bool) -> Option<Vec<(f64, f64)>> {
    let (index, h, sa) = (
        s.column("stage")?,
        s.column("height")?,
        s.column("axial_stress")?,
    );
    let start = index.iter().position(|k| *k as usize >= stage)?;
    let k0 = start.saturating_sub(1);
    let end = if through_end {
        index.len()
    } else {
        index
            .iter()
            .position(|k| *k as usize > stage)
            .unwrap_or(index.len())
    };
    Some((k0..end).map(|i| ((h[k0] - h[i]) / h[k0], sa[i])).collect())
}

/// Whether each stage of a case drives the top wall (strain control): the stages whose
/// stress–strain response is plotted.
fn driven_stages(file: &crate::case::schema::CaseFile) -> Vec<bool> {
    file.stages
        .iter()
        .map(|s| {
            s.walls.iter().any(|(w, spec)| {
                w == "top" && matches!(spec, crate::case::schema::WallControlSpec::Strain { .. })
            })
        })
        .collect()
}

/// The plots of a staged case: density, stresses, stiffness and temperature against time, and
/// the stress–strain curve of every stage that drives the axial wall (the stage's strain of its
/// own start), each named after its stage.
pub(super) fn plots(case: &Case, series: &[(String, Series)], plots: &mut Vec<Plot>) {
    let (names, driven): (Vec<String>, Vec<bool>) = crate::case::load(&case.path)
        .map(|c| {
            let names = c.file.stages.iter().map(|s| s.name.clone()).collect();
            (names, driven_stages(&c.file))
        })
        .unwrap_or_default();
    let per_code = |f: &Extract| code_curves(series, f, true);
    plots.push((
        "solid-fraction".into(),
        "Solid fraction against time (shrinkage: it rises)".into(),
        "t [s]",
        "solid fraction",
        per_code(&|s| columns(s, "t", "solid_fraction")),
    ));
    let engine = series.iter().find(|(c, _)| c == "engine").map(|(_, s)| s);
    let named = |labels: &[(&str, &str)]| -> Vec<Curve> {
        let Some(s) = engine else { return Vec::new() };
        labels
            .iter()
            .filter_map(|(label, column)| {
                Some(Curve {
                    code: format!("engine {label}"),
                    points: thin(columns(s, "t", column)?),
                })
            })
            .collect()
    };
    plots.push((
        "stresses".into(),
        "Wall stresses against time (compression positive)".into(),
        "t [s]",
        "σ [Pa]",
        named(&[("axial", "axial_stress"), ("lateral", "lateral_stress")]),
    ));
    plots.push((
        "stiffness".into(),
        "Mean contact stiffness against time (engine)".into(),
        "t [s]",
        "k [N/m]",
        named(&[("k1", "mean_k1"), ("k̂2", "mean_k2"), ("kc", "mean_kc")]),
    ));
    if engine
        .and_then(|s| s.column("temperature"))
        .is_some_and(|t| t.iter().any(|v| *v > 0.0))
    {
        plots.push((
            "temperature".into(),
            "Temperature program".into(),
            "t [s]",
            "T [K]",
            named(&[("temperature", "temperature")]),
        ));
    }
    plots.push((
        "coordination".into(),
        "Coordination number against time (engine)".into(),
        "t [s]",
        "Z = 2C/N",
        named(&[("coordination", "coordination")]),
    ));
    // σ_a against the stage's own strain: one plot per driven stage, one curve per code.
    for (k, name) in names.iter().enumerate() {
        if !driven.get(k).copied().unwrap_or(false) {
            continue;
        }
        let curves = series
            .iter()
            .filter_map(|(code, s)| {
                Some(Curve {
                    code: code.clone(),
                    points: axial_response(s, k, false)?,
                })
            })
            .collect();
        plots.push((
            format!("stress-strain-{}", stem(name)),
            format!(
                "Axial stress against the strain of stage `{name}` (shortening positive, tension < 0)"
            ),
            "stage axial strain",
            "σ_a [Pa]",
            curves,
        ));
    }
}

/// Comparison figures across staged cases of one family: the cases whose names share all but
/// their last `-part` (`staged/healing-2d-none`, `-early`, `-late`), two or more of them. One
/// plot per family: the engine's σ_a against the axial strain since the start of each case's
/// first driven stage (the top wall strain-controlled), one curve per case.
pub fn family_figures(cases: &[Case], plots_dir: &Path) -> Result<Vec<CaseFigures>, String> {
    let mut families: std::collections::BTreeMap<String, Vec<&Case>> = Default::default();
    for c in cases {
        if c.kind != Some(crate::case::CaseKind::Staged) {
            continue;
        }
        if let Some((family, _)) = c.name.rsplit_once('-') {
            families.entry(family.to_string()).or_default().push(c);
        }
    }
    let mut out = Vec::new();
    for (family, members) in families.into_iter().filter(|(_, m)| m.len() >= 2) {
        let mut curves = Vec::new();
        for c in &members {
            let Some(s) = input::series(c, "engine") else {
                continue;
            };
            let Ok(file) = crate::case::load(&c.path) else {
                continue;
            };
            let Some(first) = driven_stages(&file.file).iter().position(|d| *d) else {
                continue;
            };
            let Some(points) = axial_response(&s, first, true) else {
                continue;
            };
            let label = c.name.rsplit_once('-').map_or(c.name.as_str(), |(_, l)| l);
            curves.push(Curve {
                code: format!("engine {label}"),
                points: thin(points),
            });
        }
        if curves.len() < 2 {
            continue;
        }
        let name = format!("{}-compared.svg", stem(&family));
        let title = format!(
            "{family}-*: axial stress against the strain since the first driven stage (engine)"
        );
        line_plot(
            &plots_dir.join(&name),
            &title,
            "axial strain since the first driven stage",
            "σ_a [Pa]",
            &curves,
        )?;
        out.push(CaseFigures {
            case: format!("{family}-* compared"),
            figures: vec![Figure {
                file: format!("plots/{name}"),
                caption: title,
            }],
        });
    }
    Ok(out)
}
