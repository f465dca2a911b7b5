//! The figures of a pile case:
//! - the resistance against depth: each code's force averaged over depth bins one particle
//!   diameter wide ([`crate::measure::pile::bins`]), with the engine's fitted line
//!   F = F₀ + K·z in grey over the fitted range;
//! - the work done on the bed, W(z) = ∫F dz, on which the codes are compared;
//! - the displaced bed of each code that wrote particle frames (the engine, LIGGGHTS): the
//!   spheres of the mid slab |y − W/2| < d in the x–z plane, one panel per frame after the
//!   first, coloured by their displacement since the first frame on a log scale from d/100
//!   (light) to d (dark), with the pile's outline at that frame's depth.
//!
//! Across cases, [`friction_figures`] draws a friction sweep: the pile cases whose names differ
//! only in a last `-mu<digits>` (the same bed and pile, μ = 0.<digits>) as κ = K/(ρ_b g A)
//! against μ, one line per code.

use super::plot::{stem, tick, CaseFigures, Curve, Figure, Plot};
use crate::case::schema::{PileSpec, Tip};
use crate::measure::pile::{self, Setup};
use crate::outcome::CaseVerdict as Case;
use crate::particles::Row;
use crate::series::Series;
use std::collections::HashMap;
use std::fmt::Write;
use std::path::Path;

/// The name (and legend) of the fitted line.
pub const FIT: &str = "engine fit";

/// The codes whose frames are drawn, in this order.
const FRAME_CODES: [&str; 2] = ["engine", "liggghts"];

/// One panel's width in pixels.
const PANEL: f64 = 170.0;

/// What the figures need of a case: its pile, its measure's setup, the tip's height at t = 0
/// and the particles' radii (in id order).
struct Pile {
    spec: PileSpec,
    setup: Setup,
    tip_z: f64,
    radius: Vec<f64>,
}

fn pile_of(case: &Case) -> Option<Pile> {
    let file = crate::case::load(&case.path).ok()?;
    let built = crate::case::build::build(&file).ok()?;
    let spec = file.file.pile.clone()?;
    let setup = Setup::of(&file, &built.scene).ok()?;
    let p = &built.scene.particles;
    let rows = crate::case::pile::rows(p);
    let tip_z = crate::case::pile::surface(&rows, spec.width) + spec.start;
    Some(Pile {
        spec,
        setup,
        tip_z,
        radius: p.radius.clone(),
    })
}

/// A pile case's plots and its displaced-bed pictures.
pub(super) fn figures(
    case: &Case,
    series: &[(String, Series)],
    plots_dir: &Path,
    plots: &mut Vec<Plot>,
    out: &mut CaseFigures,
) -> Result<(), String> {
    self::plots(case, series, plots);
    out.figures.extend(snapshots(case, plots_dir)?);
    Ok(())
}

/// The force and work plots.
fn plots(case: &Case, series: &[(String, Series)], plots: &mut Vec<Plot>) {
    let Some(p) = pile_of(case) else { return };
    let shallow = Setup {
        fit_from: 0.0,
        ..p.setup
    };
    let mm = |points: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        points.into_iter().map(|(z, f)| (z * 1e3, f)).collect()
    };
    let mut force: Vec<Curve> = series
        .iter()
        .filter_map(|(code, s)| {
            Some(Curve {
                code: code.clone(),
                points: mm(pile::bins(s, &shallow)?),
            })
        })
        .collect();
    if let Some((_, s)) = series.iter().find(|(c, _)| c == "engine") {
        if let Some((a, b, _, deepest)) = pile::fit(s, &p.setup) {
            let from = p.setup.fit_from;
            force.push(Curve {
                code: FIT.into(),
                points: mm(vec![(from, a + b * from), (deepest, a + b * deepest)]),
            });
        }
    }
    plots.push((
        "force".into(),
        "Resistance in depth bins of one diameter; grey: engine fit".into(),
        "tip depth [mm]",
        "force on the pile [N]",
        force,
    ));
    let work: Vec<Curve> = series
        .iter()
        .filter_map(|(code, s)| {
            let w = pile::with_work(s, p.spec.speed)?;
            let points = w
                .rows
                .iter()
                .map(|r| ((p.spec.speed * r[0] - p.spec.start) * 1e3, r[1] * 1e6))
                .collect();
            Some(Curve {
                code: code.clone(),
                points: super::plot::thin(points),
            })
        })
        .collect();
    plots.push((
        "work".into(),
        "Work done on the bed, W = ∫F dz".into(),
        "tip depth [mm]",
        "work [µJ]",
        work,
    ));
}

