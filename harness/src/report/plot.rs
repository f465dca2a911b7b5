//! The report's plots, as SVG files: force–time, force–overlap, velocities, energies. plotters'
//! SVG backend writes text as SVG `<text>` elements that the browser renders, so no font library
//! is needed where the report is written (rust-crates.md). Every code keeps one colour in every
//! plot, and every plot has axis labels with units and a legend by code.

use super::input;
use crate::outcome::CaseVerdict as Case;
use crate::series::Series;
use plotters::prelude::*;
use std::path::Path;

/// Plot size in pixels.
pub const WIDTH: u32 = 640;
pub const HEIGHT: u32 = 400;

/// The most points drawn per curve.
const MAX_POINTS: usize = 1500;

/// One plot file of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Path relative to the report.
    pub file: String,
    pub caption: String,
}

/// The figures of one case.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaseFigures {
    pub case: String,
    pub figures: Vec<Figure>,
}

pub use super::colour::{code_colour, BASELINE};

/// A tick label as people write numbers: 80, 0.05, 1e-4, 2.5e6 (four significant digits at
/// most, no trailing zeros).
pub fn tick(v: f64) -> String {
    fn trim(s: &str) -> &str {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            s
        }
    }
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        let t = trim(&s);
        (if t == "-0" { "0" } else { t }).to_string()
    } else {
        let s = format!("{v:.3e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exponent}", trim(mantissa))
    }
}

/// A tick value that is zero but for the round-off of the axis' steps (3.5e-18 on an axis of
/// 0.03) as 0.
fn snap_zero(v: f64, (lo, hi): (f64, f64)) -> f64 {
    if v.abs() < 1e-9 * (hi - lo).abs() {
        0.0
    } else {
        v
    }
}

/// A curve of one code.
pub struct Curve {
    pub code: String,
    pub points: Vec<(f64, f64)>,
}

pub(super) fn thin(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let step = points.len().div_ceil(MAX_POINTS).max(1);
    points.into_iter().step_by(step).collect()
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1e-30) * 0.1
    };
    (lo - pad, hi + pad)
}

