//! `dembench sweep map CASE`: a bulk case's stability map. One parameter taken to its extremes
//! (a gas's size ratio, the impact speed, Luding's k1/k̂2 or kc/k1), each value run at a range
//! of Δt·ω_max in the engine and in every external code that runs the case.
//!
//! ω_max = √(k/m*) of the stiffest pair of each value's scene (the time-step advice's: the two
//! lightest particles, the law's stiffness at the largest overlap the scene can reach), so the
//! map's Δt follows the parameter: a gas of size ratio 10 has ω_max √1000 times its equal
//! gas's. Velocity Verlet on one undamped spring is stable below Δt·ω = 2.
//!
//! Each run is classified, per code:
//!
//! - **unstable**: the run stopped (the engine's typed instability, an external code's lost or
//!   non-finite atoms) or created energy (the kinetic plus gravitational energy grew by more
//!   than 1 % of its start);
//! - **inaccurate**: it finished, but a macroscopic answer (the bulk sweep's quantities, see
//!   [`macroscopic`]) moved from the value's finest run (the smallest Δt·ω_max) of the same code
//!   by more than max(noise floor, limit). The floor is measured as in the bulk sweep: the
//!   finest run again with one particle moved by 1e-12 m;
//! - **stable**: finished and accurate.
//!
//! Per code and value the map gives the largest Δt·ω_max up to which every run is accurate, up
//! to which none is unstable, and the first unstable one.

use super::bulk_sweep::{assess, within, NUDGE};
use super::stability::{creates_energy, vary, ENERGY_GROWTH};
use crate::backend::Code;
use crate::case::schema::SweepSpec;
use crate::case::schema::{macroscopic, Parameter};
use crate::case::{self, build, Case};
use crate::outcome::{
    BulkMapReport, BulkRun, BulkSetting, Check, CodeStatus, Failure, MapBoundary, MapRun,
    StabilityClass, Summary,
};
use crate::report::plot::tick;
use crate::runner;
use crate::series::Series;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

/// The default Δt·ω_max of a map: from the accurate to past Verlet's limit of 2.
pub const DT_OMEGA: [f64; 8] = [0.1, 0.3, 0.6, 1.0, 1.5, 1.9, 2.1, 2.5];

/// What a map varies, and how it judges accuracy.
#[derive(Clone, Debug)]
pub struct MapSpec {
    pub parameter: Parameter,
    pub values: Vec<f64>,
    /// Δt·ω_max of each run; the smallest is each value's reference.
    pub dt_omega: Vec<f64>,
    /// Runs with one particle nudged, per value: the noise floor.
    pub nudges: usize,
    /// An error within max(floor, limit) is accurate.
    pub limit: f64,
}

struct Cell {
    value: usize,
    dt_omega: f64,
    /// The particle a floor run moves.
    nudge: Option<usize>,
    label: String,
}

/// The runs of a map, before any of them.
pub struct MapPlan {
    base: Case,
    spec: MapSpec,
    /// Per value: its case and 2/ω_max.
    scenes: Vec<(Case, f64)>,
    cells: Vec<Cell>,
}

/// One finished run: its map entry, and the bulk run its errors are measured on.
pub struct Done {
    map: MapRun,
    bulk: Option<BulkRun>,
}

