//! `index.html`: a front page (counts, capability matrix, versions and machine, time steps and
//! run times, the bench table) and one section per case (plots, then the check table). The page
//! loads nothing from the network: styles are inline and the plots are SVG files beside it.

use super::input::{Check, Run};
use super::plot::{code_colour, CaseFigures};
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn colour(code: &str) -> String {
    let c = code_colour(code.split_whitespace().next().unwrap_or(code));
    format!("rgb({},{},{})", c.0, c.1, c.2)
}

fn check_rows(out: &mut String, who: &str, checks: &[Check]) {
    for c in checks {
        let _ = writeln!(
            out,
            "<tr><td style=\"color:{}\">{}</td><td>{}</td><td>{:.6e}</td><td>{:.6e}</td><td>{:.2e}</td><td>{:e}</td><td class=\"{}\">{}</td></tr>",
            colour(who),
            esc(who),
            esc(&c.quantity),
            c.reference,
            c.measured,
            c.error,
            c.tolerance,
            if c.pass { "pass" } else { "fail" },
            if c.pass { "pass" } else { "FAIL" }
        );
    }
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em;max-width:1400px}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:2px 8px;\
font-size:13px;text-align:left}th{background:#f3f3f3}.pass{color:#1a7f37}.fail{color:#cf222e;\
font-weight:bold}.error{color:#9a6700;font-weight:bold}figure{display:inline-block;margin:0.5em}\
figcaption{font-size:12px;color:#555}section{border-top:2px solid #ddd;margin-top:2em}";

/// The whole page.
pub fn page(run: &Run, figures: &[CaseFigures]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>dembench verification</title><style>{STYLE}</style></head><body>\n"
    );
    let _ = writeln!(
        h,
        "<h1>dembench verification</h1>\n<p><span class=\"pass\">{} passed</span>, <span class=\"fail\">{} failed</span>, <span class=\"error\">{} errors</span> of {} cases.</p>",
        run.passed,
        run.failed,
        run.errors,
        run.cases.len()
    );
    // Versions and machine.
    h.push_str("<h2>Codes and machine</h2>\n<table><tr><th>code</th><th>version</th></tr>\n");
    for v in &run.versions {
        let _ = writeln!(
            h,
            "<tr><td style=\"color:{}\">{}</td><td>{}</td></tr>",
            colour(&v.code),
            esc(&v.code),
            esc(&v.version)
        );
    }
    h.push_str("</table>\n<table>");
    for (k, v) in &run.machine {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
    }
    h.push_str("</table>\n");
    // Capability matrix, time steps and run times.
    let codes: Vec<String> = run
        .versions
        .iter()
        .map(|v| v.code.clone())
        .filter(|c| c != "engine")
        .collect();
    h.push_str("<h2>Cases, capabilities and run times</h2>\n<table><tr><th>case</th><th>result</th><th>dt [s]</th><th>engine run [s]</th>");
    for c in &codes {
        let _ = write!(h, "<th style=\"color:{}\">{}</th>", colour(c), esc(c));
    }
    h.push_str("</tr>\n");
    for case in &run.cases {
        let (dt, wall) = case.summary.as_ref().map_or(("-".into(), "-".into()), |s| {
            (format!("{:.3e}", s.dt), format!("{:.3}", s.wall_seconds))
        });
        let class = match case.status.as_str() {
            "pass" => "pass",
            "fail" => "fail",
            _ => "error",
        };
        let _ = write!(
            h,
            "<tr><td><a href=\"#{}\">{}</a></td><td class=\"{class}\">{}</td><td>{dt}</td><td>{wall}</td>",
            super::plot::stem(&case.name),
            esc(&case.name),
            esc(&case.status)
        );
        for code in &codes {
            let cell = case
                .codes
                .iter()
                .find(|r| &r.code == code)
                .map_or("-".to_string(), |r| match (&r.status[..], &r.summary) {
                    ("finished", Some(s)) => format!("{:.3} s", s.wall_seconds),
                    (status, _) => status.to_string(),
                });
            let title = case
                .codes
                .iter()
                .find(|r| &r.code == code)
                .and_then(|r| r.message.clone())
                .unwrap_or_default();
            let _ = write!(h, "<td title=\"{}\">{}</td>", esc(&title), esc(&cell));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    // Bench.
    if let Some(b) = &run.bench {
        let _ = writeln!(h, "<h2>Benchmark: {}</h2>\n<table><tr><th>code</th><th>particle-steps/s</th><th>particle-steps/CPU-s</th><th>engine/code (wall)</th><th>engine/code (CPU)</th><th>status</th></tr>", esc(&b.case));
        let f =
            |v: Option<f64>, p: usize| v.map_or("-".into(), |v| format!("{v:.prec$e}", prec = p));
        for r in &b.results {
            let _ = writeln!(
                h,
                "<tr><td style=\"color:{}\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                colour(&r.code),
                esc(&r.code),
                f(r.particle_steps_per_second, 3),
                f(r.particle_steps_per_cpu_second, 3),
                f(r.engine_ratio_wall, 2),
                f(r.engine_ratio_cpu, 2),
                esc(&r.status)
            );
        }
        h.push_str("</table>\n");
    }
    // The speed–accuracy trade: the cheapest setting of each case's regression dt sweep.
    let trades: Vec<_> = run
        .cases
        .iter()
        .filter_map(|c| super::input::cheapest(c).map(|t| (c, t)))
        .collect();
    if !trades.is_empty() {
        h.push_str(
            "<h2>Speed and accuracy: the cheapest setting</h2>\n<p>From each case's regression dt \
             sweep over every engine integrator: the run with the fewest CPU-seconds whose every \
             measured quantity is within the error level.</p>\n<table><tr><th>case</th>\
             <th>error level</th><th>integrator</th><th>Δt</th><th>CPU-s</th></tr>\n",
        );
        for (case, levels) in trades {
            for c in levels {
                let _ = writeln!(
                    h,
                    "<tr><td><a href=\"#{}\">{}</a></td><td>{:.0e}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    super::plot::stem(&case.name),
                    esc(&case.name),
                    c.error,
                    esc(c.code.as_deref().unwrap_or("none reaches it")),
                    c.divisions.map_or("-".into(), |n| format!("t_c/{n}")),
                    c.cpu_seconds.map_or("-".into(), |s| format!("{s:.3e}"))
                );
            }
        }
        h.push_str("</table>\n");
    }
    // One section per case.
    for case in &run.cases {
        let _ = writeln!(
            h,
            "<section id=\"{}\"><h2>{}</h2>",
            super::plot::stem(&case.name),
            esc(&case.name)
        );
        if let Some(m) = &case.message {
            let _ = writeln!(h, "<p class=\"error\">{}</p>", esc(m));
        }
        if let Some(f) = figures.iter().find(|f| f.case == case.name) {
            for fig in &f.figures {
                let _ = writeln!(
                    h,
                    "<figure><img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                    esc(&fig.file),
                    super::plot::WIDTH,
                    super::plot::HEIGHT,
                    esc(&fig.caption),
                    esc(&fig.caption)
                );
            }
        }
        h.push_str("<table><tr><th>code</th><th>quantity</th><th>reference</th><th>measured</th><th>rel. error</th><th>tolerance</th><th>result</th></tr>\n");
        check_rows(&mut h, "engine", &case.checks);
        for r in &case.codes {
            check_rows(&mut h, &r.code, &r.checks);
            check_rows(&mut h, &format!("{} vs engine", r.code), &r.cross);
            if r.status != "finished" {
                let _ = writeln!(
                    h,
                    "<tr><td style=\"color:{}\">{}</td><td colspan=\"6\">{}: {}</td></tr>",
                    colour(&r.code),
                    esc(&r.code),
                    esc(&r.status),
                    esc(r.message.as_deref().unwrap_or(""))
                );
            }
        }
        h.push_str("</table></section>\n");
    }
    // After loading, record on <body> whether every plot loaded and at what size, for the
    // browser test and for anyone checking the page by script.
    h.push_str(
        "<script>window.addEventListener('load',function(){var imgs=Array.prototype.slice.call(document.images);\
         var bad=imgs.filter(function(i){return !i.complete||i.naturalWidth===0;});\
         document.body.setAttribute('data-plots',bad.length?'broken '+bad.map(function(i){return i.getAttribute('src');}).join(' '):\
         'ok '+imgs.length+' '+imgs.map(function(i){return i.naturalWidth+'x'+i.naturalHeight;}).join(' '));});</script>\n",
    );
    h.push_str("</body></html>\n");
    h
}
