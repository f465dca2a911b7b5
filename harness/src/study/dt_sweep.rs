//! `dembench sweep dt`: a case over a range of time steps, given as fractions of its contact
//! time, with the error of every measured quantity, the cost of every run, and the fitted
//! convergence order per quantity and code.
//!
//! The error is against the closed form where the case has one, else against the finest run of
//! the same code. The order is the least-squares slope of log(error) against log(Δt) over the
//! runs whose error is above round-off (1e-13). What the orders mean (velocity Verlet, dashpot
//! on the half-step velocity, as LIGGGHTS and LAMMPS):
//!
//! | quantity | expected order | why |
//! |---|---|---|
//! | restitution, durations, peaks of a damped contact | 1 | the dashpot sees v(n+½), lagging the positions by Δt/2: an O(η·Δt) error per contact |
//! | contact duration of an undamped contact | 2 | velocity Verlet's O((ω·Δt)²) period error; the zero crossings are interpolated |
//! | peaks (δ_max, F_max) of an undamped contact | ≈ 2, erratic | sampling a smooth maximum at the steps is O(Δt²) with a constant that depends on where the steps fall (fitted 2.1–2.4) |
//! | restitution and energy of an undamped contact | ≥ 2, erratic | the O(Δt²) energy error of Verlet oscillates and largely cancels over a symmetric contact |
//! | with forces clamped at zero | 1, scattered | the contact ends between two steps at a phase that changes with Δt |

use crate::backend::Code;
use crate::case::schema::{Integrator, PrecisionSpec};
use crate::case::{self, build, CaseKind};
use crate::outcome::{CaseVerdict, Cheapest, Check, Order, Summary, SweepReport, SweepRun};
use crate::reference;
use crate::report::page::{Cell, Page};
use crate::report::plot::{self, Curve};
use crate::runner;
use std::collections::BTreeMap;
use std::path::Path;

/// The default fractions: Δt = t_c/n.
pub const DEFAULT_DIVISIONS: [f64; 8] = [10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0];

/// Errors below this are round-off and are not fitted.
const ROUND_OFF: f64 = 1e-13;

/// Least-squares slope of log(y) against log(x).
pub fn fitted_order(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > ROUND_OFF)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if p.len() < 3 {
        return None;
    }
    let n = p.len() as f64;
    let (mx, my) = (
        p.iter().map(|q| q.0).sum::<f64>() / n,
        p.iter().map(|q| q.1).sum::<f64>() / n,
    );
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}

fn runs_of(verdict: &CaseVerdict, divisions: f64) -> Vec<SweepRun> {
    let mut out = Vec::new();
    let mut push = |code: &str, summary: Option<&Summary>, checks: &[Check]| {
        let Some(s) = summary else { return };
        let mut values: BTreeMap<String, f64> = s.comparable().into_iter().collect();
        values.retain(|_, v| v.is_finite());
        let errors = checks
            .iter()
            .map(|c| (c.quantity.clone(), c.error))
            .collect();
        out.push(SweepRun {
            code: code.into(),
            divisions,
            dt: s.dt,
            steps: s.steps,
            cpu_seconds: s.cpu_seconds,
            contact_steps: s.contact_steps,
            values,
            errors,
        });
    };
    push("engine", verdict.summary.as_ref(), &verdict.checks);
    for r in &verdict.codes {
        push(&r.code, r.summary.as_ref(), &r.checks);
    }
    out
}

/// An engine setting of a sweep: the integrator and the precision of the contact laws.
pub type Setting = (Integrator, PrecisionSpec);

/// The label of an engine setting: `engine/<integrator>`, with `/f32` for single precision.
pub fn setting_label(s: &Setting) -> String {
    match s.1 {
        PrecisionSpec::F64 => format!("engine/{}", s.0.as_str()),
        PrecisionSpec::F32 => format!("engine/{}/f32", s.0.as_str()),
    }
}

/// A sweep's runs, before any of them: the case, its contact time and reference, and the
/// (setting, division) pairs in order, setting by setting. Each run is independent of the
/// others, so a scheduler may spread them over jobs (the `plan` module); [`SweepPlan::report`]
/// makes the same report of the same runs however they were spread.
pub struct SweepPlan {
    base: case::Case,
    tc: f64,
    reference: &'static str,
    closed_form: bool,
    settings: Vec<Setting>,
    divisions: Vec<f64>,
}

