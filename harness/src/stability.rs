//! `dembench sweep stability`: one parameter of a case swept to its extremes, each run
//! classified as stable and accurate, inaccurate (a check above its tolerance), or unstable
//! (non-finite state, energy growth or an overlap beyond a sane fraction of the radius), in
//! the engine and in every external code that can represent the case.
//!
//! | parameter | what a value means | default values |
//! |---|---|---|
//! | `dt_omega` | Δt = value/ω of the stiffest contact (velocity Verlet is stable below 2) | 0.5 … 3 |
//! | `stiffness` | every stiffness (linear k, Hertz E, Luding k1, k̂2, kc) × value, Δt fixed | 1e-3 … 1e3 |
//! | `speed` | every velocity × value | 0.1 … 100 |
//! | `restitution` | e = value (linear and Hertz) | 0.01 … 1 |
//! | `friction` | μ_s = μ_d = value | 0 … 10 |
//! | `size_ratio` | the second particle's radius = the first's / value, same gap | 1 … 100 |
//! | `k1_ratio` | Luding k1 = value × k̂2 | 0.01 … 0.99 |
//! | `adhesion` | Luding kc = value × k1 | 0 … 10 |

use crate::backend::ExternalCode;
use crate::case::schema::{CaseFile, NormalSpec, UnstableDt};
use crate::case::CaseKind;
use crate::case::{self, build, Case};
use crate::report::plot::{self, Curve};
use crate::verify::{self, CodeResult};
use serde::Serialize;
use std::path::Path;

/// The parameters a stability sweep can vary.
pub const PARAMETERS: [&str; 8] = [
    "dt_omega",
    "stiffness",
    "speed",
    "restitution",
    "friction",
    "size_ratio",
    "k1_ratio",
    "adhesion",
];

/// The default values of a parameter.
pub fn default_values(parameter: &str) -> Vec<f64> {
    match parameter {
        "dt_omega" => vec![0.5, 1.0, 1.5, 1.9, 1.98, 2.02, 2.1, 2.5, 3.0],
        "stiffness" => vec![1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3],
        "speed" => vec![0.1, 1.0, 10.0, 30.0, 100.0],
        "restitution" => vec![0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0],
        "friction" => vec![0.0, 0.1, 0.5, 1.0, 3.0, 10.0],
        "size_ratio" => vec![1.0, 2.0, 5.0, 10.0, 30.0, 100.0],
        "k1_ratio" => vec![0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99],
        "adhesion" => vec![0.0, 0.1, 0.5, 1.0, 3.0, 10.0],
        _ => Vec::new(),
    }
}

/// One run of the sweep, for one code.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityRun {
    pub code: String,
    pub value: f64,
    pub dt: f64,
    /// "stable", "inaccurate", "unstable", "unsupported", "not-installed" or "error".
    pub class: String,
    pub message: Option<String>,
}

/// The sweep, as written to `stability.json`.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityReport {
    pub case: String,
    pub parameter: String,
    pub runs: Vec<StabilityRun>,
    /// Per code, the first value at which a stable run is followed by an unstable one.
    pub boundaries: Vec<(String, Option<f64>)>,
}

fn scale_stiffness(f: &mut CaseFile, x: f64) {
    match &mut f.contact.normal {
        NormalSpec::Linear { stiffness, .. } => *stiffness *= x,
        NormalSpec::Hertz { .. } => {
            for m in &mut f.materials {
                if let Some(e) = &mut m.youngs_modulus {
                    *e *= x;
                }
            }
        }
        NormalSpec::Luding { k1, k2_max, kc, .. } => {
            *k1 *= x;
            *k2_max *= x;
            *kc *= x;
        }
    }
}