/// Draws curves into an SVG file.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = SVGBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let x = range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)));
    let y = range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick(snap_zero(*v, x)))
        .y_label_formatter(&|v| tick(snap_zero(*v, y)))
        .draw()
        .map_err(|e| err(&e))?;
    for c in curves {
        let colour = code_colour(&c.code);
        let width = if c.code == "engine" { 3 } else { 1 };
        chart
            .draw_series(LineSeries::new(
                c.points.iter().copied(),
                colour.stroke_width(width),
            ))
            .map_err(|e| err(&e))?
            .label(c.code.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// (x, y) pairs of two columns.
pub(super) fn columns(s: &Series, x: &str, y: &str) -> Option<Vec<(f64, f64)>> {
    let (xs, ys) = (s.column(x)?, s.column(y)?);
    Some(thin(xs.into_iter().zip(ys).collect()))
}

/// (t, |v_1|) and (t, |ω_1|).
fn magnitude(s: &Series, prefix: &str) -> Option<Vec<(f64, f64)>> {
    let t = s.column("t")?;
    let c: Vec<Vec<f64>> = ["x", "y", "z"]
        .iter()
        .map(|a| s.column(&format!("{prefix}{a}")))
        .collect::<Option<_>>()?;
    Some(thin(
        t.iter()
            .enumerate()
            .map(|(k, t)| {
                (
                    *t,
                    (c[0][k].powi(2) + c[1][k].powi(2) + c[2][k].powi(2)).sqrt(),
                )
            })
            .collect(),
    ))
}

/// Points taken from a series.
pub(super) type Extract = dyn Fn(&Series) -> Option<Vec<(f64, f64)>>;

/// The codes of a case that wrote a series, the engine first.
fn all_series(case: &Case, baseline: Option<&Path>) -> Vec<(String, Series)> {
    let codes: Vec<String> = std::iter::once("engine".to_string())
        .chain(
            case.codes
                .iter()
                .filter(|c| c.status == crate::outcome::CodeStatus::Finished)
                .map(|c| c.code.clone()),
        )
        .collect();
    // The baseline's curves first, so that this run's are drawn over them.
    let dir = baseline.map(|b| crate::outcome::case_dir(b, &case.name));
    let old = codes.iter().filter_map(|code| {
        let path = dir.as_ref()?.join(code).join("series.csv");
        let s = Series::read_csv(&path).ok()?;
        Some((format!("{code}{BASELINE}"), s))
    });
    let now = codes
        .iter()
        .filter_map(|code| input::series(case, code).map(|s| (code.clone(), s)));
    old.collect::<Vec<_>>().into_iter().chain(now).collect()
}

/// One curve per code that has the points `f` takes, thinned to the plot's resolution or not.
pub(super) fn code_curves(series: &[(String, Series)], f: &Extract, thinned: bool) -> Vec<Curve> {
    series
        .iter()
        .filter_map(|(code, s)| {
            f(s).map(|points| Curve {
                code: code.clone(),
                points: if thinned { thin(points) } else { points },
            })
        })
        .collect()
}

/// A plot: file tag, title, x and y labels, curves.
pub(super) type Plot = (String, String, &'static str, &'static str, Vec<Curve>);

/// A file-name stem for a case.
pub fn stem(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect()
}

/// Draws every plot of a case into `plots_dir`, over the baseline run's curves (light grey)
/// when `baseline` names its directory.
pub fn case_figures(
    case: &Case,
    plots_dir: &Path,
    baseline: Option<&Path>,
) -> Result<CaseFigures, String> {
    let series = all_series(case, baseline);
    let mut out = CaseFigures {
        case: case.name.clone(),
        figures: Vec::new(),
    };
    if series.is_empty() {
        return Ok(out);
    }
    let kind = case.kind.map_or("", |k| k.as_str());
    let mut plots: Vec<Plot> = Vec::new();
    let curves = |f: &Extract| code_curves(&series, f, false);
    match kind {
        "bulk" => {
            plots.push((
                "energy".into(),
                "Kinetic energy".into(),
                "t [s]",
                "E_kin [J]",
                curves(&|s| columns(s, "t", "kinetic_energy")),
            ));
            plots.push((
                "elastic-energy".into(),
                "Kinetic plus elastic energy".into(),
                "t [s]",
                "E_kin + E_el [J]",
                curves(&|s| {
                    let t = s.column("t")?;
                    let (k, r, e) = (
                        s.column("kinetic_energy")?,
                        s.column("rotational_energy")?,
                        s.column("elastic_energy")?,
                    );
                    Some(thin(
                        (0..t.len()).map(|i| (t[i], k[i] + r[i] + e[i])).collect(),
                    ))
                }),
            ));
        }
        "cooling" => {
            super::cooling::plots(case, &series, &mut plots);
            out.figures.extend(super::cooling::log_figure(
                case,
                &series,
                plots_dir,
                &stem(&case.name),
            )?);
        }
        "agglomeration" => {
            super::clusters::figures(case, &series, plots_dir, &mut plots, &mut out)?
        }
        "staged" => {
            super::staged::plots(case, &series, &mut plots);
            out.figures
                .extend(super::packing::snapshots(case, plots_dir)?);
        }
        "cyclic" => super::cyclic::plots(case, &series, &mut plots),
        "pile" => super::pile::figures(case, &series, plots_dir, &mut plots, &mut out)?,
        "silo" => {
            super::silo::plots(case, &series, &mut plots);
            out.figures.extend(super::silo::snapshots(case, plots_dir)?);
        }
        "biaxial" => {
            let on = |y: &'static str| move |s: &Series| columns(s, "axial_strain", y);
            plots.push((
                "deviatoric".into(),
                "Deviatoric stress q = (σ_a − σ_l)/2 against axial strain".into(),
                "axial strain ε_a",
                "q [Pa]",
                curves(&on("deviatoric_stress")),
            ));
            plots.push((
                "volumetric".into(),
                "Volumetric strain against axial strain (dilatancy: ε_v < 0)".into(),
                "axial strain ε_a",
                "ε_v",
                curves(&on("volumetric_strain")),
            ));
            plots.push((
                "friction".into(),
                "Mobilised friction sin φ = q/p against axial strain".into(),
                "axial strain ε_a",
                "q/p",
                curves(&|s| {
                    let (e, q, p) = (
                        s.column("axial_strain")?,
                        s.column("deviatoric_stress")?,
                        s.column("mean_stress")?,
                    );
                    Some(thin((0..e.len()).map(|k| (e[k], q[k] / p[k])).collect()))
                }),
            ));
            plots.push((
                "lateral".into(),
                "Lateral (stress-controlled) wall stress".into(),
                "axial strain ε_a",
                "σ_l [Pa]",
                curves(&on("lateral_stress")),
            ));
            plots.push((
                "coordination".into(),
                "Coordination number (engine)".into(),
                "axial strain ε_a",
                "Z = 2C/N",
                curves(&on("coordination")),
            ));
            plots.push((
                "fabric".into(),
                "Fabric anisotropy a_F = F_aa − mean F_ll (engine)".into(),
                "axial strain ε_a",
                "a_F",
                curves(&on("fabric_anisotropy")),
            ));
            plots.push((
                "energies".into(),
                "Kinetic (translation + rotation) and elastic energy (engine)".into(),
                "axial strain ε_a",
                "E [J]",
                [
                    ("kinetic", vec!["kinetic_energy", "rotational_energy"]),
                    ("elastic", vec!["elastic_energy"]),
                ]
                .iter()
                .filter_map(|(label, cols)| {
                    let s = &series.iter().find(|(c, _)| c == "engine")?.1;
                    let e = s.column("axial_strain")?;
                    let parts: Vec<Vec<f64>> =
                        cols.iter().map(|c| s.column(c)).collect::<Option<_>>()?;
                    Some(Curve {
                        code: format!("engine {label}"),
                        points: thin(
                            (0..e.len())
                                .map(|k| (e[k], parts.iter().map(|p| p[k]).sum()))
                                .collect(),
                        ),
                    })
                })
                .collect(),
            ));
            plots.push((
                "rotation".into(),
                "Mean absolute particle rotation about y (engine)".into(),
                "axial strain ε_a",
                "⟨|θ_y|⟩ [rad]",
                curves(&on("mean_abs_rotation")),
            ));
            out.figures
                .extend(super::packing::snapshots(case, plots_dir)?);
        }
        _ => {
            plots.push((
                "force-time".into(),
                "Normal force against time".into(),
                "t [s]",
                "f_n [N]",
                curves(&|s| columns(s, "t", "normal_force")),
            ));
            plots.push((
                "force-overlap".into(),
                "Normal force against overlap".into(),
                "overlap δ [m]",
                "f_n [N]",
                curves(&|s| {
                    columns(s, "overlap", "normal_force")
                        .map(|p| p.into_iter().filter(|(d, _)| *d > 0.0).collect())
                }),
            ));
            if kind != "loop" {
                plots.push((
                    "speed".into(),
                    "Speed of body 1".into(),
                    "t [s]",
                    "|v₁| [m/s]",
                    curves(&|s| magnitude(s, "v1")),
                ));
                plots.push((
                    "spin".into(),
                    "Angular speed of body 1".into(),
                    "t [s]",
                    "|ω₁| [rad/s]",
                    curves(&|s| magnitude(s, "w1")),
                ));
            }
        }
    }
    // The plots of the case's regression sweeps, where verify ran them.
    for (sub, file, caption) in [
        (
            "sweep-dt",
            "sweep-error-dt.svg",
            "Error against time step (regression sweep)",
        ),
        (
            "sweep-dt",
            "sweep-error-cost.svg",
            "Error against cost (regression sweep)",
        ),
        (
            "sweep-stability",
            "stability-map.svg",
            "Stability map (regression sweep)",
        ),
        (
            "sweep-bulk",
            "pareto.svg",
            "Largest error against cost (bulk regression sweep)",
        ),
        (
            "sweep-map",
            "stability-map.svg",
            "Stability map against Δt·ω_max (bulk regression map)",
        ),
        (
            "sweep-bulk",
            "error-dt-engine.svg",
            "Error against time step (bulk regression sweep)",
        ),
    ] {
        let path = case.out_dir.join(sub).join("plots").join(file);
        if path.exists() {
            let rel = crate::outcome::case_dir(Path::new(""), &case.name)
                .join(sub)
                .join("plots")
                .join(file);
            out.figures.push(Figure {
                file: rel.to_string_lossy().into_owned(),
                caption: caption.into(),
            });
        }
    }
    for (tag, title, xl, yl, curves) in plots {
        // A plot of nothing but zeros (the spin of a head-on impact) says nothing.
        if curves.iter().all(|c| c.points.iter().all(|p| p.1 == 0.0)) {
            continue;
        }
        let file = format!("plots/{}-{tag}.svg", stem(&case.name));
        line_plot(
            &plots_dir.join(format!("{}-{tag}.svg", stem(&case.name))),
            &format!("{}: {title}", case.name),
            xl,
            yl,
            &curves,
        )?;
        out.figures.push(Figure {
            file,
            caption: title,
        });
    }
    Ok(out)
}

/// The most points a log–log curve has for its points to be marked.
const MARKED_POINTS: usize = 40;

/// Draws curves on log–log axes (for convergence and cost plots), with a marker at each point
/// of a curve of a few points.
pub fn log_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let all = |f: fn(&(f64, f64)) -> f64| curves.iter().flat_map(move |c| c.points.iter().map(f));
    let span = super::semilog::log_span;
    let (x, y) = (span(all(|p| p.0)), span(all(|p| p.1)));
    let root = SVGBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d((x.0..x.1).log_scale(), (y.0..y.1).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(|e| err(&e))?;
    // Codes in their fixed colours when every curve is one code, or a code's noise floor
    // ("<code> floor", thin); else a palette.
    let floor = |c: &Curve| c.code.ends_with(" floor");
    let code = |c: &Curve| c.code.trim_end_matches(" floor").to_string();
    let names = crate::backend::all_code_names();
    let by_code = (curves.iter())
        .all(|c| names.contains(&code(c).as_str()) || c.code == super::cooling::HAFF);
    for (k, c) in curves.iter().enumerate() {
        let colour = match by_code {
            true => code_colour(&code(c)).to_rgba(),
            false => Palette99::pick(k).to_rgba(),
        };
        let width = if floor(c) { 1 } else { 2 };
        let points: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|(a, b)| positive(*a) && positive(*b))
            .collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(width),
            ))
            .map_err(|e| err(&e))?
            .label(c.code.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(width))
            });
        // Markers where a curve is a few measured points (a convergence study), not on a
        // sampled curve.
        if points.len() <= MARKED_POINTS && !floor(c) {
            chart
                .draw_series(points.iter().map(|p| Circle::new(*p, 3, colour.filled())))
                .map_err(|e| err(&e))?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tick labels as people write numbers, not 8.000e1.
    #[test]
    fn ticks_read_as_people_write_numbers() {
        let cases = [
            (80.0, "80"),
            (0.05, "0.05"),
            (1e-4, "1e-4"),
            (2.5e6, "2.5e6"),
            (0.0, "0"),
            (-0.5, "-0.5"),
            (0.30000000000000004, "0.3"),
            (1234.0, "1234"),
            (12_345.0, "12345"),
            (1e5, "1e5"),
            (1.5e-3, "0.0015"),
        ];
        for (v, want) in cases {
            assert_eq!(tick(v), want, "{v}");
        }
    }
}