impl SweepPlan {
    /// The plan of `dembench sweep dt`: every setting (the case's own when none is given) at
    /// each division.
    pub fn new(path: &Path, divisions: &[f64], settings: &[Setting]) -> Result<Self, String> {
        let base = case::load(path).map_err(|e| e.to_string())?;
        if base.file.case.kind == CaseKind::Bulk {
            return Err(format!(
                "{}: a dt sweep needs a case with a contact time",
                path.display()
            ));
        }
        let refs = reference::of_case(&base).unwrap_or_default();
        // t_c from the closed form, else from the time-step advice (π/ω of the stiffest
        // contact).
        let tc = refs
            .iter()
            .find(|r| r.quantity == "contact_duration")
            .map(|r| r.value)
            .or_else(|| {
                build::build(&base)
                    .ok()
                    .and_then(|b| b.advice)
                    .map(|a| 50.0 * a.recommended)
            })
            .ok_or("the case has no contact time to take fractions of")?;
        let settings = if settings.is_empty() {
            vec![(base.file.time.integrator, base.file.time.precision)]
        } else {
            settings.to_vec()
        };
        Ok(SweepPlan {
            base,
            tc,
            reference: if refs.is_empty() {
                "finest run"
            } else {
                "closed form"
            },
            closed_form: !refs.is_empty(),
            settings,
            divisions: divisions.to_vec(),
        })
    }

    /// The runs, in order: `<setting>/dt-tc-over-<n>`, also each run's folder.
    pub fn labels(&self) -> Vec<String> {
        (0..self.settings.len() * self.divisions.len())
            .map(|k| self.label(k))
            .collect()
    }

    fn label(&self, k: usize) -> String {
        let (setting, n) = self.at(k);
        let name = setting_label(setting)
            .trim_start_matches("engine/")
            .replace('/', "-");
        format!("{name}/dt-tc-over-{n}")
    }

    fn at(&self, k: usize) -> (&Setting, f64) {
        let d = self.divisions.len();
        (&self.settings[k / d], self.divisions[k % d])
    }

    /// Runs the `k`-th run under `out`: the engine with its setting, and the external `codes`
    /// with the first setting only.
    pub fn run(&self, k: usize, codes: &[&dyn Code], out: &Path) -> Result<Vec<SweepRun>, String> {
        let (setting, n) = self.at(k);
        let mut c = self.base.clone();
        // The runs of a sweep are plain runs: no sweep inside a sweep.
        c.file.sweep = None;
        c.file.time.dt = self.tc / n;
        c.file.time.integrator = setting.0;
        c.file.time.precision = setting.1;
        let built = build::build(&c).map_err(|e| e.to_string())?;
        let label = setting_label(setting);
        let dir = out.join(self.label(k));
        eprintln!(
            "sweep: {}, dt = t_c/{n} = {:.4e} s",
            self.label(k),
            c.file.time.dt
        );
        let first = k < self.divisions.len();
        let verdict = runner::run_case(&c, &built, &dir, if first { codes } else { &[] });
        let mut these = runs_of(&verdict, n);
        if self.settings.len() > 1 {
            for r in these.iter_mut().filter(|r| r.code == "engine") {
                r.code = label.clone();
            }
        }
        Ok(these)
    }

    /// The report of the runs (in plan order), written with its plots into `out`.
    pub fn report(&self, mut runs: Vec<SweepRun>, out: &Path) -> Result<SweepReport, String> {
        std::fs::create_dir_all(out.join("plots"))
            .map_err(|e| format!("{}: {e}", out.display()))?;
        let code_names: Vec<String> = {
            let mut v: Vec<String> = runs.iter().map(|r| r.code.clone()).collect();
            v.sort();
            v.dedup();
            v
        };
        if !self.closed_form {
            // Against the finest run of the same code.
            for code in &code_names {
                let finest = runs
                    .iter()
                    .filter(|r| &r.code == code)
                    .min_by(|a, b| a.dt.total_cmp(&b.dt))
                    .map(|r| r.values.clone())
                    .unwrap_or_default();
                for r in runs.iter_mut().filter(|r| &r.code == code) {
                    r.errors = r
                        .values
                        .iter()
                        .filter_map(|(q, v)| {
                            let f = finest.get(q)?;
                            (*f != 0.0).then(|| (q.clone(), (v - f).abs() / f.abs()))
                        })
                        .collect();
                }
            }
        }
        let mut orders = Vec::new();
        let quantities: Vec<String> = {
            let mut q: Vec<String> = runs.iter().flat_map(|r| r.errors.keys().cloned()).collect();
            q.sort();
            q.dedup();
            q
        };
        for code in &code_names {
            for q in &quantities {
                let pts: Vec<(f64, f64)> = runs
                    .iter()
                    .filter(|r| &r.code == code)
                    .filter_map(|r| r.errors.get(q).map(|e| (r.dt, *e)))
                    .collect();
                if let Some(order) = fitted_order(&pts) {
                    orders.push(Order {
                        code: code.clone(),
                        quantity: q.clone(),
                        order,
                        points: pts.iter().filter(|p| p.1 > ROUND_OFF).count(),
                    });
                }
            }
        }
        let cheapest = [1e-2, 1e-3]
            .iter()
            .map(|&level| {
                let best = runs
                    .iter()
                    .filter(|r| !r.errors.is_empty() && r.errors.values().all(|e| *e <= level))
                    .min_by(|a, b| a.cpu_seconds.total_cmp(&b.cpu_seconds));
                Cheapest {
                    error: level,
                    code: best.map(|r| r.code.clone()),
                    divisions: best.map(|r| r.divisions),
                    cpu_seconds: best.map(|r| r.cpu_seconds),
                }
            })
            .collect();
        let report = SweepReport {
            case: self.base.name().into(),
            reference: self.reference.into(),
            contact_time: self.tc,
            runs,
            orders,
            cheapest,
        };
        write(&report, out)?;
        Ok(report)
    }
}

