//! The figures of a silo case:
//! - the discharged mass M(t) of every code, with Beverloo's rate drawn as a grey line of the
//!   reference slope W_B through the engine's fitted M at the start of the steady window (so the
//!   reader compares slopes, not the start-up transient);
//! - the flow field of each code that wrote particle frames (the engine, LIGGGHTS): the spheres
//!   of the mid slab |y − W/2| < d in the x–z plane, one panel per frame, coloured by speed |v|
//!   on one log scale shared by every code, over two decades up to the engine's 99th
//!   percentile v₉₉ of the speeds inside the silo (dark red; v₉₉/100 and slower light yellow),
//!   over the silo's outline. The arch over the orifice,
//!   the converging funnel above it and the stagnant shoulders in the corners are what a reader
//!   compares between codes.
//!
//! Across cases, [`sweep_figures`] draws a Beverloo sweep: the silo cases whose names differ
//! only in a last `-d<n>` (the same silo and fill, orifices D = n·d) as W against D/d, each code
//! with its points and its fitted law (C and k from [`beverloo::fit`], in the caption), and the
//! reference law (C = 0.58, k = 1.5) in grey.

use super::plot::{code_colour, code_curves, stem, tick, CaseFigures, Curve, Figure, Plot};
use crate::case::schema::SiloSpec;
use crate::outcome::CaseVerdict as Case;
use crate::particles::Row;
use crate::reference::beverloo;
use crate::series::Series;
use std::fmt::Write;
use std::path::Path;

/// The name (and legend) of Beverloo's line.
pub const BEVERLOO: &str = "Beverloo";

/// The codes whose frames are drawn, in this order.
const FRAME_CODES: [&str; 2] = ["engine", "liggghts"];

/// One panel's width in pixels.
const PANEL: f64 = 150.0;

/// The silo of a case and its particles' radii (in id order).
fn silo_of(case: &Case) -> Option<(SiloSpec, Vec<f64>, f64)> {
    let file = crate::case::load(&case.path).ok()?;
    let built = crate::case::build::build(&file).ok()?;
    let spec = file.file.silo.clone()?;
    Some((spec, built.scene.particles.radius.clone(), built.scene.dt))
}

/// The plot of M(t), every code and Beverloo.
pub(super) fn plots(case: &Case, series: &[(String, Series)], plots: &mut Vec<Plot>) {
    let mut curves = code_curves(
        series,
        &|s| super::plot::columns(s, "t", "discharged_mass"),
        true,
    );
    let reference = case
        .checks
        .iter()
        .find(|c| c.quantity == "flow_rate")
        .map(|c| c.reference)
        .filter(|w| *w > 0.0);
    let steady_from = silo_of(case).map(|s| s.0.steady_from);
    let engine = series.iter().find(|(c, _)| c == "engine").map(|(_, s)| s);
    if let (Some(w), Some(from), Some(s)) = (reference, steady_from, engine) {
        if let Some((t0, m0, t1)) = crate::measure::silo::anchor(s, from) {
            curves.push(Curve {
                code: BEVERLOO.into(),
                points: vec![(t0, m0), (t1, m0 + w * (t1 - t0))],
            });
        }
    }
    plots.push((
        "discharge".into(),
        "Discharged mass against time; the grey line has Beverloo's slope".into(),
        "t [s]",
        "discharged mass [kg]",
        curves,
    ));
}

/// The flow-field pictures of every code that wrote frames.
pub(super) fn snapshots(case: &Case, plots_dir: &Path) -> Result<Vec<Figure>, String> {
    let Some((spec, radius, _)) = silo_of(case) else {
        return Ok(Vec::new());
    };
    let frames: Vec<(&str, Vec<Row>)> = FRAME_CODES
        .iter()
        .filter_map(|code| {
            let path = case.out_dir.join(code).join(crate::particles::FILE);
            let rows = crate::particles::read(&path).ok()?;
            Some((*code, rows))
        })
        .collect();
    let Some(scale) = frames
        .iter()
        .find(|(c, _)| *c == "engine")
        .map(|(_, rows)| speed_scale(rows))
    else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (code, rows) in &frames {
        let name = format!("{}-flow-{code}.svg", stem(&case.name));
        let caption = format!(
            "{}, {code}: the mid slab |y − W/2| < d coloured by speed, log scale, {} (light) to {} m/s (dark)",
            case.name,
            tick(scale / 1e2),
            tick(scale)
        );
        let text = svg(&spec, &radius, rows, scale, &caption);
        std::fs::write(plots_dir.join(&name), text).map_err(|e| format!("{name}: {e}"))?;
        out.push(Figure {
            file: format!("plots/{name}"),
            caption,
        });
    }
    Ok(out)
}