impl MapPlan {
    pub fn new(path: &Path, mut spec: MapSpec) -> Result<Self, String> {
        let base = case::load(path).map_err(|e| e.to_string())?;
        let kind = base.file.case.kind;
        if macroscopic(kind).is_none() {
            return Err(format!(
                "{}: case.kind = \"{}\": a stability map needs a biaxial, cyclic, cooling, \
                 agglomeration or silo case (use `sweep stability` for the others)",
                path.display(),
                kind.as_str()
            ));
        }
        if spec.parameter == Parameter::DtOmega {
            return Err("--parameter: dt_omega is the map's other axis; expected another".into());
        }
        for (field, bad) in [
            ("--values", spec.values.is_empty()),
            (
                "--dt-omega",
                spec.dt_omega.is_empty() || spec.dt_omega.iter().any(|d| !(*d > 0.0)),
            ),
            ("--nudges", spec.nudges == 0),
            ("--limit", !(spec.limit >= 0.0 && spec.limit.is_finite())),
        ] {
            if bad {
                return Err(format!(
                    "{field}: expected positive values (Δt·ω_max above 0, at least one nudge, a \
                     limit of 0 or more)"
                ));
            }
        }
        spec.dt_omega.sort_by(f64::total_cmp);
        spec.dt_omega.dedup();
        let mut scenes = Vec::new();
        let mut cells = Vec::new();
        for (i, &value) in spec.values.iter().enumerate() {
            let c = vary(&base, spec.parameter, value)?;
            let built = build::build(&c).map_err(|e| e.to_string())?;
            let critical = built
                .advice
                .ok_or("the case has no contact to take ω from")?
                .critical;
            let tag = format!("{}-{value}", spec.parameter.as_str());
            for &d in &spec.dt_omega {
                cells.push(Cell {
                    value: i,
                    dt_omega: d,
                    nudge: None,
                    label: format!("{tag}/dt-omega-{d}"),
                });
            }
            let n = built.scene.particles.len();
            for k in 0..spec.nudges {
                let particle = (n * (2 * k + 1)) / (2 * spec.nudges);
                cells.push(Cell {
                    value: i,
                    dt_omega: spec.dt_omega[0],
                    nudge: Some(particle),
                    label: format!("{tag}/floor-nudge-{particle}"),
                });
            }
            scenes.push((c, critical));
        }
        Ok(MapPlan {
            base,
            spec,
            scenes,
            cells,
        })
    }

    pub fn labels(&self) -> Vec<String> {
        self.cells.iter().map(|c| c.label.clone()).collect()
    }

    /// Runs the `k`-th cell under `out`, in the engine and the `codes`.
    pub fn run(&self, k: usize, codes: &[&dyn Code], out: &Path) -> Result<Vec<Done>, String> {
        let cell = &self.cells[k];
        let value = self.spec.values[cell.value];
        let (scene, critical) = &self.scenes[cell.value];
        let mut c = scene.clone();
        // critical = 2/ω, so Δt = (Δt·ω)/ω = dt_omega·critical/2.
        c.file.time.dt = cell.dt_omega * critical / 2.0;
        let mut built = build::build(&c).map_err(|e| e.to_string())?;
        if let Some(i) = cell.nudge {
            built.scene.particles.position[i].x += NUDGE;
        }
        let dir = out.join(&cell.label);
        eprintln!("map: {}, dt = {:.4e} s", cell.label, c.file.time.dt);
        let verdict = runner::run_case(&c, &built, &dir, codes);
        let reference = cell.dt_omega == self.spec.dt_omega[0];
        let entry = |code: &str, class: StabilityClass, s: Option<&Summary>, m: &Option<String>| {
            let heated = heating(&dir.join(code).join("series.csv"));
            let grows = s.is_some_and(creates_energy) || heated.is_some();
            let class = match (class, grows) {
                (StabilityClass::Stable, true) => StabilityClass::Unstable,
                (c, _) => c,
            };
            let map = MapRun {
                code: code.into(),
                value,
                dt_omega: cell.dt_omega,
                dt: c.file.time.dt,
                nudged: cell.nudge,
                class,
                errors: BTreeMap::new(),
                largest_overlap: s.and_then(|s| s.largest_overlap),
                cpu_seconds: s.map_or(0.0, |s| s.cpu_seconds),
                message: match (heated, grows) {
                    (Some(g), _) => Some(format!(
                        "the run creates energy: T rose to {} T₀",
                        tick(1.0 + g)
                    )),
                    (None, true) => Some("the run creates energy".into()),
                    (None, false) => m.clone(),
                },
            };
            let bulk = (class == StabilityClass::Stable)
                .then(|| s.map(|s| bulk_run(code, cell, reference, &c, s)))
                .flatten();
            Done { map, bulk }
        };
        // A finished run is provisionally stable: its accuracy is judged in the report.
        let engine_class = match (&verdict.summary, verdict.failure) {
            (_, Some(Failure::Unstable)) => StabilityClass::Unstable,
            (Some(_), _) => StabilityClass::Stable,
            (None, _) => StabilityClass::Error,
        };
        let mut done = vec![entry(
            "engine",
            engine_class,
            verdict.summary.as_ref(),
            &verdict.message,
        )];
        for r in &verdict.codes {
            let class = match (r.status, &r.summary) {
                (CodeStatus::Finished, Some(_)) => StabilityClass::Stable,
                (CodeStatus::Finished, None) => StabilityClass::Error,
                (CodeStatus::Failed, _) => StabilityClass::Unstable,
                (CodeStatus::Unsupported, _) => StabilityClass::Unsupported,
                (CodeStatus::NotInstalled, _) => StabilityClass::NotInstalled,
            };
            done.push(entry(&r.code, class, r.summary.as_ref(), &r.message));
        }
        Ok(done)
    }

