//! `index.html` of a verify run: a front page (counts, versions and machine, the capability
//! matrix with time steps and run times, the bench table, the cheapest settings) and one
//! section per case (plots, then the check table), written with [`Page`].

use super::input::{bulk_map, bulk_sweep, cheapest, Run};
use super::page::{esc, Cell, Page};
use super::plot::{code_colour, stem, CaseFigures, HEIGHT, WIDTH};
use crate::baseline::{Change, Comparison};
use crate::outcome::{BenchReport, BenchSuite, CaseStatus, CaseVerdict, Check, CodeStatus};

/// A code's colour as CSS (the first word of `who`: "lammps vs engine" is LAMMPS's).
pub fn colour(who: &str) -> String {
    let c = code_colour(who.split_whitespace().next().unwrap_or(who));
    format!("rgb({},{},{})", c.0, c.1, c.2)
}

/// The check-table rows of one code.
pub fn check_rows(who: &str, checks: &[Check]) -> Vec<Vec<Cell>> {
    checks
        .iter()
        .map(|c| {
            vec![
                Cell::coloured(who, &colour(who)),
                Cell::text(&c.quantity),
                Cell::text(&format!("{:.6e}", c.reference)),
                Cell::text(&format!("{:.6e}", c.measured)),
                Cell::text(&format!("{:.2e}", c.error)),
                Cell::text(&format!("{:e}", c.tolerance)),
                if c.pass {
                    Cell::class("pass", "pass")
                } else {
                    Cell::class("FAIL", "fail")
                },
            ]
        })
        .collect()
}

/// The check table's header.
pub const CHECK_HEADER: [&str; 7] = [
    "code",
    "quantity",
    "reference",
    "measured",
    "rel. error",
    "tolerance",
    "result",
];

/// The scaling plots `dembench bench --scaling` writes beside its `bench.json`.
pub const SCALING_COST: &str = "scaling-cost.svg";
pub const SCALING_MEMORY: &str = "scaling-memory.svg";

/// Memory as people write it: 512 B, 3.4 MB, 1.2 GB.
pub fn bytes(b: f64) -> String {
    match b {
        b if b >= 1e9 => format!("{:.2} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        b if b >= 1e3 => format!("{:.1} kB", b / 1e3),
        b => format!("{b:.0} B"),
    }
}

/// The table of one benchmark deck.
pub fn bench_table(page: &mut Page, b: &BenchReport) {
    let first = b.results.first();
    page.heading(&format!(
        "Benchmark: {} ({} particles, {} steps)",
        b.case,
        first.map_or(0, |r| r.particles),
        first.map_or(0, |r| r.steps)
    ));
    let f = |v: Option<f64>, p: usize| v.map_or("-".into(), |v| format!("{v:.prec$e}", prec = p));
    let g = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.2}"));
    let rows = b.results.iter().map(|r| {
        vec![
            Cell::coloured(&r.code, &colour(&r.code)),
            Cell::text(&r.threads.map_or("-".into(), |t| t.to_string())),
            Cell::text(&f(r.particle_steps_per_second, 3)),
            Cell::text(&f(r.particle_steps_per_cpu_second, 3)),
            Cell::text(&g(r.engine_ratio_wall)),
            Cell::text(&g(r.engine_ratio_cpu)),
            Cell::text(&r.peak_memory_bytes.map_or("-".into(), |m| bytes(m as f64))),
            Cell::text(
                &r.bytes_per_particle()
                    .map_or("-".into(), |m| format!("{m:.0}")),
            ),
            Cell::text(r.status.word()),
        ]
    });
    page.table(
        &[
            "code",
            "threads",
            "particle-steps/s",
            "particle-steps/CPU-s",
            "engine/code (wall)",
            "engine/code (CPU)",
            "peak memory",
            "bytes/particle",
            "status",
        ],
        rows,
    );
    if !b.thread_speedup.is_empty() {
        let list: Vec<String> = b
            .thread_speedup
            .iter()
            .map(|(t, x)| format!("{t} threads: {x:.2}×"))
            .collect();
        page.paragraph(&format!(
            "Engine speed-up (wall time): {}.",
            list.join(", ")
        ));
    }
    if let Some(same) = b.identical_across_threads {
        page.paragraph(if same {
            "The engine's series is byte-identical on every thread count."
        } else {
            "The engine's series DIFFERS between thread counts."
        });
    }
}