fn speed(r: &Row) -> f64 {
    (r.v[0] * r.v[0] + r.v[1] * r.v[1] + r.v[2] * r.v[2]).sqrt()
}

/// The 99th percentile of the speeds inside the silo (z > 0) over every frame but the first.
fn speed_scale(rows: &[Row]) -> f64 {
    let first = rows.first().map_or(0, |r| r.step);
    let mut v: Vec<f64> = rows
        .iter()
        .filter(|r| r.step != first && r.x[2] > 0.0)
        .map(speed)
        .collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() * 99 / 100)
        .copied()
        .filter(|s| *s > 0.0)
        .unwrap_or(1.0)
}

/// The SVG text of one code's panels: one per frame after the first.
pub fn svg(spec: &SiloSpec, radius: &[f64], rows: &[Row], scale: f64, title: &str) -> String {
    let d = 2.0 * radius.iter().copied().fold(0.0, f64::max);
    let mid = 0.5 * spec.width;
    let first = rows.first().map_or(0, |r| r.step);
    let mut steps: Vec<(u64, f64)> = rows
        .iter()
        .filter(|r| r.step != first)
        .map(|r| (r.step, r.t))
        .collect();
    steps.dedup_by_key(|s| s.0);
    let top = rows
        .iter()
        .filter(|r| r.step == first)
        .map(|r| r.x[2])
        .fold(0.0, f64::max)
        + d;
    let bottom = -spec.catch.max(2.0 * d);
    let (margin, head, foot) = (14.0, 30.0, 40.0);
    let px_per_m = (PANEL - 2.0 * margin) / spec.width;
    let panel_height = (top - bottom) * px_per_m;
    let width = PANEL * steps.len().max(1) as f64;
    let height = head + panel_height + foot;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for (k, (step, t)) in steps.iter().enumerate() {
        let x0 = k as f64 * PANEL + margin;
        let px = |x: f64| x0 + x * px_per_m;
        let pz = |z: f64| head + (top - z) * px_per_m;
        let _ = writeln!(
            out,
            "<text x=\"{x0:.1}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"12\">t = {} s</text>",
            head - 8.0,
            tick(*t)
        );
        for r in rows.iter().filter(|r| r.step == *step) {
            let Some(rad) = radius.get(r.id.wrapping_sub(1) as usize) else {
                continue;
            };
            if (r.x[1] - mid).abs() >= d || r.x[2] < bottom || r.x[2] > top {
                continue;
            }
            let _ = writeln!(
                out,
                "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"{}\" stroke=\"#999\" stroke-width=\"0.3\"/>",
                px(r.x[0]),
                pz(r.x[2]),
                rad * px_per_m,
                super::packing::sequential(1.0 + (speed(r) / scale).log10() / 2.0)
            );
        }
        // The silo's outline: the side walls, the floor either side of the orifice, the bin.
        let (a, b) = (mid - 0.5 * spec.orifice, mid + 0.5 * spec.orifice);
        let wall_top = spec.height.min(top);
        let mut path = format!(
            "M{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2} M{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2}",
            px(0.0),
            pz(wall_top),
            px(0.0),
            pz(0.0),
            px(a),
            pz(0.0),
            px(b),
            pz(0.0),
            px(spec.width),
            pz(0.0),
            px(spec.width),
            pz(wall_top)
        );
        if spec.catch > 0.0 {
            let _ = write!(
                path,
                " M{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2} L{:.2},{:.2}",
                px(0.0),
                pz(0.0),
                px(0.0),
                pz(-spec.catch),
                px(spec.width),
                pz(-spec.catch),
                px(spec.width),
                pz(0.0)
            );
        }
        let _ = writeln!(
            out,
            "<path d=\"{path}\" fill=\"none\" stroke=\"#555\" stroke-width=\"2\"/>"
        );
    }
    footer(&mut out, (margin, height), title, spec.width);
    out
}

