//! The files of a bulk stability map ([`super::bulk_map`]): `map.json`, the map's plot, its page
//! and its text table.
//!
//! The plot has the parameter along x and Δt·ω_max along y. Each code, in its fixed colour,
//! has two lines: the largest Δt·ω_max up to which its runs stay stable (thick, filled
//! markers) and up to which they stay accurate (thin, open markers). A dashed grey line marks
//! velocity Verlet's limit for one undamped spring, Δt·ω = 2.

use crate::outcome::{BulkMapReport, MapBoundary, StabilityClass};
use crate::report::colour::code_colour;
use crate::report::page::{Cell, Page};
use crate::report::plot::{self, tick};
use plotters::prelude::*;
use std::path::Path;

/// Writes `map.json`, `plots/stability-map.svg` and `index.html` into `out`.
pub fn write(report: &BulkMapReport, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out.join("plots")).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("map.json"), json + "\n").map_err(|e| e.to_string())?;
    let svg = out.join("plots/stability-map.svg");
    draw(report, &svg)?;
    let p = report.parameter.as_str();
    let mut page = Page::new(&format!("Stability map: {}, {p} × Δt·ω_max", report.case));
    page.paragraph(&format!(
        "Each value of {p} run at Δt·ω_max = {} (ω_max of the stiffest pair of that value's \
         scene). Unstable: the run stopped or created energy. Inaccurate: a macroscopic answer \
         moved from the value's finest run by more than max(noise floor, {}).",
        report
            .dt_omega
            .iter()
            .map(|d| tick(*d))
            .collect::<Vec<_>>()
            .join(", "),
        tick(report.limit)
    ))
    .figure(
        "plots/stability-map.svg",
        plot::WIDTH,
        MAP_HEIGHT,
        "stability map",
    )
    .table(
        &[
            "code",
            p,
            "accurate up to Δt·ω",
            "stable up to Δt·ω",
            "unstable from Δt·ω",
        ],
        report.boundaries.iter().map(|b| {
            vec![
                Cell::text(&b.code),
                Cell::text(&tick(b.value)),
                Cell::text(&opt(b.accurate_up_to)),
                Cell::text(&opt(b.stable_up_to)),
                Cell::text(&opt(b.unstable_from)),
            ]
        }),
    )
    .table(
        &[
            "code",
            p,
            "Δt·ω",
            "dt [s]",
            "class",
            "largest error",
            "largest overlap / r",
            "CPU [s]",
            "message",
        ],
        report.runs.iter().map(|r| {
            vec![
                Cell::text(&r.code),
                Cell::text(&tick(r.value)),
                Cell::text(&match r.nudged {
                    Some(i) => format!("{} (nudge {i})", tick(r.dt_omega)),
                    None => tick(r.dt_omega),
                }),
                Cell::text(&format!("{:.3e}", r.dt)),
                Cell::text(r.class.word()),
                Cell::text(&largest(&r.errors)),
                Cell::text(
                    &r.largest_overlap
                        .map_or(String::new(), |o| format!("{o:.3}")),
                ),
                Cell::text(&format!("{:.1}", r.cpu_seconds)),
                Cell::text(r.message.as_deref().unwrap_or("")),
            ]
        }),
    );
    std::fs::write(out.join("index.html"), page.finish()).map_err(|e| e.to_string())
}

fn opt(v: Option<f64>) -> String {
    v.map_or("–".into(), tick)
}

/// The largest error and its quantity.
fn largest(errors: &std::collections::BTreeMap<String, f64>) -> String {
    errors
        .iter()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(String::new(), |(q, e)| format!("{e:.2e} ({q})"))
}

fn lines(b: &[&MapBoundary], f: fn(&MapBoundary) -> Option<f64>) -> Vec<(f64, f64)> {
    b.iter()
        .filter_map(|b| f(b).map(|y| (b.value, y)))
        .collect()
}

/// The map's height: the plot's, and a key below it.
const MAP_HEIGHT: u32 = plot::HEIGHT + 60;