/// Every deck of a `bench.json`, and its scaling study.
pub fn bench_suite(page: &mut Page, suite: &BenchSuite) {
    if !suite.machine.is_empty() || !suite.date.is_empty() {
        let machine: Vec<String> = suite
            .machine
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        page.paragraph(&format!("{}; {}.", suite.date, machine.join(", ")));
    }
    page.paragraph(
        "Memory: the engine's peak heap during the run above what was in use before it; an \
         external code's peak resident set (its whole process).",
    );
    for b in &suite.cases {
        bench_table(page, b);
    }
    if !suite.scaling.is_empty() {
        page.heading("Scaling");
        page.figure(
            SCALING_COST,
            WIDTH,
            HEIGHT,
            "CPU time per particle-step against the number of particles",
        );
        page.figure(
            SCALING_MEMORY,
            WIDTH,
            HEIGHT,
            "Peak memory per particle against the number of particles",
        );
        for b in &suite.scaling {
            bench_table(page, b);
        }
    }
}

/// Requested against realised restitution: every case whose dashpot is calibrated to a target
/// e, in every code that ran it.
fn restitution_table(page: &mut Page, cases: &[CaseVerdict], codes: &[&str]) {
    let rows: Vec<Vec<Cell>> = cases
        .iter()
        .filter_map(|case| {
            let s = case.summary.as_ref()?;
            let target = s.restitution_target?;
            let realised =
                |s: &crate::outcome::Summary| s.collision.as_ref().map(|c| c.restitution);
            let engine = realised(s)?;
            let mut worst = (engine / target - 1.0).abs();
            let mut row = vec![
                Cell::link(&case.name, &stem(&case.name)),
                Cell::text(&s.model),
                Cell::text(if s.limit_force { "f_n = 0" } else { "δ = 0" }),
                Cell::text(&format!("{target}")),
                Cell::text(&format!("{engine:.5}")),
            ];
            for code in codes {
                let e = case
                    .codes
                    .iter()
                    .find(|r| r.code == *code)
                    .and_then(|r| r.summary.as_ref())
                    .and_then(realised);
                if let Some(e) = e {
                    worst = worst.max((e / target - 1.0).abs());
                }
                row.push(Cell::text(&e.map_or("–".into(), |e| format!("{e:.5}"))));
            }
            row.push(Cell::text(&format!("{:.1e}", worst)));
            Some(row)
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    let mut header = vec!["case", "law", "contact ends at", "requested e", "engine"];
    header.extend(codes);
    header.push("largest |e/e_req − 1|");
    page.heading("Restitution: requested against realised")
        .paragraph(
            "Every collision whose dashpot is calibrated to a restitution (restitution_rule = \
             \"realised\", the default), with the force clamped at zero or not, in every code \
             that ran it; the residual is the integrator's O(η·Δt).",
        )
        .table(&header, rows);
}

/// A case against the baseline: its changed quantities, whether the baseline lacks it (or
/// some of its codes), or unchanged.
fn baseline_cell(b: &Comparison, case: &CaseVerdict) -> Cell {
    let changes: Vec<&Change> = b.of_case(&case.name).collect();
    let ran = std::iter::once("engine")
        .chain(case.codes.iter().map(|c| c.code.as_str()))
        .filter(|code| {
            *code == "engine" && case.summary.is_some()
                || case
                    .codes
                    .iter()
                    .any(|c| c.code == *code && c.status == CodeStatus::Finished)
        });
    let new: Vec<&str> = ran.filter(|code| !b.holds(&case.name, code)).collect();
    if !changes.is_empty() {
        let list: Vec<String> = changes
            .iter()
            .map(|c| format!("{} [{}]", c.quantity, c.code))
            .collect();
        let mut per_code: Vec<(&str, usize)> = Vec::new();
        for c in &changes {
            match per_code.iter_mut().find(|(k, _)| *k == c.code) {
                Some((_, n)) => *n += 1,
                None => per_code.push((&c.code, 1)),
            }
        }
        let counts: Vec<String> = per_code.iter().map(|(k, n)| format!("{k} {n}")).collect();
        let mut cell = Cell::titled(
            &format!("{} changed ({})", changes.len(), counts.join(", ")),
            &list.join(", "),
        );
        cell.attributes.push_str(" class=\"fail\"");
        return cell;
    }
    match new.as_slice() {
        [] => Cell::class("unchanged", "pass"),
        codes if codes.contains(&"engine") => Cell::text("not in the baseline"),
        codes => Cell::text(&format!(
            "unchanged; not in the baseline: {}",
            codes.join(", ")
        )),
    }
}

/// "the floor" for level 0, else "max(floor, 1 %)".
pub fn level_name(level: f64) -> String {
    if level == 0.0 {
        "the floor".into()
    } else {
        format!("max(floor, {} %)", super::plot::tick(level * 100.0))
    }
}

/// The bulk speed–accuracy trade: each bulk regression sweep's cheapest run per code within its
/// noise floor, max(floor, 1 %) and max(floor, 5 %), beside its finest run's cost.
fn bulk_trades(page: &mut Page, cases: &[CaseVerdict]) {
    let sweeps: Vec<_> = cases
        .iter()
        .filter_map(|c| bulk_sweep(c).map(|s| (c, s)))
        .collect();
    if sweeps.is_empty() {
        return;
    }
    page.heading("Bulk speed–accuracy").paragraph(
        "From each bulk case's regression sweep: every run's macroscopic errors against its \
         code's finest run, and the noise floor, the largest error of that run with one particle \
         moved by 1e-12 m. The cheapest run whose every error is within the level; the finest \
         run's CPU-seconds beside it.",
    );
    let rows = sweeps.iter().flat_map(|(case, s)| {
        s.cheapest.iter().map(move |c| {
            let finest = s
                .runs
                .iter()
                .find(|r| r.code == c.code && r.axis == "reference")
                .map_or("-".into(), |r| format!("{:.1}", r.cpu_seconds));
            vec![
                Cell::link(&case.name, &stem(&case.name)),
                Cell::coloured(&c.code, &colour(&c.code)),
                Cell::text(&level_name(c.level)),
                Cell::text(c.label.as_deref().unwrap_or("none")),
                Cell::text(&c.cpu_seconds.map_or("-".into(), |s| format!("{s:.1}"))),
                Cell::text(&finest),
            ]
        })
    });
    let header = [
        "case",
        "code",
        "every error within",
        "cheapest run",
        "CPU-s",
        "finest CPU-s",
    ];
    page.table(&header, rows);
}

/// The bulk stability maps: per case, code and value of the parameter, the largest Δt·ω_max
/// up to which the runs stay accurate and stable, and the first unstable one.
fn bulk_stability(page: &mut Page, cases: &[CaseVerdict]) {
    let maps: Vec<_> = cases
        .iter()
        .filter_map(|c| bulk_map(c).map(|m| (c, m)))
        .collect();
    if maps.is_empty() {
        return;
    }
    page.heading("Bulk stability").paragraph(
        "From each bulk case's regression map: one parameter at each value, run at a range of          Δt·ω_max (ω_max of that value's stiffest pair). Accurate: every macroscopic error          against the value's finest run within max(noise floor, limit). Unstable: the run          stopped or created energy.",
    );
    let tick = super::plot::tick;
    let opt = |v: Option<f64>| v.map_or("-".into(), tick);
    let rows = maps.iter().flat_map(|(case, m)| {
        m.boundaries.iter().map(move |b| {
            vec![
                Cell::link(&case.name, &stem(&case.name)),
                Cell::coloured(&b.code, &colour(&b.code)),
                Cell::text(&format!("{} = {}", m.parameter.as_str(), tick(b.value))),
                Cell::text(&opt(b.accurate_up_to)),
                Cell::text(&opt(b.stable_up_to)),
                Cell::text(&opt(b.unstable_from)),
            ]
        })
    });
    let header = [
        "case",
        "code",
        "value",
        "accurate up to Δt·ω",
        "stable up to Δt·ω",
        "unstable from Δt·ω",
    ];
    page.table(&header, rows);
}

/// The changes against the baseline, one row each, with the baseline's directory and tolerance.
fn baseline_section(page: &mut Page, b: &Comparison) {
    page.heading("Against the baseline").paragraph(&format!(
        "Every measured quantity and series column of each case and code that ran in both this \
         run and the baseline {} (verify --baseline), relative tolerance {:e}: {} of {} changed. \
         The plots draw the baseline's curves in light grey under this run's.",
        b.baseline_dir.display(),
        b.tolerance,
        b.changes.len(),
        b.compared
    ));
    if b.changes.is_empty() {
        return;
    }
    let rows = b.changes.iter().map(|c| {
        let curve = c.quantity.starts_with("curve:");
        vec![
            Cell::link(&c.case, &stem(&c.case)),
            Cell::coloured(&c.code, &colour(&c.code)),
            Cell::text(&c.quantity),
            Cell::text(&if curve {
                "-".into()
            } else {
                format!("{:e}", c.baseline)
            }),
            Cell::text(&if curve {
                "-".into()
            } else {
                format!("{:e}", c.now)
            }),
            Cell::class(
                &match c.rms {
                    Some(rms) => format!("{:.3e} (RMS {rms:.3e})", c.relative),
                    None => format!("{:.3e}", c.relative),
                },
                "fail",
            ),
        ]
    });
    page.table(
        &[
            "case",
            "code",
            "quantity",
            "baseline",
            "now",
            "relative change",
        ],
        rows,
    );
}

/// The whole page.
pub fn page(run: &Run, figures: &[CaseFigures]) -> String {
    let v = &run.verify;
    let mut page = Page::new("dembench verification");
    page.html(&format!(
        "<p><span class=\"pass\">{} passed</span>, <span class=\"fail\">{} failed</span>, <span class=\"error\">{} errors</span> of {} cases.</p>",
        v.passed,
        v.failed,
        v.errors,
        v.cases.len()
    ));
    // Versions and machine.
    page.heading("Codes and machine").table(
        &["code", "version"],
        v.versions.iter().map(|x| {
            vec![
                Cell::coloured(&x.code, &colour(&x.code)),
                Cell::text(&x.version),
            ]
        }),
    );
    page.key_values(&v.machine);
    // Capability matrix, time steps and run times.
    let codes: Vec<&str> = v
        .versions
        .iter()
        .map(|x| x.code.as_str())
        .filter(|c| *c != "engine")
        .collect();
    let mut header = vec!["case", "result", "dt [s]", "engine run [s]"];
    header.extend(&codes);
    if run.baseline.is_some() {
        header.push("against the baseline");
    }
    let rows = v.cases.iter().map(|case| {
        let (dt, wall) = case.summary.as_ref().map_or(("-".into(), "-".into()), |s| {
            (format!("{:.3e}", s.dt), format!("{:.3}", s.wall_seconds))
        });
        let class = match case.status {
            CaseStatus::Pass => "pass",
            CaseStatus::Fail => "fail",
            CaseStatus::Error => "error",
        };
        let mut row = vec![
            Cell::link(&case.name, &stem(&case.name)),
            Cell::class(case.status.word(), class),
            Cell::text(&dt),
            Cell::text(&wall),
        ];
        for code in &codes {
            let result = case.codes.iter().find(|r| r.code == *code);
            let cell = result.map_or("-".to_string(), |r| match (r.status, &r.summary) {
                (CodeStatus::Finished, Some(s)) => format!("{:.3} s", s.wall_seconds),
                (status, _) => status.word().to_string(),
            });
            let title = result.and_then(|r| r.message.clone()).unwrap_or_default();
            row.push(Cell::titled(&cell, &title));
        }
        if let Some(b) = &run.baseline {
            row.push(baseline_cell(b, case));
        }
        row
    });
    page.heading("Cases, capabilities and run times")
        .table(&header, rows);
    if let Some(b) = &run.baseline {
        baseline_section(&mut page, b);
    }
    restitution_table(&mut page, &v.cases, &codes);
    if let Some(b) = &run.bench {
        bench_suite(&mut page, b);
    }
    // The speed–accuracy trade: the cheapest setting of each case's regression dt sweep.
    let trades: Vec<_> = v
        .cases
        .iter()
        .filter_map(|c| cheapest(c).map(|t| (c, t)))
        .collect();
    if !trades.is_empty() {
        page.heading("Speed and accuracy: the cheapest setting")
            .paragraph(
            "From each case's regression dt sweep over every engine integrator: the run with the \
             fewest CPU-seconds whose every measured quantity is within the error level.",
        );
        let rows = trades.iter().flat_map(|(case, levels)| {
            levels.iter().map(|c| {
                vec![
                    Cell::link(&case.name, &stem(&case.name)),
                    Cell::text(&format!("{:.0e}", c.error)),
                    Cell::text(c.code.as_deref().unwrap_or("none reaches it")),
                    Cell::text(&c.divisions.map_or("-".into(), |n| format!("t_c/{n}"))),
                    Cell::text(&c.cpu_seconds.map_or("-".into(), |s| format!("{s:.3e}"))),
                ]
            })
        });
        page.table(&["case", "error level", "integrator", "Δt", "CPU-s"], rows);
    }
    bulk_trades(&mut page, &v.cases);
    bulk_stability(&mut page, &v.cases);
    // One section per case.
    for case in &v.cases {
        page.section(&stem(&case.name), &case.name);
        if let Some(m) = &case.message {
            page.html(&format!("<p class=\"error\">{}</p>", esc(m)));
        }
        if let Some(f) = figures.iter().find(|f| f.case == case.name) {
            for fig in &f.figures {
                page.figure(&fig.file, WIDTH, HEIGHT, &fig.caption);
            }
        }
        let mut rows = check_rows("engine", &case.checks);
        for r in &case.codes {
            rows.extend(check_rows(&r.code, &r.checks));
            rows.extend(check_rows(&format!("{} vs engine", r.code), &r.cross));
            if r.status != CodeStatus::Finished {
                rows.push(vec![
                    Cell::coloured(&r.code, &colour(&r.code)),
                    Cell::text(&format!(
                        "{}: {}",
                        r.status.word(),
                        r.message.as_deref().unwrap_or("")
                    ))
                    .spanning(6),
                ]);
            }
        }
        page.table(&CHECK_HEADER, rows).end_section();
    }
    // Figures across cases (families of staged cases, silo sweeps), after the cases.
    for f in figures
        .iter()
        .filter(|f| !v.cases.iter().any(|c| c.name == f.case))
    {
        page.section(&stem(&f.case), &f.case);
        for fig in &f.figures {
            page.figure(&fig.file, WIDTH, HEIGHT, &fig.caption);
        }
        page.end_section();
    }
    page.finish()
}