/// A panel picture's last lines: its title (escaped) and its axes, and the closing tag.
pub(super) fn footer(out: &mut String, (margin, height): (f64, f64), title: &str, width: f64) {
    let _ = writeln!(
        out,
        "<text x=\"{margin}\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"11\">{}</text>",
        height - 22.0,
        super::page::esc(title)
    );
    let _ = writeln!(
        out,
        "<text x=\"{margin}\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"11\">x across, z up; the panel is {} mm wide</text>\n</svg>",
        height - 8.0,
        tick(width * 1e3)
    );
}

/// One code's points (D [m], W [kg/s]) of a sweep, with what the fit needs: ρ_b, g and d.
struct Sweep {
    points: Vec<(String, f64, f64)>,
    bulk_density: f64,
    g: f64,
    d: f64,
}

/// One code's sweep: its name, its points (D [m], W [kg/s]) and its fitted (C, k).
type Fit = (String, Vec<(f64, f64)>, Option<(f64, f64)>);

/// The flow rate each code measured in a case, from its verdict.
fn rates(case: &Case) -> Vec<(String, f64)> {
    let engine = case
        .checks
        .iter()
        .find(|c| c.quantity == "flow_rate")
        .map(|c| ("engine".to_string(), c.measured));
    let others = case.codes.iter().filter_map(|r| {
        r.checks
            .iter()
            .find(|c| c.quantity == "flow_rate")
            .map(|c| (r.code.clone(), c.measured))
    });
    engine.into_iter().chain(others).collect()
}

/// The figures of every Beverloo sweep among a run's cases.
pub fn sweep_figures(cases: &[Case], plots_dir: &Path) -> Result<Vec<CaseFigures>, String> {
    let mut sweeps: std::collections::BTreeMap<String, Sweep> = Default::default();
    for c in cases
        .iter()
        .filter(|c| c.kind == Some(crate::case::CaseKind::Silo))
    {
        let Some((family, tail)) = c.name.rsplit_once("-d") else {
            continue;
        };
        if tail.parse::<f64>().is_err() {
            continue;
        }
        let Ok(file) = crate::case::load(&c.path) else {
            continue;
        };
        let (Some(spec), Ok((bulk_density, d))) =
            (file.file.silo.as_ref(), beverloo::packing_figures(&file))
        else {
            continue;
        };
        let g = nalgebra::Vector3::from(file.file.scene.gravity).norm();
        let diameter = beverloo::equivalent_diameter(spec.orifice, spec.segments);
        let sweep = sweeps.entry(family.to_string()).or_insert(Sweep {
            points: Vec::new(),
            bulk_density,
            g,
            d,
        });
        for (code, w) in rates(c) {
            sweep.points.push((code, diameter, w));
        }
    }
    let mut out = Vec::new();
    for (family, sweep) in sweeps {
        let codes = engine_first(sweep.points.iter().map(|p| &p.0));
        let fits: Vec<Fit> = codes
            .iter()
            .map(|code| {
                let pts: Vec<(f64, f64)> = sweep
                    .points
                    .iter()
                    .filter(|p| &p.0 == code)
                    .map(|p| (p.1, p.2))
                    .collect();
                let fit = beverloo::fit(&pts, sweep.bulk_density, sweep.g, sweep.d);
                (code.clone(), pts, fit)
            })
            .filter(|(_, pts, _)| pts.len() >= 3)
            .collect();
        if fits.is_empty() {
            continue;
        }
        let name = format!("{}-beverloo.svg", stem(&family));
        let fitted: Vec<String> = fits
            .iter()
            .filter_map(|(code, _, f)| f.map(|(c, k)| format!("{code} C = {c:.3}, k = {k:.2}")))
            .collect();
        let caption = format!(
            "{family}-d*: flow rate against D/d, points measured, lines fitted ({}); grey: Beverloo with C = {}, k = {}",
            fitted.join("; "),
            beverloo::C,
            beverloo::K
        );
        sweep_plot(&plots_dir.join(&name), &family, &sweep, &fits)?;
        out.push(sweep_figure(
            format!("{family}-d* Beverloo sweep"),
            &name,
            caption,
        ));
    }
    Ok(out)
}