/// The case with the parameter set to `value`, and Δt allowed past the stability limit.
pub fn vary(base: &Case, parameter: &str, value: f64) -> Result<Case, String> {
    let mut c = base.clone();
    // The runs of a sweep are plain runs: no sweep inside a sweep.
    c.file.sweep = None;
    c.file.time.unstable_dt = UnstableDt::Allow;
    let f = &mut c.file;
    match parameter {
        "dt_omega" => {
            let built = build::build(base).map_err(|e| e.to_string())?;
            let advice = built
                .advice
                .ok_or("the case has no contact to take ω from")?;
            // critical = 2/ω, so Δt = value/ω = value·critical/2.
            f.time.dt = value * advice.critical / 2.0;
        }
        "stiffness" => scale_stiffness(f, value),
        "speed" => {
            for p in &mut f.particles {
                p.velocity = p.velocity.map(|v| v * value);
            }
        }
        "restitution" => match &mut f.contact.normal {
            NormalSpec::Linear {
                restitution,
                damping,
                ..
            } => {
                *damping = None;
                *restitution = Some(value);
            }
            NormalSpec::Hertz { restitution, .. } => *restitution = Some(value),
            NormalSpec::Luding { .. } => return Err("restitution: not a Luding parameter".into()),
        },
        "friction" => {
            let t = f
                .contact
                .tangential
                .as_mut()
                .ok_or("friction: the case has no [contact.tangential]")?;
            t.mu_static = value;
            t.mu_dynamic = Some(value);
        }
        "size_ratio" => {
            let [a, b] = f.particles.as_mut_slice() else {
                return Err("size_ratio: needs a two-particle case".into());
            };
            let (xa, xb) = (
                engine::Vec3::from(a.position),
                engine::Vec3::from(b.position),
            );
            let d = xb - xa;
            let gap = d.norm() - a.radius - b.radius;
            b.radius = a.radius / value;
            b.position = (xa + d.normalize() * (a.radius + b.radius + gap)).into();
        }
        "k1_ratio" => match &mut f.contact.normal {
            NormalSpec::Luding { k1, k2_max, .. } => *k1 = value * *k2_max,
            _ => return Err("k1_ratio: needs Luding's law".into()),
        },
        "adhesion" => match &mut f.contact.normal {
            NormalSpec::Luding { k1, kc, .. } => *kc = value * *k1,
            _ => return Err("adhesion: needs Luding's law".into()),
        },
        other => {
            return Err(format!(
                "unknown parameter `{other}`, expected one of {}",
                PARAMETERS.join(", ")
            ))
        }
    }
    Ok(c)
}

/// A run creates energy when its kinetic (plus gravitational) energy grows by more than this
/// fraction: a collision's KE ratio above 1 + this, a bulk run's energy gain above this.
const ENERGY_GROWTH: f64 = 1e-2;

/// Whether a summary shows energy created by the integration.
fn creates_energy(s: &crate::summary::Summary) -> bool {
    let collision = s
        .collision
        .as_ref()
        .is_some_and(|c| c.kinetic_energy_after > (1.0 + ENERGY_GROWTH) * c.kinetic_energy_before);
    let bulk = s
        .bulk
        .as_ref()
        .is_some_and(|b| b.energy_gain > ENERGY_GROWTH);
    collision || bulk
}

fn classify(status: &str, message: Option<&str>, checks_pass: bool) -> &'static str {
    let unstable = message.is_some_and(|m| {
        m.contains("unstable") || m.contains("non-finite") || m.contains("creates energy")
    });
    match status {
        _ if unstable => "unstable",
        "pass" | "finished" if checks_pass => "stable",
        "pass" | "fail" | "finished" => "inaccurate",
        "unsupported" => "unsupported",
        "not-installed" => "not-installed",
        "failed" => "unstable",
        _ => "error",
    }
}

fn code_run(r: &CodeResult, value: f64, dt: f64) -> StabilityRun {
    let pass = r.checks.iter().all(|c| c.pass);
    let grows = r.summary.as_ref().is_some_and(creates_energy);
    let message = if grows {
        Some("the run creates energy".to_string())
    } else {
        r.message.clone()
    };
    StabilityRun {
        code: r.code.clone(),
        value,
        dt,
        class: classify(&r.status, message.as_deref(), pass).into(),
        message,
    }
}

