//! `dembench sweep stability`: one parameter of a case swept to its extremes, each run
//! classified as stable and accurate, inaccurate (a check above its tolerance), or unstable
//! (non-finite state, energy growth or an overlap beyond a sane fraction of the radius), in
//! the engine and in every external code that can represent the case.
//!
//! | parameter | what a value means | default values |
//! |---|---|---|
//! | `dt_omega` | Δt = value/ω of the stiffest contact (velocity Verlet is stable below 2) | 0.5 … 3 |
//! | `stiffness` | every stiffness (linear k, Hertz E, Luding k1, k̂2, kc) × value, Δt fixed | 1e-3 … 1e3 |
//! | `speed` | every velocity × value (a gas's temperatures × value²) | 0.1 … 100 |
//! | `restitution` | e = value (linear and Hertz) | 0.01 … 1 |
//! | `friction` | μ_s = μ_d = value | 0 … 10 |
//! | `size_ratio` | the second particle's radius = the first's / value, same gap; in a gas, every second particle's | 1 … 100 |
//! | `k1_ratio` | Luding k1 = value × k̂2 | 0.01 … 0.99 |
//! | `adhesion` | Luding kc = value × k1 | 0 … 10 |

use crate::backend::Code;
use crate::case::schema::{CaseFile, Parameter, UnstableDt};
use crate::case::{self, build, Case, CaseKind};
use crate::outcome::{
    CaseVerdict, CodeResult, CodeStatus, Failure, StabilityClass, StabilityReport, StabilityRun,
    Summary,
};
use crate::reference;
use crate::report::page::{Cell, Page};
use crate::report::plot::{self, Curve};
use crate::runner;
use engine::contact::{NormalModel, TangentialModel};
use std::path::Path;

/// The default values of a parameter.
pub fn default_values(parameter: Parameter) -> Vec<f64> {
    match parameter {
        Parameter::DtOmega => vec![0.5, 1.0, 1.5, 1.9, 1.98, 2.02, 2.1, 2.5, 3.0],
        Parameter::Stiffness => vec![1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3],
        Parameter::Speed => vec![0.1, 1.0, 10.0, 30.0, 100.0],
        Parameter::Restitution => vec![0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0],
        Parameter::Friction => vec![0.0, 0.1, 0.5, 1.0, 3.0, 10.0],
        Parameter::SizeRatio => vec![1.0, 2.0, 5.0, 10.0, 30.0, 100.0],
        Parameter::K1Ratio => vec![0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99],
        Parameter::Adhesion => vec![0.0, 0.1, 0.5, 1.0, 3.0, 10.0],
    }
}

fn scale_stiffness(f: &mut CaseFile, x: f64) -> Result<(), String> {
    match &mut f.contact.normal {
        NormalModel::Linear(p) => p.stiffness *= x,
        NormalModel::Hertz(_) => {
            for m in &mut f.materials {
                if let Some(e) = &mut m.youngs_modulus {
                    *e *= x;
                }
            }
        }
        NormalModel::Luding(p) => {
            p.k1 *= x;
            p.k2_max *= x;
            p.kc *= x;
        }
        other => {
            return Err(format!(
                "stiffness: not mapped for the {} law",
                other.name()
            ))
        }
    }
    Ok(())
}