fn draw(report: &BulkMapReport, path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let p = report.parameter.as_str();
    let xs = report.boundaries.iter().map(|b| b.value);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let pad = 0.06 * span;
    let top = report.dt_omega.iter().copied().fold(2.0, f64::max) * 1.08;
    let root = SVGBackend::new(path, (plot::WIDTH, MAP_HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (upper, key) = root.split_vertically(plot::HEIGHT);
    let mut chart = ChartBuilder::on(&upper)
        .caption(
            format!("{}: stability map", report.case),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..top)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(format!("{p} [-]"))
        .y_desc("largest Δt·ω_max [-]")
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(|e| err(&e))?;
    let grey = RGBColor(150, 150, 150);
    chart
        .draw_series(DashedLineSeries::new(
            [(lo - pad, 2.0), (hi + pad, 2.0)],
            6,
            4,
            grey.stroke_width(1),
        ))
        .map_err(|e| err(&e))?;
    let mut codes: Vec<&str> = report.boundaries.iter().map(|b| b.code.as_str()).collect();
    codes.sort();
    codes.dedup();
    let n = codes.len() as f64;
    for (k, code) in codes.iter().enumerate() {
        let colour = code_colour(code);
        // Codes that agree draw the same line: each is shifted by a little along x.
        let shift = (k as f64 - (n - 1.0) / 2.0) * 0.012 * span;
        let mine: Vec<&MapBoundary> = report
            .boundaries
            .iter()
            .filter(|b| b.code == *code)
            .collect();
        let at = |f: fn(&MapBoundary) -> Option<f64>| -> Vec<(f64, f64)> {
            lines(&mine, f)
                .into_iter()
                .map(|(x, y)| (x + shift, y))
                .collect()
        };
        let (stable, accurate) = (at(|b| b.stable_up_to), at(|b| b.accurate_up_to));
        chart
            .draw_series(LineSeries::new(stable.clone(), colour.stroke_width(3)))
            .map_err(|e| err(&e))?;
        chart
            .draw_series(stable.iter().map(|q| Circle::new(*q, 4, colour.filled())))
            .map_err(|e| err(&e))?;
        chart
            .draw_series(LineSeries::new(accurate.clone(), colour.stroke_width(1)))
            .map_err(|e| err(&e))?;
        chart
            .draw_series(
                accurate
                    .iter()
                    .map(|q| Circle::new(*q, 4, colour.stroke_width(1))),
            )
            .map_err(|e| err(&e))?;
    }
    // The key, below the plot: what the lines mean, then each code in its colour.
    let font = ("sans-serif", 13).into_font();
    let say = |text: &str, x: i32, y: i32, c: RGBColor| {
        key.draw(&Text::new(text.to_string(), (x, y), font.color(&c)))
            .map_err(|e| err(&e))
    };
    say(
        "thick, filled: stable up to (finishes, creates no energy)",
        12,
        2,
        BLACK,
    )?;
    say(
        "thin, open: accurate up to (within max(floor, limit));  dashed: Δt·ω = 2",
        12,
        20,
        BLACK,
    )?;
    let mut x = 12;
    for code in &codes {
        say(code, x, 40, code_colour(code))?;
        x += 12 + 8 * code.len() as i32 + 16;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// The map as text: each run, then each code's boundaries per value.
pub fn table(report: &BulkMapReport) -> String {
    let p = report.parameter.as_str();
    let mut s = format!(
        "{}: {p} × Δt·ω_max (accurate: within max(floor, {}))\n{:<10} {:>8} {:>8} {:>11}  {:<11} {:>9}  largest error\n",
        report.case,
        tick(report.limit),
        "code",
        p,
        "Δt·ω",
        "dt [s]",
        "class",
        "overlap/r"
    );
    for r in &report.runs {
        let d = match r.nudged {
            Some(_) => format!("{}n", tick(r.dt_omega)),
            None => tick(r.dt_omega),
        };
        s.push_str(&format!(
            "{:<10} {:>8} {:>8} {:>11.3e}  {:<11} {:>9}  {}\n",
            r.code,
            tick(r.value),
            d,
            r.dt,
            r.class.word(),
            r.largest_overlap.map_or("".into(), |o| format!("{o:.3}")),
            largest(&r.errors)
        ));
    }
    for b in &report.boundaries {
        s.push_str(&format!(
            "boundary ({}, {p} = {}): accurate up to {}, stable up to {}, unstable from {}\n",
            b.code,
            tick(b.value),
            opt(b.accurate_up_to),
            opt(b.stable_up_to),
            opt(b.unstable_from)
        ));
    }
    s
}

/// Whether a class counts as finished (stable or inaccurate).
pub fn finished(c: StabilityClass) -> bool {
    matches!(c, StabilityClass::Stable | StabilityClass::Inaccurate)
}