/// Runs the sweep and writes `stability.json`, the map and `index.html` into `out`.
pub fn sweep(
    path: &Path,
    parameter: &str,
    values: &[f64],
    codes: &[&dyn ExternalCode],
    out: &Path,
) -> Result<StabilityReport, String> {
    let base = case::load(path).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out.join("plots")).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut runs = Vec::new();
    for &value in values {
        let c = vary(&base, parameter, value)?;
        let dir = out.join(format!("{parameter}-{value}"));
        eprintln!("stability: {parameter} = {value}");
        match build::build(&c) {
            Err(e) => runs.push(StabilityRun {
                code: "engine".into(),
                value,
                dt: c.file.time.dt,
                class: "error".into(),
                message: Some(e.to_string()),
            }),
            Ok(built) => {
                let mut v = verify::verify_built(&c, &built, &dir, codes);
                // verify leaves bulk cases to the engine (their trajectories diverge across
                // codes); a stability sweep still asks each code whether it stays stable.
                if c.file.case.kind == CaseKind::Bulk && !codes.is_empty() {
                    let refs = verify::references(&c).unwrap_or_default();
                    v.codes = verify::run_codes(&c, &built, &dir, codes, &refs, v.summary.as_ref());
                }
                let pass = v.checks.iter().all(|k| k.pass);
                let status = if v.summary.is_some() {
                    "finished"
                } else {
                    "error"
                };
                let message = if v.summary.as_ref().is_some_and(creates_energy) {
                    Some("the run creates energy".to_string())
                } else {
                    v.message.clone()
                };
                runs.push(StabilityRun {
                    code: "engine".into(),
                    value,
                    dt: c.file.time.dt,
                    class: classify(status, message.as_deref(), pass).into(),
                    message,
                });
                runs.extend(v.codes.iter().map(|r| code_run(r, value, c.file.time.dt)));
            }
        }
    }
    let mut names: Vec<String> = runs.iter().map(|r| r.code.clone()).collect();
    names.sort();
    names.dedup();
    let boundaries = names
        .iter()
        .map(|code| {
            let mine: Vec<&StabilityRun> = runs.iter().filter(|r| &r.code == code).collect();
            let b = mine
                .windows(2)
                .find(|w| w[0].class != "unstable" && w[1].class == "unstable")
                .map(|w| w[1].value);
            (code.clone(), b)
        })
        .collect();
    let report = StabilityReport {
        case: base.name().into(),
        parameter: parameter.into(),
        runs,
        boundaries,
    };
    write(&report, out)?;
    Ok(report)
}

fn class_level(class: &str) -> f64 {
    match class {
        "stable" => 0.0,
        "inaccurate" => 1.0,
        "unstable" => 2.0,
        _ => f64::NAN,
    }
}

fn write(report: &StabilityReport, out: &Path) -> Result<(), String> {
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("stability.json"), json + "\n").map_err(|e| e.to_string())?;
    let mut names: Vec<&str> = report.runs.iter().map(|r| r.code.as_str()).collect();
    names.sort();
    names.dedup();
    let curves: Vec<Curve> = names
        .iter()
        .map(|code| Curve {
            code: code.to_string(),
            points: report
                .runs
                .iter()
                .filter(|r| r.code == *code && class_level(&r.class).is_finite())
                .map(|r| (r.value, class_level(&r.class)))
                .collect(),
        })
        .collect();
    plot::line_plot(
        &out.join("plots/stability-map.svg"),
        &format!("{}: stability against {}", report.case, report.parameter),
        &format!("{} [-]", report.parameter),
        "0 stable, 1 inaccurate, 2 unstable",
        &curves,
    )?;
    let mut rows = String::new();
    for r in &report.runs {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{:.4e}</td><td>{}</td><td>{}</td></tr>\n",
            r.code,
            r.value,
            r.dt,
            r.class,
            r.message.as_deref().unwrap_or("").replace('<', "&lt;")
        ));
    }
    let html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>stability: {case}</title>\
         <style>body{{font-family:sans-serif;margin:2em}}td,th{{border:1px solid #ccc;padding:2px 8px;font-size:13px}}table{{border-collapse:collapse}}</style></head><body>\
         <h1>Stability sweep: {case}, {p}</h1><img src=\"plots/stability-map.svg\" width=\"{w}\" height=\"{h}\" alt=\"stability map\">\
         <table><tr><th>code</th><th>{p}</th><th>dt [s]</th><th>class</th><th>message</th></tr>\n{rows}</table></body></html>\n",
        case = report.case,
        p = report.parameter,
        w = plot::WIDTH,
        h = plot::HEIGHT
    );
    std::fs::write(out.join("index.html"), html).map_err(|e| e.to_string())
}

/// The sweep as text, with the boundary per code.
pub fn table(report: &StabilityReport) -> String {
    let mut s = format!(
        "{}: {}\n{:<10} {:>12} {:>12}  class\n",
        report.case, report.parameter, "code", "value", "dt [s]"
    );
    for r in &report.runs {
        s.push_str(&format!(
            "{:<10} {:>12} {:>12.4e}  {}\n",
            r.code, r.value, r.dt, r.class
        ));
    }
    for (code, b) in &report.boundaries {
        match b {
            Some(v) => s.push_str(&format!(
                "boundary ({code}): unstable from {} = {v}\n",
                report.parameter
            )),
            None => s.push_str(&format!("boundary ({code}): none in the range\n")),
        }
    }
    s
}
