//! The speed–accuracy trade of a bulk case: `dembench sweep dt` and `dembench sweep settings` on
//! a biaxial, cyclic, cooling, agglomeration or silo case.
//!
//! A bulk case has no closed form and is chaotic: a sheared packing or a cooling gas forgets its
//! round-off within a few hundred steps, so a run's answer is one sample of the sample's own
//! spread. The sweep therefore measures three things in every code that runs the case:
//!
//! - **The reference**: the finest run, Δt = t_c/n_ref with the case's own setting.
//! - **The noise floor**: the same run with one particle moved by 1e-12 m (`--nudge`), once per
//!   nudge. The floor of a quantity q is the largest |q_nudged − q_ref| / |q_ref| over the
//!   nudges: how far the answer moves for no physical reason.
//! - **Each setting's error**: |q − q_ref| / |q_ref| for the quantities users read (see
//!   [`macroscopic`]), and for each response curve y(x) the RMS of |y − y_ref| over the
//!   reference's abscissae relative to the reference's largest |y| (`compare::cross`'s curve
//!   difference). A temperature that falls by decades is compared point by point instead,
//!   |T/T_ref − 1|.
//!
//! A setting is **within the floor** when every error is at most that quantity's floor: then it
//! is as good as the finest run, for this sample. The sweep names the cheapest such setting by
//! CPU-seconds, and the cheapest within max(floor, 1 %) and max(floor, 5 %), for each code. The
//! Pareto front is the runs no other run of the same code beats on both CPU-seconds and the
//! largest error.
//!
//! The t_c here is π/ω of the stiffest pair (the time-step advice's, 50 × its t_c/50), so
//! Δt = t_c/n means Δt·ω_max = π/n.

use super::bulk_report::worst;
use crate::backend::Code;
pub use crate::case::schema::{macroscopic, Macroscopic};
use crate::case::schema::{Integrator, PrecisionSpec};
use crate::case::{self, build, Case};
use crate::compare::cross::{curve_difference_on, relative_curve_difference};
use crate::outcome::{BulkCheapest, BulkRun, BulkSetting, BulkSweepReport};
use crate::runner;
use crate::series::Series;
use std::collections::BTreeMap;
use std::path::Path;

/// The default n of Δt = t_c/n for a bulk dt sweep: t_c/10 to t_c/200.
pub const BULK_DIVISIONS: [f64; 5] = [10.0, 20.0, 50.0, 100.0, 200.0];

/// How far a nudge moves a particle along x [m].
pub const NUDGE: f64 = 1.0e-12;

/// Why a run is in the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Role {
    Reference,
    /// Nudged: the particle moved.
    Floor(usize),
    Sweep,
}

struct Planned {
    label: String,
    axis: &'static str,
    setting: BulkSetting,
    role: Role,
    /// Whether the external codes run it too (the reference, the floor and the Δt axis).
    externals: bool,
}

/// The runs of a bulk sweep, before any of them.
pub struct BulkPlan {
    base: Case,
    tc: f64,
    r_max: f64,
    runs: Vec<Planned>,
}

/// What `dembench sweep dt` or `sweep settings` varies on a bulk case.
#[derive(Clone, Debug, Default)]
pub struct Axes {
    /// n of Δt = t_c/n (the dt sweep's axis; in a settings sweep, the n of its settings, the
    /// case's own Δt when empty).
    pub divisions: Vec<f64>,
    pub integrators: Vec<Integrator>,
    pub precisions: Vec<PrecisionSpec>,
    /// Verlet skins as multiples of the largest radius.
    pub skins: Vec<f64>,
    pub threads: Vec<usize>,
    /// n of the reference run; the largest of `divisions` when absent.
    pub reference: Option<f64>,
    /// How many nudged runs measure the floor.
    pub nudges: usize,
    /// Whether the settings vary one at a time around the case's own (`sweep settings`) rather
    /// than Δt × integrator × precision (`sweep dt`).
    pub settings: bool,
}

fn setting_name(s: &BulkSetting) -> String {
    let p = match s.precision {
        PrecisionSpec::F64 => "",
        PrecisionSpec::F32 => "-f32",
    };
    // The case's own n is rarely whole: four digits name it.
    format!(
        "{}{p}-skin{}-t{}/dt-tc-over-{}",
        s.integrator.as_str(),
        s.skin,
        s.threads,
        crate::report::plot::tick(s.divisions)
    )
}