    /// The map of the runs: each value's errors against its finest run, the classes and the
    /// boundaries, written with its plot and page into `out`.
    pub fn report(&self, done: Vec<Done>, out: &Path) -> Result<BulkMapReport, String> {
        let m = macroscopic(self.base.file.case.kind).ok_or("not a bulk case")?;
        let mut runs = Vec::new();
        let mut boundaries = Vec::new();
        for (i, &value) in self.spec.values.iter().enumerate() {
            let mine: Vec<&Done> = done.iter().filter(|d| d.map.value == value).collect();
            let bulk: Vec<BulkRun> = mine.iter().filter_map(|d| d.bulk.clone()).collect();
            let tc = PI * self.scenes[i].1 / 2.0;
            let assessed = assess(self.base.name(), tc, &m, bulk, out);
            let mut value_runs = Vec::new();
            for d in &mine {
                let mut r = d.map.clone();
                // A finished run's errors: its bulk run, as assessed against the finest.
                let assessed_run = d.bulk.as_ref().and_then(|own| {
                    (assessed.runs.iter()).find(|b| b.code == own.code && b.label == own.label)
                });
                if let Some(b) = assessed_run {
                    r.errors = b.errors.clone();
                    match assessed.floors.get(&r.code) {
                        Some(f) if !f.is_empty() => {
                            if !within(f, b, self.spec.limit) {
                                r.class = StabilityClass::Inaccurate;
                            }
                        }
                        _ => {
                            r.class = StabilityClass::Inaccurate;
                            r.message =
                                Some("no noise floor: the finest or nudged run failed".into());
                        }
                    }
                }
                value_runs.push(r);
            }
            let mut codes: Vec<String> = value_runs.iter().map(|r| r.code.clone()).collect();
            codes.sort();
            codes.dedup();
            for code in codes {
                let line: Vec<&MapRun> = value_runs
                    .iter()
                    .filter(|r| r.code == code && r.nudged.is_none())
                    .collect();
                boundaries.push(boundary(
                    &code,
                    value,
                    &line,
                    assessed.floors.get(&code).cloned().unwrap_or_default(),
                ));
            }
            runs.extend(value_runs);
        }
        let report = BulkMapReport {
            case: self.base.name().into(),
            parameter: self.spec.parameter,
            limit: self.spec.limit,
            dt_omega: self.spec.dt_omega.clone(),
            runs,
            boundaries,
        };
        super::map_report::write(&report, out)?;
        Ok(report)
    }
}

/// A gas's temperature gain, max T(t)/T(0) − 1, when it is above 1 %: a cooling or
/// agglomerating gas only loses energy, so a gain is the integration's.
fn heating(series: &Path) -> Option<f64> {
    let t = Series::read_csv(series).ok()?.column("temperature")?;
    let t0 = *t.first()?;
    let top = t
        .iter()
        .copied()
        .fold(t0, |a, b| if b.is_nan() { b } else { a.max(b) });
    let gain = top / t0 - 1.0;
    (!(gain <= ENERGY_GROWTH)).then_some(gain)
}