/// The codes among `names`, each once: the engine first, then the others by name.
pub(super) fn engine_first<'a>(names: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut codes: Vec<String> = names.cloned().collect();
    codes.sort_by_key(|c| (c != "engine", c.clone()));
    codes.dedup();
    codes
}

/// A figure across the cases of a sweep, drawn into `plots/<name>`.
pub(super) fn sweep_figure(case: String, name: &str, caption: String) -> CaseFigures {
    CaseFigures {
        case,
        figures: vec![Figure {
            file: format!("plots/{name}"),
            caption,
        }],
    }
}

/// W against D/d: each code's points and fitted law, and the reference law in grey.
fn sweep_plot(path: &Path, family: &str, sweep: &Sweep, fits: &[Fit]) -> Result<(), String> {
    use plotters::prelude::*;
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let d = sweep.d;
    let x_max = fits
        .iter()
        .flat_map(|f| f.1.iter().map(|p| p.0 / d))
        .fold(0.0, f64::max)
        * 1.05;
    let y_max = fits
        .iter()
        .flat_map(|f| f.1.iter().map(|p| p.1))
        .fold(0.0, f64::max)
        * 1.15;
    let law =
        |c: f64, k: f64, r: f64| beverloo::flow_rate(c, k, sweep.bulk_density, sweep.g, r * d, d);
    let root = SVGBackend::new(path, (super::plot::WIDTH, super::plot::HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{family}-d*: flow rate against orifice size"),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..x_max, 0.0..y_max)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("D/d (orifice over particle diameter)")
        .y_desc("W [kg/s]")
        .x_labels(8)
        .y_labels(6)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(|e| err(&e))?;
    let line = |c: f64, k: f64| {
        (0..=100)
            .map(|i| i as f64 / 100.0 * x_max)
            .filter(|r| *r >= k)
            .map(|r| (r, law(c, k, r)))
            .collect::<Vec<_>>()
    };
    let grey = code_colour(BEVERLOO);
    chart
        .draw_series(LineSeries::new(
            line(beverloo::C, beverloo::K),
            grey.stroke_width(2),
        ))
        .map_err(|e| err(&e))?
        .label(format!(
            "{BEVERLOO} (C = {}, k = {})",
            beverloo::C,
            beverloo::K
        ))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    for (code, points, fit) in fits {
        let colour = code_colour(code);
        if let Some((c, k)) = fit {
            chart
                .draw_series(LineSeries::new(line(*c, *k), colour.stroke_width(1)))
                .map_err(|e| err(&e))?;
        }
        let size = if code == "engine" { 5 } else { 4 };
        chart
            .draw_series(
                points
                    .iter()
                    .map(|p| Circle::new((p.0 / d, p.1), size, colour.stroke_width(2))),
            )
            .map_err(|e| err(&e))?
            .label(match fit {
                Some((c, k)) => format!("{code}: C = {c:.3}, k = {k:.2}"),
                None => code.clone(),
            })
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> SiloSpec {
        toml::from_str::<SiloSpec>("width = 0.004\nheight = 0.01\norifice = 0.002\ncatch = 0.002")
            .unwrap()
    }

    fn row(step: u64, id: u64, x: [f64; 3], vz: f64) -> Row {
        Row {
            step,
            t: step as f64 * 1e-3,
            id,
            x,
            v: [0.0, 0.0, vz],
        }
    }

    /// One panel per frame after the first; only the mid slab is drawn; the fastest sphere is
    /// darkest and a resting one lightest; the outline leaves the orifice open.
    #[test]
    fn panels_slab_and_colours() {
        let rows = vec![
            row(0, 1, [1e-3, 2e-3, 1e-3], 0.0),
            row(0, 2, [3e-3, 2e-3, 1e-3], 0.0),
            row(10, 1, [1e-3, 2e-3, 1e-3], 0.0),
            row(10, 2, [2e-3, 2e-3, -1e-3], -0.2),
            row(10, 3, [2e-3, 3.9e-3, 1e-3], 0.0),
            row(20, 1, [1e-3, 2e-3, 1e-3], 0.0),
            row(20, 2, [2e-3, 2e-3, -1.5e-3], -0.3),
        ];
        let radius = [2.5e-4, 2.5e-4, 2.5e-4];
        let s = svg(&spec(), &radius, &rows, 0.2, "|y − W/2| < d");
        assert!(
            s.contains(">|y − W/2| &lt; d</text>"),
            "the title is escaped: {s}"
        );
        assert_eq!(s.matches("t = ").count(), 2, "{s}");
        // Particle 3 is 1.9 mm off the mid plane, more than d = 0.5 mm: not drawn.
        assert_eq!(s.matches("<circle").count(), 4, "{s}");
        assert!(s.contains("fill=\"rgb(128,0,38)\""), "{s}");
        assert!(s.contains("fill=\"rgb(255,255,204)\""), "{s}");
        // 122 px across 4 mm: the floor runs from x = 0 to the orifice's edge at 1 mm (44.5 px).
        assert!(s.contains("L44.50,") && s.contains("M105.50,"), "{s}");
        // Inside the silo nothing moves: the scale falls back to 1 m/s.
        assert_eq!(speed_scale(&rows), 1.0);
        let mut moving = rows.clone();
        moving[2].v = [0.0, 0.0, -0.05];
        assert_eq!(speed_scale(&moving), 0.05);
    }

    /// A sweep of the study's five cases whose engine rates follow the law with C = 0.6 and
    /// k = 1.4 is fitted back to them, in the caption and the plot's legend; a code with only two
    /// cases gets no fit.
    #[test]
    fn a_sweep_is_fitted_and_drawn() {
        use crate::outcome::{Check, CodeResult, CodeStatus};
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies/silo");
        let check = |w: f64| Check {
            quantity: "flow_rate".into(),
            reference: 1.0,
            measured: w,
            error: 0.0,
            tolerance: 1.0,
            pass: true,
            source: String::new(),
        };
        let cases: Vec<Case> = [5, 6, 7, 8, 10]
            .iter()
            .map(|n| {
                let path = root.join(format!("box20-d{n}.toml"));
                let file = crate::case::load(&path).unwrap();
                let (rho, d) = beverloo::packing_figures(&file).unwrap();
                let spec = file.file.silo.as_ref().unwrap();
                let diameter = beverloo::equivalent_diameter(spec.orifice, spec.segments);
                let w = beverloo::flow_rate(0.6, 1.4, rho, 9.81, diameter, d);
                let name = file.file.case.name.clone();
                let mut c = Case::error(&name, &path, Path::new("."), String::new());
                c.kind = Some(crate::case::CaseKind::Silo);
                c.checks = vec![check(w)];
                if *n <= 6 {
                    c.codes = vec![CodeResult {
                        code: "liggghts".into(),
                        status: CodeStatus::Finished,
                        failure: None,
                        message: None,
                        log: None,
                        checks: vec![check(w)],
                        cross: Vec::new(),
                        summary: None,
                    }];
                }
                c
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let figures = sweep_figures(&cases, dir.path()).unwrap();
        assert_eq!(figures.len(), 1);
        let caption = &figures[0].figures[0].caption;
        assert!(caption.contains("engine C = 0.600, k = 1.40"), "{caption}");
        assert!(!caption.contains("liggghts C"), "{caption}");
        let svg =
            std::fs::read_to_string(dir.path().join("silo-study-box20-beverloo.svg")).unwrap();
        assert!(svg.contains("engine: C = 0.600, k = 1.40"), "{svg}");
        assert!(
            svg.contains("W [kg/s]") && svg.contains("D/d"),
            "axis labels"
        );
    }
}