impl BulkPlan {
    pub fn new(path: &Path, axes: &Axes) -> Result<Self, String> {
        let base = case::load(path).map_err(|e| e.to_string())?;
        let kind = base.file.case.kind;
        if macroscopic(kind).is_none() {
            return Err(format!(
                "{}: case.kind = \"{}\" has no macroscopic quantities to sweep, expected a \
                 biaxial, cyclic, cooling, agglomeration or silo case",
                path.display(),
                kind.as_str()
            ));
        }
        let built = build::build(&base).map_err(|e| e.to_string())?;
        let tc = built
            .advice
            .map(|a| 50.0 * a.recommended)
            .ok_or_else(|| format!("{}: the case has no contact time", path.display()))?;
        let r_max = built
            .scene
            .particles
            .radius
            .iter()
            .fold(0.0f64, |m, r| m.max(*r));
        let default_skin = base.file.scene.skin.map_or(0.4, |s| s / r_max);
        let own = BulkSetting {
            divisions: tc / base.file.time.dt,
            integrator: base.file.time.integrator,
            precision: base.file.time.precision,
            skin: default_skin,
            threads: 1,
        };
        for (field, bad) in [
            ("--divisions", axes.divisions.iter().any(|n| !(*n >= 1.0))),
            ("--skins", axes.skins.iter().any(|s| !(*s > 0.0))),
            ("--threads", axes.threads.contains(&0)),
            ("--reference", axes.reference.is_some_and(|n| !(n >= 1.0))),
            ("--nudges", axes.nudges == 0),
        ] {
            if bad {
                return Err(format!(
                    "{field}: expected positive values (divisions, threads and nudges at least 1)"
                ));
            }
        }
        let n_ref = axes
            .reference
            .or_else(|| axes.divisions.iter().copied().reduce(f64::max))
            .unwrap_or(BULK_DIVISIONS[BULK_DIVISIONS.len() - 1]);
        // A settings sweep without --divisions runs at the case's own Δt.
        let own_n = (axes.settings && axes.divisions.is_empty()).then_some(own.divisions);
        let finest = axes
            .divisions
            .iter()
            .copied()
            .chain(own_n)
            .fold(0.0, f64::max);
        if finest > n_ref {
            return Err(format!(
                "--reference: expected the finest run, n at least {} (the finest Δt = t_c/n \
                 swept), got {n_ref}",
                crate::report::plot::tick(finest)
            ));
        }
        let reference = BulkSetting {
            divisions: n_ref,
            ..own.clone()
        };
        let mut runs = vec![Planned {
            label: format!("reference/{}", setting_name(&reference)),
            axis: "reference",
            setting: reference.clone(),
            role: Role::Reference,
            externals: true,
        }];
        let n = built.scene.particles.len();
        for k in 0..axes.nudges {
            // Particles spread over the packing, none at its edge.
            let particle = (n * (2 * k + 1)) / (2 * axes.nudges.max(1));
            runs.push(Planned {
                label: format!("floor/nudge-{particle}"),
                axis: "floor",
                setting: reference.clone(),
                role: Role::Floor(particle),
                externals: true,
            });
        }
        let mut sweep = |axis: &'static str, s: BulkSetting, externals: bool| {
            if s != reference && !runs.iter().any(|r| r.role == Role::Sweep && r.setting == s) {
                runs.push(Planned {
                    label: setting_name(&s),
                    axis,
                    setting: s,
                    role: Role::Sweep,
                    externals,
                });
            }
        };
        // The settings sweep's settings, and both sweeps' skins and thread counts, vary one at
        // a time from the case's own setting: at --divisions in a settings sweep, at the
        // coarsest Δt in a dt sweep (its cheapest run, already on the Δt axis).
        let at = BulkSetting {
            divisions: match axes.settings {
                true => axes.divisions.first().copied().unwrap_or(own.divisions),
                false => axes
                    .divisions
                    .iter()
                    .copied()
                    .reduce(f64::min)
                    .unwrap_or(BULK_DIVISIONS[0]),
            },
            ..own.clone()
        };
        if axes.settings {
            sweep("case", at.clone(), true);
            for i in &axes.integrators {
                sweep(
                    "integrator",
                    BulkSetting {
                        integrator: *i,
                        ..at.clone()
                    },
                    false,
                );
            }
            for p in &axes.precisions {
                sweep(
                    "precision",
                    BulkSetting {
                        precision: *p,
                        ..at.clone()
                    },
                    false,
                );
            }
        } else {
            let integrators = or_own(&axes.integrators, own.integrator);
            let precisions = or_own(&axes.precisions, own.precision);
            let divisions = if axes.divisions.is_empty() {
                BULK_DIVISIONS.to_vec()
            } else {
                axes.divisions.clone()
            };
            for i in &integrators {
                for p in &precisions {
                    for d in &divisions {
                        let s = BulkSetting {
                            divisions: *d,
                            integrator: *i,
                            precision: *p,
                            ..own.clone()
                        };
                        let first = *i == integrators[0] && *p == precisions[0];
                        sweep("dt", s, first);
                    }
                }
            }
        }
        for s in &axes.skins {
            sweep(
                "skin",
                BulkSetting {
                    skin: *s,
                    ..at.clone()
                },
                false,
            );
        }
        if !axes.threads.is_empty() || !axes.skins.is_empty() {
            // The twin of the thread counts and the skins: the case's setting.
            sweep("case", at.clone(), axes.settings);
        }
        for t in &axes.threads {
            sweep(
                "threads",
                BulkSetting {
                    threads: *t,
                    ..at.clone()
                },
                false,
            );
        }
        Ok(BulkPlan {
            base,
            tc,
            r_max,
            runs,
        })
    }

    pub fn labels(&self) -> Vec<String> {
        self.runs.iter().map(|r| r.label.clone()).collect()
    }

    /// Runs the `k`-th run under `out`, in the engine on its thread count and in the external
    /// `codes` where the run is on the Δt axis.
    pub fn run(&self, k: usize, codes: &[&dyn Code], out: &Path) -> Result<Vec<BulkRun>, String> {
        let p = &self.runs[k];
        let s = &p.setting;
        let mut c = self.base.clone();
        c.file.sweep = None;
        c.file.time.dt = self.tc / s.divisions;
        c.file.time.integrator = s.integrator;
        c.file.time.precision = s.precision;
        c.file.scene.skin = Some(s.skin * self.r_max);
        let mut built = build::build(&c).map_err(|e| e.to_string())?;
        if let Role::Floor(i) = p.role {
            built.scene.particles.position[i].x += NUDGE;
        }
        let dir = out.join(&p.label);
        eprintln!("sweep: {}, dt = {:.4e} s", p.label, c.file.time.dt);
        let codes: &[&dyn Code] = if p.externals { codes } else { &[] };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(s.threads)
            .build()
            .map_err(|e| e.to_string())?;
        let verdict = pool.install(|| runner::run_case(&c, &built, &dir, codes));
        let mut out = Vec::new();
        let nudged = match p.role {
            Role::Floor(i) => Some(i),
            _ => None,
        };
        let mut push = |code: &str, summary: Option<&crate::outcome::Summary>| {
            let Some(sum) = summary else { return };
            out.push(bulk_run(code, (&p.label, p.axis), s, nudged, sum));
        };
        push("engine", verdict.summary.as_ref());
        for r in &verdict.codes {
            push(&r.code, r.summary.as_ref());
        }
        if out.is_empty() {
            return Err(format!(
                "{}: {}",
                p.label,
                verdict.message.as_deref().unwrap_or("no code finished")
            ));
        }
        Ok(out)
    }

    /// The report of the runs (in plan order), written with its plots into `out`.
    pub fn report(&self, runs: Vec<BulkRun>, out: &Path) -> Result<BulkSweepReport, String> {
        let m = macroscopic(self.base.file.case.kind).ok_or("not a bulk sweep")?;
        let report = assess(self.base.name(), self.tc, &m, runs, out);
        super::bulk_report::write(&report, out)?;
        Ok(report)
    }
}