/// The case with the parameter set to `value`, and Δt allowed past the stability limit.
pub fn vary(base: &Case, parameter: Parameter, value: f64) -> Result<Case, String> {
    let mut c = base.clone();
    // The runs of a sweep are plain runs: no sweep inside a sweep.
    c.file.sweep = None;
    c.file.time.unstable_dt = UnstableDt::Allow;
    let f = &mut c.file;
    match parameter {
        Parameter::DtOmega => {
            let built = build::build(base).map_err(|e| e.to_string())?;
            let advice = built
                .advice
                .ok_or("the case has no contact to take ω from")?;
            // critical = 2/ω, so Δt = value/ω = value·critical/2.
            f.time.dt = value * advice.critical / 2.0;
        }
        Parameter::Stiffness => scale_stiffness(f, value)?,
        Parameter::Speed => {
            for p in &mut f.particles {
                p.velocity = p.velocity.map(|v| v * value);
            }
            // A gas's velocities are drawn at build: its temperatures scale with the square.
            if let Some(g) = &mut f.gas {
                g.temperature *= value * value;
                g.spin_temperature *= value * value;
            }
        }
        Parameter::Restitution => match &mut f.contact.normal {
            NormalModel::Linear(p) => {
                p.damping = None;
                p.restitution = Some(value);
            }
            NormalModel::Hertz(p) => p.restitution = Some(value),
            other => {
                return Err(format!(
                    "restitution: not a parameter of the {} law",
                    other.name()
                ))
            }
        },
        Parameter::Friction => {
            let Some(TangentialModel::Sliding(t)) = f.contact.tangential.as_mut() else {
                return Err("friction: the case has no [contact.tangential]".into());
            };
            t.mu_static = value;
            t.mu_dynamic = Some(value);
        }
        Parameter::SizeRatio if f.gas.is_some() => {
            // A bidisperse gas: every second particle r/value, of a material of its own (the
            // gas's, copied) so that every material has one size.
            let g = f.gas.as_mut().ok_or("size_ratio: no gas")?;
            g.size_ratio = Some(value);
            if g.small_material.is_none() && value != 1.0 {
                let name = format!("{}-small", g.material);
                let m = f
                    .materials
                    .iter()
                    .find(|m| m.name == g.material)
                    .ok_or("size_ratio: the gas's material is not defined")?;
                let small = crate::case::schema::MaterialSpec {
                    name: name.clone(),
                    ..m.clone()
                };
                f.materials.push(small);
                g.small_material = Some(name);
            }
        }
        Parameter::SizeRatio => {
            let [a, b] = f.particles.as_mut_slice() else {
                return Err("size_ratio: needs a two-particle case or a [gas]".into());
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
        Parameter::K1Ratio => match &mut f.contact.normal {
            NormalModel::Luding(p) => p.k1 = value * p.k2_max,
            _ => return Err("k1_ratio: needs Luding's law".into()),
        },
        Parameter::Adhesion => match &mut f.contact.normal {
            NormalModel::Luding(p) => p.kc = value * p.k1,
            _ => return Err("adhesion: needs Luding's law".into()),
        },
    }
    Ok(c)
}

/// A run creates energy when its kinetic (plus gravitational) energy grows by more than this
/// fraction: a collision's KE ratio above 1 + this, a bulk run's energy gain above this.
pub(super) const ENERGY_GROWTH: f64 = 1e-2;

/// Whether a summary shows energy created by the integration.
pub(super) fn creates_energy(s: &Summary) -> bool {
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

const CREATES_ENERGY: &str = "the run creates energy";

/// The class of a finished run: unstable if it created energy, else by its checks.
fn finished(summary: &Summary, checks_pass: bool) -> StabilityClass {
    if creates_energy(summary) {
        StabilityClass::Unstable
    } else if checks_pass {
        StabilityClass::Stable
    } else {
        StabilityClass::Inaccurate
    }
}

/// One run: its class, and the message that says why (energy created, or the run's own).
fn stability_run(
    code: &str,
    (value, dt): (f64, f64),
    class: StabilityClass,
    summary: Option<&Summary>,
    message: &Option<String>,
) -> StabilityRun {
    let grows = summary.is_some_and(creates_energy);
    StabilityRun {
        code: code.into(),
        value,
        dt,
        class,
        message: if grows {
            Some(CREATES_ENERGY.into())
        } else {
            message.clone()
        },
    }
}

/// The engine's run of one value.
fn engine_run(v: &CaseVerdict, value: f64, dt: f64) -> StabilityRun {
    let pass = v.checks.iter().all(|k| k.pass);
    let class = match (&v.summary, v.failure) {
        (_, Some(Failure::Unstable)) => StabilityClass::Unstable,
        (Some(s), _) => finished(s, pass),
        (None, _) => StabilityClass::Error,
    };
    stability_run("engine", (value, dt), class, v.summary.as_ref(), &v.message)
}

/// An external code's run of one value: a failed run counts as unstable (the codes stop on
/// lost or non-finite atoms).
fn code_run(r: &CodeResult, value: f64, dt: f64) -> StabilityRun {
    let pass = r.checks.iter().all(|c| c.pass);
    let class = match (r.status, &r.summary) {
        (CodeStatus::Finished, Some(s)) => finished(s, pass),
        (CodeStatus::Finished, None) => StabilityClass::Error,
        (CodeStatus::Failed, _) => StabilityClass::Unstable,
        (CodeStatus::Unsupported, _) => StabilityClass::Unsupported,
        (CodeStatus::NotInstalled, _) => StabilityClass::NotInstalled,
    };
    stability_run(&r.code, (value, dt), class, r.summary.as_ref(), &r.message)
}

/// A stability sweep's runs, before any of them: the case, the parameter and its values in
/// order. Each run is independent of the others, so a scheduler may spread them over jobs (the
/// `plan` module); [`StabilityPlan::report`] makes the same report of the same runs however
/// they were spread.
pub struct StabilityPlan {
    base: Case,
    parameter: Parameter,
    values: Vec<f64>,
}

impl StabilityPlan {
    pub fn new(path: &Path, parameter: Parameter, values: &[f64]) -> Result<Self, String> {
        let base = case::load(path).map_err(|e| e.to_string())?;
        // Every value is varied now, so a value the case cannot take is refused before any
        // run (or any share) starts.
        for &value in values {
            vary(&base, parameter, value)?;
        }
        Ok(StabilityPlan {
            base,
            parameter,
            values: values.to_vec(),
        })
    }

    /// The runs, in order: `<parameter>-<value>`, also each run's folder.
    pub fn labels(&self) -> Vec<String> {
        self.values.iter().map(|&v| self.label(v)).collect()
    }

    fn label(&self, value: f64) -> String {
        format!("{}-{value}", self.parameter.as_str())
    }

    /// Runs the `k`-th value under `out`, in the engine and the `codes`.
    pub fn run(
        &self,
        k: usize,
        codes: &[&dyn Code],
        out: &Path,
    ) -> Result<Vec<StabilityRun>, String> {
        let value = self.values[k];
        let c = vary(&self.base, self.parameter, value)?;
        let dir = out.join(self.label(value));
        eprintln!("stability: {} = {value}", self.parameter.as_str());
        let dt = c.file.time.dt;
        let mut runs = Vec::new();
        match build::build(&c) {
            Err(e) => runs.push(StabilityRun {
                code: "engine".into(),
                value,
                dt,
                class: StabilityClass::Error,
                message: Some(e.to_string()),
            }),
            Ok(built) => {
                let mut v = runner::run_case(&c, &built, &dir, codes);
                // A run leaves bulk cases to the engine (their trajectories diverge across
                // codes); a stability sweep still asks each code whether it stays stable.
                if c.file.case.kind == CaseKind::Bulk && !codes.is_empty() {
                    let refs = reference::of_case(&c).unwrap_or_default();
                    v.codes = runner::run_codes(&c, &built, &dir, codes, &refs, v.summary.as_ref());
                }
                runs.push(engine_run(&v, value, dt));
                runs.extend(v.codes.iter().map(|r| code_run(r, value, dt)));
            }
        }
        Ok(runs)
    }

    /// The report of the runs (in plan order), with each code's boundary, written with its map
    /// and page into `out`.
    pub fn report(&self, runs: Vec<StabilityRun>, out: &Path) -> Result<StabilityReport, String> {
        std::fs::create_dir_all(out.join("plots"))
            .map_err(|e| format!("{}: {e}", out.display()))?;
        let mut names: Vec<String> = runs.iter().map(|r| r.code.clone()).collect();
        names.sort();
        names.dedup();
        let boundaries = names
            .iter()
            .map(|code| {
                let mine: Vec<&StabilityRun> = runs.iter().filter(|r| &r.code == code).collect();
                let b = mine
                    .windows(2)
                    .find(|w| {
                        w[0].class != StabilityClass::Unstable
                            && w[1].class == StabilityClass::Unstable
                    })
                    .map(|w| w[1].value);
                (code.clone(), b)
            })
            .collect();
        let report = StabilityReport {
            case: self.base.name().into(),
            parameter: self.parameter,
            runs,
            boundaries,
        };
        write(&report, out)?;
        Ok(report)
    }
}

/// Runs the sweep and writes `stability.json`, the map and `index.html` into `out`.
pub fn sweep(
    path: &Path,
    parameter: Parameter,
    values: &[f64],
    codes: &[&dyn Code],
    out: &Path,
) -> Result<StabilityReport, String> {
    let plan = StabilityPlan::new(path, parameter, values)?;
    let mut runs = Vec::new();
    for k in 0..values.len() {
        runs.extend(plan.run(k, codes, out)?);
    }
    plan.report(runs, out)
}

/// The map's height of a class: 0 stable, 1 inaccurate, 2 unstable.
fn class_level(class: StabilityClass) -> Option<f64> {
    match class {
        StabilityClass::Stable => Some(0.0),
        StabilityClass::Inaccurate => Some(1.0),
        StabilityClass::Unstable => Some(2.0),
        _ => None,
    }
}

fn write(report: &StabilityReport, out: &Path) -> Result<(), String> {
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("stability.json"), json + "\n").map_err(|e| e.to_string())?;
    let mut names: Vec<&str> = report.runs.iter().map(|r| r.code.as_str()).collect();
    names.sort();
    names.dedup();
    let p = report.parameter.as_str();
    let curves: Vec<Curve> = names
        .iter()
        .map(|code| Curve {
            code: code.to_string(),
            points: report
                .runs
                .iter()
                .filter(|r| r.code == *code)
                .filter_map(|r| class_level(r.class).map(|y| (r.value, y)))
                .collect(),
        })
        .collect();
    plot::line_plot(
        &out.join("plots/stability-map.svg"),
        &format!("{}: stability against {p}", report.case),
        &format!("{p} [-]"),
        "0 stable, 1 inaccurate, 2 unstable",
        &curves,
    )?;
    let mut page = Page::new(&format!("Stability sweep: {}, {p}", report.case));
    page.figure(
        "plots/stability-map.svg",
        plot::WIDTH,
        plot::HEIGHT,
        "stability map",
    )
    .table(
        &["code", p, "dt [s]", "class", "message"],
        report.runs.iter().map(|r| {
            vec![
                Cell::text(&r.code),
                Cell::text(&r.value.to_string()),
                Cell::text(&format!("{:.4e}", r.dt)),
                Cell::text(r.class.word()),
                Cell::text(r.message.as_deref().unwrap_or("")),
            ]
        }),
    );
    std::fs::write(out.join("index.html"), page.finish()).map_err(|e| e.to_string())
}

/// The sweep as text, with the boundary per code.
pub fn table(report: &StabilityReport) -> String {
    let p = report.parameter.as_str();
    let mut s = format!(
        "{}: {p}\n{:<10} {:>12} {:>12}  class\n",
        report.case, "code", "value", "dt [s]"
    );
    for r in &report.runs {
        s.push_str(&format!(
            "{:<10} {:>12} {:>12.4e}  {}\n",
            r.code,
            r.value,
            r.dt,
            r.class.word()
        ));
    }
    for (code, b) in &report.boundaries {
        match b {
            Some(v) => s.push_str(&format!("boundary ({code}): unstable from {p} = {v}\n")),
            None => s.push_str(&format!("boundary ({code}): none in the range\n")),
        }
    }
    s
}
