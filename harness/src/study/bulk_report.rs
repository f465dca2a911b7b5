//! What a bulk sweep writes: `sweep.json`, the Pareto plot (largest error against CPU-seconds,
//! each code in its colour with its noise floor), each code's error–Δt plot of every quantity, the
//! cheapest-setting table and `index.html`.

use crate::outcome::{BulkRun, BulkSweepReport};
use crate::report::html::level_name;
use crate::report::page::{Cell, Page};
use crate::report::plot::{self, Curve};
use std::path::Path;

/// The largest error of a run over its quantities.
pub fn worst(r: &BulkRun) -> f64 {
    r.errors.values().fold(0.0f64, |a, b| a.max(*b))
}

fn codes(report: &BulkSweepReport) -> Vec<String> {
    report.floors.keys().cloned().collect()
}

/// "reference", "floor" (a nudged run), else whether every error is within the floor.
fn verdict(r: &BulkRun) -> &'static str {
    match (r.axis.as_str(), r.within_floor) {
        ("reference", _) => "ref",
        ("floor", _) => "floor",
        (_, true) => "within",
        (_, false) => "above",
    }
}

/// Writes `sweep.json`, the plots and `index.html` into `out`.
pub fn write(report: &BulkSweepReport, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out.join("plots")).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("sweep.json"), json + "\n").map_err(|e| e.to_string())?;
    let mut pareto = Vec::new();
    for code in codes(report) {
        let mut pts: Vec<(f64, f64)> = report
            .runs
            .iter()
            .filter(|r| r.code == code && r.nudged.is_none() && r.axis != "reference")
            .map(|r| (r.cpu_seconds, worst(r)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let floor = report.floors[&code].values().fold(0.0f64, |a, b| a.max(*b));
        let (lo, hi) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
        if floor > 0.0 && lo.is_finite() {
            pareto.push(Curve {
                code: format!("{code} floor"),
                points: vec![(lo, floor), (hi, floor)],
            });
        }
        pareto.push(Curve { code, points: pts });
    }
    plot::log_plot(
        &out.join("plots/pareto.svg"),
        &format!("{}: largest error against cost", report.case),
        "CPU time [s]",
        "largest relative error [-]",
        &pareto,
    )?;
    // One error–Δt plot per code: each quantity in its colour, the code's floor beside it.
    let mut figures = Vec::new();
    for code in codes(report) {
        let mut by_dt = Vec::new();
        for q in &report.quantities {
            let mut pts: Vec<(f64, f64)> = report
                .runs
                .iter()
                .filter(|r| r.code == code && matches!(r.axis.as_str(), "dt" | "case"))
                .filter_map(|r| r.errors.get(q).map(|e| (r.dt, *e)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !pts.is_empty() {
                by_dt.push(Curve {
                    code: q.clone(),
                    points: pts,
                });
            }
        }
        let file = format!("plots/error-dt-{code}.svg");
        plot::log_plot(
            &out.join(&file),
            &format!("{}: {code}'s error against time step", report.case),
            "Δt [s]",
            "relative error [-]",
            &by_dt,
        )?;
        figures.push((file, format!("{code}: error against dt")));
    }
    let mut page = Page::new(&format!("Bulk speed–accuracy sweep: {}", report.case));
    page.paragraph(&format!(
        "Errors against each code's finest run; the floor is the largest error of the same run \
         with one particle moved by 1e-12 m. t_c = {:.4e} s (π/ω of the stiffest pair).",
        report.contact_time
    ))
    .figure("plots/pareto.svg", plot::WIDTH, plot::HEIGHT, "Pareto");
    for (file, caption) in &figures {
        page.figure(file, plot::WIDTH, plot::HEIGHT, caption);
    }
    page.heading("Cheapest settings")
        .table(
            &["code", "every error within", "setting", "CPU-s"],
            report.cheapest.iter().map(|c| {
                vec![
                    Cell::text(&c.code),
                    Cell::text(&level_name(c.level)),
                    Cell::text(c.label.as_deref().unwrap_or("none")),
                    Cell::text(&c.cpu_seconds.map_or("–".into(), |s| format!("{s:.1}"))),
                ]
            }),
        )
        .heading("Noise floors")
        .table(
            &["code", "quantity", "floor"],
            report.floors.iter().flat_map(|(code, f)| {
                f.iter().map(move |(q, v)| {
                    vec![
                        Cell::text(code),
                        Cell::text(q),
                        Cell::text(&format!("{v:.2e}")),
                    ]
                })
            }),
        );
    let mut header = vec!["code", "run", "CPU-s", "within floor", "Pareto"];
    header.extend(report.quantities.iter().map(|q| q.as_str()));
    page.heading("Runs").table(
        &header,
        report.runs.iter().map(|r| {
            let mut row = vec![
                Cell::text(&r.code),
                Cell::text(&r.label),
                Cell::text(&format!("{:.1}", r.cpu_seconds)),
                Cell::text(verdict(r)),
                Cell::text(if r.pareto { "yes" } else { "" }),
            ];
            row.extend(
                report.quantities.iter().map(|q| {
                    Cell::text(&r.errors.get(q).map_or("–".into(), |e| format!("{e:.2e}")))
                }),
            );
            row
        }),
    );
    std::fs::write(out.join("index.html"), page.finish()).map_err(|e| e.to_string())
}

/// The sweep as text: the floors, each run's largest error and verdict, the cheapest settings.
pub fn table(report: &BulkSweepReport) -> String {
    let mut s = format!(
        "{}: errors against each code's finest run, t_c = {:.4e} s\n",
        report.case, report.contact_time
    );
    for (code, f) in &report.floors {
        let floors: Vec<String> = f.iter().map(|(q, v)| format!("{q} {v:.2e}")).collect();
        s.push_str(&format!("{code} floor: {}\n", floors.join(", ")));
    }
    s.push_str(&format!(
        "{:<10} {:<46} {:>9} {:>11} {:>7}  worst quantity\n",
        "code", "run", "CPU-s", "max error", "floor"
    ));
    for r in &report.runs {
        let (q, e) = r
            .errors
            .iter()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(("–", 0.0), |(q, e)| (q.as_str(), *e));
        s.push_str(&format!(
            "{:<10} {:<46} {:>9.1} {:>11.2e} {:>7}  {q}\n",
            r.code,
            r.label,
            r.cpu_seconds,
            e,
            verdict(r)
        ));
    }
    for c in &report.cheapest {
        match (&c.label, c.cpu_seconds) {
            (Some(l), Some(cpu)) => s.push_str(&format!(
                "{}: cheapest with every error within {}: {l} ({cpu:.1} CPU-s)\n",
                c.code,
                level_name(c.level)
            )),
            _ => s.push_str(&format!(
                "{}: no run has every error within {}\n",
                c.code,
                level_name(c.level)
            )),
        }
    }
    s
}