/// A finished run on a bulk sweep's axis, before its errors: its cost and its finite values.
pub(super) fn bulk_run(
    code: &str,
    (label, axis): (&str, &str),
    setting: &BulkSetting,
    nudged: Option<usize>,
    sum: &crate::outcome::Summary,
) -> BulkRun {
    BulkRun {
        code: code.into(),
        label: label.into(),
        axis: axis.into(),
        setting: setting.clone(),
        nudged,
        dt: sum.dt,
        steps: sum.steps,
        cpu_seconds: sum.cpu_seconds,
        wall_seconds: sum.wall_seconds,
        values: sum
            .comparable()
            .into_iter()
            .filter(|v| v.1.is_finite())
            .collect(),
        errors: BTreeMap::new(),
        within_floor: false,
        pareto: false,
    }
}

fn or_own<T: Copy>(v: &[T], own: T) -> Vec<T> {
    if v.is_empty() {
        vec![own]
    } else {
        v.to_vec()
    }
}

/// The errors of one run against the reference: its scalars, and its curves against the
/// reference's series `a` (when both series were read).
fn errors(
    m: &Macroscopic,
    run: &BulkRun,
    reference: &BulkRun,
    (a, b): (Option<&Series>, Option<Series>),
) -> BTreeMap<String, f64> {
    let mut e = BTreeMap::new();
    for q in m.scalars {
        if let (Some(v), Some(r)) = (run.values.get(*q), reference.values.get(*q)) {
            if *r != 0.0 {
                e.insert(q.to_string(), (v - r).abs() / r.abs());
            }
        }
    }
    if let (Some(a), Some(b)) = (a, b) {
        for c in m.curves {
            let d = if m.relative {
                relative_curve_difference(a, &b, c)
            } else {
                curve_difference_on(a, &b, m.x, c)
            };
            if let Some((_, rms)) = d {
                e.insert(Macroscopic::curve_quantity(c), rms);
            }
        }
    }
    e
}