/// κ of each code in a case, from its summaries.
fn kappas(case: &Case) -> Vec<(String, f64)> {
    let mut codes = vec!["engine".to_string()];
    codes.extend(case.codes.iter().map(|r| r.code.clone()));
    codes
        .into_iter()
        .filter_map(|code| {
            let path = case.out_dir.join(&code).join("summary.json");
            let text = std::fs::read_to_string(path).ok()?;
            let v: serde_json::Value = serde_json::from_str(&text).ok()?;
            Some((code, v.get("kappa")?.as_f64()?))
        })
        .collect()
}

/// The figures of every friction sweep among a run's cases.
pub fn friction_figures(cases: &[Case], plots_dir: &Path) -> Result<Vec<CaseFigures>, String> {
    let mut sweeps: std::collections::BTreeMap<String, Vec<(String, f64, f64)>> =
        Default::default();
    for c in cases
        .iter()
        .filter(|c| c.kind == Some(crate::case::CaseKind::Pile))
    {
        let Some((family, tail)) = c.name.rsplit_once("-mu") else {
            continue;
        };
        if tail.is_empty() || !tail.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let Ok(file) = crate::case::load(&c.path) else {
            continue;
        };
        use engine::contact::select::TangentialModel;
        let mu = match file.file.contact.tangential {
            Some(TangentialModel::Sliding(p)) => p.mu_static,
            Some(TangentialModel::Mindlin(p)) => p.mu_static,
            _ => continue,
        };
        let points = sweeps.entry(family.to_string()).or_default();
        for (code, kappa) in kappas(c) {
            points.push((code, mu, kappa));
        }
    }
    let mut out = Vec::new();
    for (family, points) in sweeps {
        let codes = super::silo::engine_first(points.iter().map(|p| &p.0));
        let curves: Vec<Curve> = codes
            .iter()
            .map(|code| {
                let mut pts: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| &p.0 == code)
                    .map(|p| (p.1, p.2))
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                Curve {
                    code: code.clone(),
                    points: pts,
                }
            })
            .filter(|c| c.points.len() >= 2)
            .collect();
        if curves.is_empty() {
            continue;
        }
        let name = format!("{}-friction.svg", stem(&family));
        let listed: Vec<String> = curves
            .iter()
            .map(|c| {
                let values: Vec<String> = c
                    .points
                    .iter()
                    .map(|(mu, k)| {
                        format!("{} at μ = {}", tick((k * 10.0).round() / 10.0), tick(*mu))
                    })
                    .collect();
                format!("{}: {}", c.code, values.join(", "))
            })
            .collect();
        let caption = format!(
            "{family}-mu*: κ = K/(ρ_b g A), the resistance slope over the pile's hydrostatic weight gradient, against the friction coefficient ({})",
            listed.join("; ")
        );
        super::plot::line_plot(
            &plots_dir.join(&name),
            &format!("{family}-mu*: resistance slope against friction"),
            "μ (between spheres and against the walls)",
            "κ = K/(ρ_b g A)",
            &curves,
        )?;
        out.push(super::silo::sweep_figure(
            format!("{family}-mu* friction sweep"),
            &name,
            caption,
        ));
    }
    Ok(out)
}

/// The displaced-bed pictures of every code that wrote frames.
fn snapshots(case: &Case, plots_dir: &Path) -> Result<Vec<Figure>, String> {
    let Some(p) = pile_of(case) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for code in FRAME_CODES {
        let path = case.out_dir.join(code).join(crate::particles::FILE);
        let Ok(rows) = crate::particles::read(&path) else {
            continue;
        };
        let name = format!("{}-bed-{code}.svg", stem(&case.name));
        let d = p.setup.bin;
        let caption = format!(
            "{}, {code}: the mid slab |y − W/2| < d coloured by displacement since t = 0, log scale, {} mm (light) to {} mm (dark)",
            case.name,
            tick(d / 1e2 * 1e3),
            tick(d * 1e3)
        );
        let text = svg(&p, &rows, &caption);
        std::fs::write(plots_dir.join(&name), text).map_err(|e| format!("{name}: {e}"))?;
        out.push(Figure {
            file: format!("plots/{name}"),
            caption,
        });
    }
    Ok(out)
}