/// The bulk run of a finished map run, on the bulk sweep's axes: the reference, the floor, or
/// the Δt axis (Δt·ω_max = π/n).
fn bulk_run(code: &str, cell: &Cell, reference: bool, case: &Case, s: &Summary) -> BulkRun {
    let axis = match (cell.nudge, reference) {
        (Some(_), _) => "floor",
        (None, true) => "reference",
        (None, false) => "dt",
    };
    let setting = BulkSetting {
        divisions: PI / cell.dt_omega,
        integrator: case.file.time.integrator,
        precision: case.file.time.precision,
        skin: case.file.scene.skin.unwrap_or(0.0),
        threads: 1,
    };
    super::bulk_sweep::bulk_run(code, (&cell.label, axis), &setting, cell.nudge, s)
}

/// A code's boundaries at one value, from its runs in increasing Δt·ω_max.
fn boundary(code: &str, value: f64, line: &[&MapRun], floor: BTreeMap<String, f64>) -> MapBoundary {
    let upto = |ok: &dyn Fn(StabilityClass) -> bool| {
        line.iter()
            .take_while(|r| ok(r.class))
            .last()
            .map(|r| r.dt_omega)
    };
    MapBoundary {
        code: code.into(),
        value,
        accurate_up_to: upto(&|c| c == StabilityClass::Stable),
        stable_up_to: upto(&super::map_report::finished),
        unstable_from: line
            .iter()
            .find(|r| r.class == StabilityClass::Unstable)
            .map(|r| r.dt_omega),
        floor,
    }
}

/// Runs the whole map and writes `map.json`, the plot and `index.html` into `out`.
pub fn sweep(
    path: &Path,
    spec: MapSpec,
    codes: &[&dyn Code],
    out: &Path,
) -> Result<BulkMapReport, String> {
    let plan = MapPlan::new(path, spec)?;
    let mut done = Vec::new();
    for k in 0..plan.labels().len() {
        done.extend(plan.run(k, codes, out)?);
    }
    plan.report(done, out)
}

/// `verify`'s checks of a bulk case's stability map (`[sweep] dt_omega`), in the engine: at every value the first unstable
/// Δt·ω_max is `boundary` (to 2 %), and every run below it is stable (inaccurate counts as
/// stable here: the map's accuracy is its report's).
pub fn checks(
    case: &Case,
    spec: &SweepSpec,
    parameter: Parameter,
    boundary: f64,
    out: &Path,
) -> Result<Vec<Check>, String> {
    let map = MapSpec {
        parameter,
        values: spec.values.clone(),
        dt_omega: spec.dt_omega.clone(),
        nudges: spec.nudges.unwrap_or(1),
        limit: 0.05,
    };
    let report = sweep(&case.path, map, &[], &out.join("sweep-map"))?;
    let below = spec
        .dt_omega
        .iter()
        .copied()
        .filter(|d| *d < boundary * 0.98)
        .fold(f64::NAN, f64::max);
    let mut checks = Vec::new();
    for b in report.boundaries.iter().filter(|b| b.code == "engine") {
        let at = format!("{}={}", parameter.as_str(), tick(b.value));
        checks.push(Check::new(
            &format!("map_unstable_from[{at}]"),
            boundary,
            b.unstable_from.unwrap_or(f64::NAN),
            0.02,
            "stability map: the first unstable Δt·ω_max (ω_max of the stiffest pair)",
        ));
        checks.push(Check::absolute(
            &format!("map_stable_up_to[{at}]"),
            below,
            b.stable_up_to.unwrap_or(f64::NAN),
            0.0,
            "stability map: every run below the boundary finishes without creating energy",
        ));
    }
    Ok(checks)
}