/// Whether every error of a run is within max(its quantity's floor, level); never without a
/// floor.
pub fn within(floor: &BTreeMap<String, f64>, r: &BulkRun, level: f64) -> bool {
    !floor.is_empty()
        && r.errors
            .iter()
            .all(|(q, e)| *e <= floor.get(q).copied().unwrap_or(0.0).max(level))
}

/// The errors, the floors, the verdicts, the Pareto fronts and the cheapest settings.
pub fn assess(
    case: &str,
    tc: f64,
    m: &Macroscopic,
    mut runs: Vec<BulkRun>,
    out: &Path,
) -> BulkSweepReport {
    let series =
        |r: &BulkRun| Series::read_csv(&out.join(&r.label).join(&r.code).join("series.csv")).ok();
    let mut codes: Vec<String> = runs.iter().map(|r| r.code.clone()).collect();
    codes.sort();
    codes.dedup();
    let mut floors = BTreeMap::new();
    let mut cheapest = Vec::new();
    for code in &codes {
        let Some(reference) = runs
            .iter()
            .find(|r| &r.code == code && r.axis == "reference")
            .cloned()
        else {
            continue;
        };
        let reference_series = series(&reference);
        for r in runs.iter_mut().filter(|r| &r.code == code) {
            r.errors = errors(m, r, &reference, (reference_series.as_ref(), series(r)));
        }
        let mut floor: BTreeMap<String, f64> = BTreeMap::new();
        for r in runs
            .iter()
            .filter(|r| &r.code == code && r.nudged.is_some())
        {
            for (q, e) in &r.errors {
                let f = floor.entry(q.clone()).or_insert(0.0);
                *f = f.max(*e);
            }
        }
        let front: Vec<(f64, f64)> = runs
            .iter()
            .filter(|r| &r.code == code && r.nudged.is_none())
            .map(|r| (r.cpu_seconds, worst(r)))
            .collect();
        for r in runs.iter_mut().filter(|r| &r.code == code) {
            r.within_floor = within(&floor, r, 0.0);
            let (c, w) = (r.cpu_seconds, worst(r));
            r.pareto = r.nudged.is_none()
                && !front
                    .iter()
                    .any(|&(c2, w2)| c2 <= c && w2 <= w && (c2 < c || w2 < w));
        }
        for level in [0.0, 1e-2, 5e-2] {
            let best = runs
                .iter()
                .filter(|r| &r.code == code && r.nudged.is_none())
                .filter(|r| within(&floor, r, level))
                .min_by(|a, b| a.cpu_seconds.total_cmp(&b.cpu_seconds));
            cheapest.push(BulkCheapest {
                code: code.clone(),
                level,
                label: best.map(|r| r.label.clone()),
                cpu_seconds: best.map(|r| r.cpu_seconds),
            });
        }
        floors.insert(code.clone(), floor);
    }
    BulkSweepReport {
        case: case.into(),
        contact_time: tc,
        quantities: m.quantities(),
        floors,
        runs,
        cheapest,
    }
}

/// Runs the whole sweep and writes `sweep.json`, the plots and `index.html` into `out`.
pub fn sweep(
    path: &Path,
    axes: &Axes,
    codes: &[&dyn Code],
    out: &Path,
) -> Result<BulkSweepReport, String> {
    let plan = BulkPlan::new(path, axes)?;
    let mut runs = Vec::new();
    for k in 0..plan.labels().len() {
        runs.extend(plan.run(k, codes, out)?);
    }
    plan.report(runs, out)
}