/// The SVG text of one code's panels: one per frame after the first.
fn svg(p: &Pile, rows: &[Row], title: &str) -> String {
    let spec = &p.spec;
    let d = p.setup.bin;
    let mid = 0.5 * spec.width;
    let first = rows.first().map_or(0, |r| r.step);
    let start: HashMap<u64, [f64; 3]> = rows
        .iter()
        .filter(|r| r.step == first)
        .map(|r| (r.id, r.x))
        .collect();
    let mut steps: Vec<(u64, f64)> = rows
        .iter()
        .filter(|r| r.step != first)
        .map(|r| (r.step, r.t))
        .collect();
    steps.dedup_by_key(|s| s.0);
    let top = p.tip_z + 2.0 * d;
    let (margin, head, foot) = (14.0, 30.0, 40.0);
    let px_per_m = (PANEL - 2.0 * margin) / spec.width;
    let height = head + top * px_per_m + foot;
    let width = PANEL * steps.len().max(1) as f64;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let r = 0.5 * spec.diameter;
    let h = crate::case::pile::tip_height(spec);
    for (k, (step, t)) in steps.iter().enumerate() {
        let x0 = k as f64 * PANEL + margin;
        let px = |x: f64| x0 + x * px_per_m;
        let pz = |z: f64| head + (top - z) * px_per_m;
        let _ = writeln!(
            out,
            "<text x=\"{x0:.1}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"12\">depth {} mm</text>",
            head - 8.0,
            tick(((spec.speed * t - spec.start) * 1e3 * 10.0).round() / 10.0)
        );
        for row in rows.iter().filter(|row| row.step == *step) {
            let (Some(rad), Some(x0)) = (
                p.radius.get(row.id.wrapping_sub(1) as usize),
                start.get(&row.id),
            ) else {
                continue;
            };
            if (row.x[1] - mid).abs() >= d || row.x[2] > top {
                continue;
            }
            let moved = (0..3)
                .map(|a| (row.x[a] - x0[a]).powi(2))
                .sum::<f64>()
                .sqrt();
            let shade = (1.0 + (moved / d).max(1e-3).log10() / 2.0).clamp(0.0, 1.0);
            let _ = writeln!(
                out,
                "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"{}\" stroke=\"#999\" stroke-width=\"0.3\"/>",
                px(row.x[0]),
                pz(row.x[2]),
                rad * px_per_m,
                super::packing::sequential(shade)
            );
        }
        // The pile at this frame's depth, then the box.
        let tip = p.tip_z - spec.speed * t;
        let upper = (tip + h + spec.length).min(top);
        let outline = match spec.tip {
            Tip::Flat => format!(
                "M{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2}",
                px(mid - r),
                pz(upper),
                px(mid - r),
                pz(tip),
                px(mid + r),
                pz(tip),
                px(mid + r),
                pz(upper)
            ),
            Tip::Cone => format!(
                "M{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2}",
                px(mid - r),
                pz(upper),
                px(mid - r),
                pz(tip + h),
                px(mid),
                pz(tip),
                px(mid + r),
                pz(tip + h),
                px(mid + r),
                pz(upper)
            ),
        };
        let _ = writeln!(
            out,
            "<path d=\"{outline}\" fill=\"#ddd\" fill-opacity=\"0.6\" stroke=\"#333\" stroke-width=\"1.5\"/>"
        );
        let _ = writeln!(
            out,
            "<path d=\"M{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2}\" fill=\"none\" stroke=\"#555\" stroke-width=\"2\"/>",
            px(0.0),
            pz(top),
            px(0.0),
            pz(0.0),
            px(spec.width),
            pz(0.0),
            px(spec.width),
            pz(top)
        );
    }
    super::silo::footer(&mut out, (margin, height), title, spec.width);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: u64, id: u64, x: [f64; 3]) -> Row {
        Row {
            step,
            t: step as f64 * 1e-3,
            id,
            x,
            v: [0.0; 3],
        }
    }

    /// Only the mid slab is drawn, a sphere that moved a diameter darkest, and the cone at the
    /// frame's depth.
    #[test]
    fn the_bed_picture_draws_the_mid_slab_and_the_pile() {
        let spec = PileSpec {
            width: 0.016,
            height: 0.04,
            diameter: 0.004,
            tip: Tip::Cone,
            tip_angle: 60.0,
            length: 0.01,
            segments: 24,
            speed: 0.1,
            start: 5e-4,
            fit_from: None,
            material: None,
            frictionless: false,
            fill: None,
        };
        let p = Pile {
            spec,
            setup: Setup {
                speed: 0.1,
                start: 5e-4,
                fit_from: 0.004,
                weight_gradient: 0.2,
                bin: 1e-3,
            },
            tip_z: 0.02,
            radius: vec![5e-4; 3],
        };
        let still = [0.004, 0.008, 0.01];
        let moved = [0.008, 0.008, 0.01];
        let off_slab = [0.004, 0.012, 0.01];
        let rows = vec![
            row(0, 1, still),
            row(0, 2, [0.008, 0.008, 0.011]),
            row(0, 3, off_slab),
            row(100, 1, still),
            row(100, 2, moved),
            row(100, 3, off_slab),
        ];
        let text = svg(&p, &rows, "pile <test>");
        assert_eq!(text.matches("<circle").count(), 2, "{text}");
        assert!(text.contains(&crate::report::packing::sequential(1.0)));
        assert!(text.contains(&crate::report::packing::sequential(0.0)));
        // One panel, at the depth 0.1 m/s · 0.1 s − 0.5 mm = 9.5 mm; the title escaped.
        assert!(text.contains("depth 9.5 mm"), "{text}");
        assert!(text.contains("pile &lt;test&gt;"));
        assert_eq!(text.matches("fill=\"#ddd\"").count(), 1);
    }
}