/// Runs the sweep and writes `sweep.json`, the plots and `index.html` into `out`. With more than
/// one setting the engine runs with each, labelled by [`setting_label`].
pub fn dt_sweep(
    path: &Path,
    divisions: &[f64],
    codes: &[&dyn Code],
    settings: &[Setting],
    out: &Path,
) -> Result<SweepReport, String> {
    let plan = SweepPlan::new(path, divisions, settings)?;
    let mut runs = Vec::new();
    for k in 0..plan.labels().len() {
        runs.extend(plan.run(k, codes, out)?);
    }
    plan.report(runs, out)
}

/// Writes `sweep.json`, the error–Δt and error–cost plots, and `index.html`.
fn write(report: &SweepReport, out: &Path) -> Result<(), String> {
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("sweep.json"), json + "\n").map_err(|e| e.to_string())?;
    let curves = |x: &dyn Fn(&SweepRun) -> f64| -> Vec<Curve> {
        report
            .orders
            .iter()
            .map(|o| Curve {
                code: format!("{} {} (order {:.2})", o.code, o.quantity, o.order),
                points: report
                    .runs
                    .iter()
                    .filter(|r| r.code == o.code)
                    .filter_map(|r| r.errors.get(&o.quantity).map(|e| (x(r), *e)))
                    .collect(),
            })
            .collect()
    };
    let title = format!(
        "{}: error against time step ({})",
        report.case, report.reference
    );
    plot::log_plot(
        &out.join("plots/sweep-error-dt.svg"),
        &title,
        "Δt [s]",
        "relative error [-]",
        &curves(&|r| r.dt),
    )?;
    let title = format!("{}: error against cost", report.case);
    plot::log_plot(
        &out.join("plots/sweep-error-cost.svg"),
        &title,
        "cost: contacts × steps [-]",
        "relative error [-]",
        &curves(&|r| (r.contact_steps.max(r.steps)) as f64),
    )?;
    let mut page = Page::new(&format!("Time-step sweep: {}", report.case));
    page.paragraph(&format!(
        "Errors against the {}; t_c = {:.4e} s.",
        report.reference, report.contact_time
    ))
    .figure(
        "plots/sweep-error-dt.svg",
        plot::WIDTH,
        plot::HEIGHT,
        "error against dt",
    )
    .figure(
        "plots/sweep-error-cost.svg",
        plot::WIDTH,
        plot::HEIGHT,
        "error against cost",
    )
    .heading("Fitted orders")
    .table(
        &["code", "quantity", "order", "points"],
        report.orders.iter().map(|o| {
            vec![
                Cell::text(&o.code),
                Cell::text(&o.quantity),
                Cell::text(&format!("{:.3}", o.order)),
                Cell::text(&o.points.to_string()),
            ]
        }),
    );
    std::fs::write(out.join("index.html"), page.finish()).map_err(|e| e.to_string())
}

/// The order table as text.
pub fn table(report: &SweepReport) -> String {
    let mut s = format!(
        "{}: errors against the {}, t_c = {:.4e} s\n{:<10} {:<24} {:>8} {:>7}\n",
        report.case, report.reference, report.contact_time, "code", "quantity", "order", "points"
    );
    for o in &report.orders {
        s.push_str(&format!(
            "{:<10} {:<24} {:>8.3} {:>7}\n",
            o.code, o.quantity, o.order, o.points
        ));
    }
    for c in &report.cheapest {
        match (&c.code, c.divisions, c.cpu_seconds) {
            (Some(code), Some(n), Some(cpu)) => s.push_str(&format!(
                "cheapest to reach {:.0e} on every quantity: {code} at dt = t_c/{n} ({cpu:.3e} CPU-s)\n",
                c.error
            )),
            _ => s.push_str(&format!(
                "no setting reaches {:.0e} on every quantity\n",
                c.error
            )),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [1e-3, 2e-3, 4e-3, 8e-3]
            .iter()
            .map(|&x: &f64| (x, 3.0 * x.powi(2)))
            .collect();
        assert!((fitted_order(&pts).unwrap() - 2.0).abs() < 1e-12);
        // Round-off points are left out.
        let mut with_floor = pts.clone();
        with_floor.push((1e-4, 1e-16));
        assert!((fitted_order(&with_floor).unwrap() - 2.0).abs() < 1e-12);
        assert!(fitted_order(&pts[..2]).is_none());
    }
}
