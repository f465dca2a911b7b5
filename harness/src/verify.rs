//! `dembench verify`: run cases, compare each measured quantity with its reference and
//! tolerance, and collect the verdicts.

use crate::backend::{engine as engine_backend, external, ExternalCode, RunStatus};
use crate::case::build::{self, BuiltCase};
use crate::case::schema::{Integrator, PrecisionSpec};
use crate::case::{self, Case, CaseKind};
use crate::reference::luding::LudingLaw;
use crate::reference::{self, Reference};
use crate::series::Series;
use crate::summary::Summary;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One measured quantity against its reference.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Check {
    pub quantity: String,
    pub reference: f64,
    pub measured: f64,
    /// |measured − reference| / |reference|, or the absolute difference for a zero reference.
    pub error: f64,
    pub tolerance: f64,
    pub pass: bool,
    pub source: String,
}

/// The verdict of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseVerdict {
    pub name: String,
    pub path: PathBuf,
    pub kind: Option<CaseKind>,
    /// "pass", "fail" or "error".
    pub status: String,
    pub message: Option<String>,
    pub checks: Vec<Check>,
    pub out_dir: PathBuf,
    pub summary: Option<Summary>,
    /// The external codes' results.
    pub codes: Vec<CodeResult>,
}

/// One external code's result for one case.
#[derive(Clone, Debug, Serialize)]
pub struct CodeResult {
    pub code: String,
    /// "finished", "failed", "unsupported" or "not-installed".
    pub status: String,
    pub message: Option<String>,
    pub log: Option<PathBuf>,
    /// Against the closed form.
    pub checks: Vec<Check>,
    /// Against the engine.
    pub cross: Vec<Check>,
    pub summary: Option<Summary>,
}

impl CodeResult {
    /// Whether this result fails the case: a failed run, a failed check, or (in CI) a missing
    /// code.
    pub fn fails(&self, ci: bool) -> bool {
        match self.status.as_str() {
            "failed" => true,
            "not-installed" => ci,
            "finished" => self.checks.iter().chain(&self.cross).any(|c| !c.pass),
            _ => false,
        }
    }
}

/// Whether this process runs in CI (`CI=true`).
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// The quantities a summary holds that codes are compared on.
pub fn comparable(summary: &Summary) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    if let Some(c) = &summary.collision {
        for (q, v) in [
            ("restitution", c.restitution),
            ("contact_duration", c.contact_duration),
            ("force_duration", c.force_duration),
            ("max_overlap", c.max_overlap),
            ("max_normal_force", c.max_normal_force),
            (
                "kinetic_energy_ratio",
                c.kinetic_energy_after / c.kinetic_energy_before,
            ),
            ("tangential_speed_after", c.tangential_speed_after),
            ("spin_after", c.spin_after),
        ] {
            out.push((q.to_string(), v));
        }
    }
    for (q, v) in &summary.measured {
        out.push((q.clone(), *v));
    }
    out
}

/// Runs a case in each external code and compares it with the closed form and the engine.
pub fn run_codes(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn ExternalCode],
    refs: &[Reference],
    engine: Option<&Summary>,
) -> Vec<CodeResult> {
    let engine_series = Series::read_csv(&out_dir.join("engine/series.csv")).ok();
    codes
        .iter()
        .map(|code| {
            let status = external::run(*code, case, built, out_dir, external::DEFAULT_TIMEOUT);
            let mut r = CodeResult {
                code: code.name().into(),
                status: status.word().into(),
                message: None,
                log: None,
                checks: Vec::new(),
                cross: Vec::new(),
                summary: None,
            };
            match status {
                RunStatus::Finished(summary) => {
                    r.checks = compare(case, refs, |q| measured(&summary, q));
                    if let Some(e) = engine {
                        let other = comparable(&summary);
                        let get = |q: &str| other.iter().find(|(k, _)| k == q).map(|(_, v)| *v);
                        let series =
                            Series::read_csv(&out_dir.join(code.name()).join("series.csv")).ok();
                        let curves = match (&engine_series, &series) {
                            (Some(a), Some(b)) if case.file.case.kind != CaseKind::Bulk => {
                                Some((a, b))
                            }
                            _ => None,
                        };
                        r.cross =
                            crate::compare::checks(case, code.name(), &comparable(e), get, curves);
                    }
                    r.summary = Some(*summary);
                }
                RunStatus::Failed { message, log } => {
                    r.message = Some(message);
                    r.log = Some(log);
                }
                RunStatus::Unsupported(reason) => {
                    r.message = Some(format!("unsupported: {reason}"))
                }
                RunStatus::NotInstalled { install } => {
                    r.message = Some(format!("not installed: {install}"))
                }
            }
            r
        })
        .collect()
}

/// The default relative tolerance of a quantity, by kind and normal law. A case may override it
/// in its `[verify]` table.
pub fn default_tolerance(kind: CaseKind, model: &str, quantity: &str) -> f64 {
    match (kind, model, quantity) {
        (CaseKind::Collision, _, "restitution") => 1e-3,
        (CaseKind::Collision, "linear", "contact_duration") => 1e-3,
        (CaseKind::Collision, "linear", "force_duration") => 2e-3,
        (CaseKind::Collision, _, "kinetic_energy_ratio") => 2e-3,
        (CaseKind::Collision, _, _) => 5e-3,
        (CaseKind::Bulk, _, "momentum_balance") => 1e-9,
        (CaseKind::Bulk, _, _) => 1e-3,
        (CaseKind::Loop, _, _) => 1e-12,
        (CaseKind::Motion, _, _) => 5e-3,
        (CaseKind::Biaxial, _, _) => 1e-2,
    }
}

/// Compares measured values with references.
pub fn compare(
    case: &Case,
    refs: &[Reference],
    measured: impl Fn(&str) -> Option<f64>,
) -> Vec<Check> {
    let f = &case.file;
    refs.iter()
        .filter_map(|r| {
            let m = measured(&r.quantity)?;
            let tolerance = f.verify.get(&r.quantity).copied().unwrap_or_else(|| {
                default_tolerance(f.case.kind, f.contact.normal.model(), &r.quantity)
            });
            let error = if r.value == 0.0 {
                m.abs()
            } else {
                (m - r.value).abs() / r.value.abs()
            };
            Some(Check {
                quantity: r.quantity.clone(),
                reference: r.value,
                measured: m,
                error,
                tolerance,
                pass: error <= tolerance,
                source: r.source.clone(),
            })
        })
        .collect()
}

/// The references of a case, by kind.
pub fn references(case: &Case) -> Result<Vec<Reference>, String> {
    match case.file.case.kind {
        CaseKind::Collision => reference::collision::references(&case.file),
        CaseKind::Bulk => {
            let mut refs = vec![Reference {
                quantity: "momentum_balance".into(),
                value: 0.0,
                source: "ΔP = ∫(M·g + F_walls) dt: pair forces cancel (Newton's third law)".into(),
            }];
            // Only a conservative case asks for energy conservation, by naming its tolerance.
            if case.file.verify.contains_key("energy_drift_per_step") {
                refs.push(Reference {
                    quantity: "energy_drift_per_step".into(),
                    value: 0.0,
                    source: "energy conservation of an elastic, frictionless scene".into(),
                });
            }
            Ok(refs)
        }
        CaseKind::Loop => Ok(vec![Reference {
            quantity: "loop_force_error".into(),
            value: 0.0,
            source: "Luding's piecewise law along the same path (clamp form)".into(),
        }]),
        CaseKind::Motion => reference::motion::references(&case.file),
        CaseKind::Biaxial => Ok(vec![
            Reference {
                quantity: "lateral_pressure".into(),
                value: 0.0,
                source:
                    "the stress-controlled wall's mean force balance: ⟨σ_l⟩ = p, as |⟨σ_l⟩/p − 1|"
                        .into(),
            },
            Reference {
                quantity: "wall_stress_balance".into(),
                value: 0.0,
                source: "quasi-static equilibrium: the contact stress (1/V)Σf⊗l equals the wall \
                         stresses F/A, as max |σ_c − σ_wall|/p"
                    .into(),
            },
        ]),
    }
}

/// A summary's value of a quantity.
pub fn measured(summary: &Summary, quantity: &str) -> Option<f64> {
    if let Some(c) = &summary.collision {
        return match quantity {
            "restitution" => Some(c.restitution),
            "contact_duration" => Some(c.contact_duration),
            "force_duration" => Some(c.force_duration),
            "max_overlap" => Some(c.max_overlap),
            "max_normal_force" => Some(c.max_normal_force),
            "kinetic_energy_ratio" => Some(c.kinetic_energy_after / c.kinetic_energy_before),
            _ => None,
        };
    }
    if let Some(b) = &summary.bulk {
        return match quantity {
            "momentum_balance" => b.momentum_balance,
            "energy_drift_per_step" => Some(b.energy_drift_per_step),
            _ => None,
        };
    }
    summary.measured.get(quantity).copied()
}

/// The largest deviation of a loop series' force from the piecewise law along the same path,
/// relative to the largest force: max_k |f_k − f_ref,k| / max_k |f_ref,k|.
pub fn loop_force_error(case: &Case, series: &Series) -> Result<f64, String> {
    let law =
        LudingLaw::of(&case.file.contact.normal).ok_or("a loop reference needs Luding's law")?;
    let pair = reference::collision::pair(&case.file)?;
    let col = |name: &str| series.column(name).ok_or(format!("no column `{name}`"));
    let (d, rate, f) = (col("overlap")?, col("overlap_rate")?, col("normal_force")?);
    let path: Vec<(f64, f64)> = d.iter().copied().zip(rate).collect();
    let expected = law.forces(pair.reduced_radius, &path);
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = f
        .iter()
        .zip(&expected)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    Ok(worst / scale)
}

/// Where a case's outputs go under a run directory: its name as a relative path.
pub fn case_dir(out: &Path, name: &str) -> PathBuf {
    let safe: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_./".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    out.join(safe.trim_matches('/').replace("..", "_"))
}

/// Runs a loaded and built case in the engine and in `codes`, and checks it.
pub fn verify_built(
    case: &Case,
    built: &BuiltCase,
    out_dir: &Path,
    codes: &[&dyn ExternalCode],
) -> CaseVerdict {
    let mut verdict = CaseVerdict {
        name: case.name().to_string(),
        path: case.path.clone(),
        kind: Some(case.file.case.kind),
        status: "error".into(),
        message: None,
        checks: Vec::new(),
        out_dir: out_dir.to_path_buf(),
        summary: None,
        codes: Vec::new(),
    };
    let refs = match references(case) {
        Ok(r) => r,
        Err(e) => {
            verdict.message = Some(format!("no reference: {e}"));
            Vec::new()
        }
    };
    match engine_backend::run(case, built, out_dir) {
        Err(e) => verdict.message = Some(e),
        Ok(RunStatus::Failed { message, log }) => {
            verdict.message = Some(format!("{message} (log: {})", log.display()))
        }
        Ok(RunStatus::Finished(mut summary)) => {
            if case.file.case.kind == CaseKind::Loop {
                let path = out_dir.join("engine/series.csv");
                match Series::read_csv(&path).and_then(|s| loop_force_error(case, &s)) {
                    Ok(e) => {
                        summary.measured.insert("loop_force_error".into(), e);
                    }
                    Err(e) => {
                        verdict.message = Some(e);
                        return verdict;
                    }
                }
            }
            verdict.checks = compare(case, &refs, |q| measured(&summary, q));
            let all = verdict.checks.iter().all(|c| c.pass);
            verdict.status = if refs.is_empty() {
                "error"
            } else if all {
                "pass"
            } else {
                "fail"
            }
            .into();
            verdict.summary = Some(*summary);
        }
        Ok(other) => verdict.message = Some(format!("engine: {}", other.word())),
    }
    // Bulk cases have no cross-code quantity (their trajectories diverge); `dembench bench`
    // runs them in every code.
    if !codes.is_empty() && case.file.case.kind != CaseKind::Bulk {
        verdict.codes = run_codes(case, built, out_dir, codes, &refs, verdict.summary.as_ref());
        if verdict.status == "pass" && verdict.codes.iter().any(|c| c.fails(in_ci())) {
            verdict.status = "fail".into();
        }
    }
    verdict
}

/// The fitted orders (to ±0.2) and the stability boundary (to 2 %) of a case's `[sweep]`.
fn sweep_checks(
    case: &Case,
    spec: &crate::case::schema::SweepSpec,
    out_dir: &Path,
) -> Result<Vec<Check>, String> {
    let mut checks = Vec::new();
    if !spec.divisions.is_empty() {
        // Every integrator in f64, the case's own first, and the case's integrator in f32: the
        // report's cheapest settings compare them; the predicted orders are those of the case's
        // own setting.
        let own = (case.file.time.integrator, case.file.time.precision);
        let mut settings = vec![own];
        for i in [
            Integrator::VelocityVerlet,
            Integrator::SymplecticEuler,
            Integrator::Gear,
        ] {
            if i != own.0 {
                settings.push((i, PrecisionSpec::F64));
            }
        }
        let other = match own.1 {
            PrecisionSpec::F64 => PrecisionSpec::F32,
            PrecisionSpec::F32 => PrecisionSpec::F64,
        };
        settings.push((own.0, other));
        let report = crate::sweep::dt_sweep(
            &case.path,
            &spec.divisions,
            &[],
            &settings,
            &out_dir.join("sweep-dt"),
        )?;
        let label = crate::sweep::setting_label(&own);
        for (q, expected) in &spec.orders {
            let fitted = report
                .orders
                .iter()
                .find(|o| o.code == label && &o.quantity == q)
                .map(|o| o.order)
                .ok_or(format!("no fitted order for `{q}`"))?;
            let error = (fitted - expected).abs();
            checks.push(Check {
                quantity: format!("order[{q}]"),
                reference: *expected,
                measured: fitted,
                error,
                tolerance: 0.2,
                pass: error <= 0.2,
                source: "dt sweep: fitted slope of log(error) against log(dt), ±0.2".into(),
            });
        }
    }
    if let (Some(parameter), Some(expected)) = (&spec.parameter, spec.boundary) {
        let report = crate::stability::sweep(
            &case.path,
            parameter,
            &spec.values,
            &[],
            &out_dir.join("sweep-stability"),
        )?;
        let found = report
            .boundaries
            .iter()
            .find(|(c, _)| c == "engine")
            .and_then(|(_, b)| *b)
            .ok_or("no stability boundary in the range")?;
        let error = (found - expected).abs() / expected;
        checks.push(Check {
            quantity: format!("stability_boundary[{parameter}]"),
            reference: expected,
            measured: found,
            error,
            tolerance: 0.02,
            pass: error <= 0.02,
            source: "stability sweep: the first unstable value after a stable one".into(),
        });
    }
    Ok(checks)
}

/// Loads, builds, runs and checks one case file.
pub fn verify_path(path: &Path, out: &Path, codes: &[&dyn ExternalCode]) -> CaseVerdict {
    let fail = |name: String, message: String| CaseVerdict {
        name,
        path: path.to_path_buf(),
        kind: None,
        status: "error".into(),
        message: Some(message),
        checks: Vec::new(),
        out_dir: out.to_path_buf(),
        summary: None,
        codes: Vec::new(),
    };
    let case = match case::load(path) {
        Ok(c) => c,
        Err(e) => return fail(path.display().to_string(), e.to_string()),
    };
    let built = match build::build(&case) {
        Ok(b) => b,
        Err(e) => return fail(case.name().to_string(), e.to_string()),
    };
    if let Err(e) = crate::compare::validate(&case, &crate::backend::all_code_names()) {
        return fail(case.name().to_string(), format!("{}: {e}", path.display()));
    }
    let mut verdict = verify_built(&case, &built, &case_dir(out, case.name()), codes);
    // A case's fixed sweep is a verify regression (not part of `dembench run`).
    if let Some(spec) = &case.file.sweep {
        if verdict.summary.is_some() {
            match sweep_checks(&case, spec, &case_dir(out, case.name())) {
                Ok(checks) => {
                    if checks.iter().any(|c| !c.pass) && verdict.status == "pass" {
                        verdict.status = "fail".into();
                    }
                    verdict.checks.extend(checks);
                }
                Err(e) => {
                    verdict.status = "error".into();
                    verdict.message = Some(format!("sweep: {e}"));
                }
            }
        }
    }
    verdict
}

/// A code and its detected version.
#[derive(Clone, Debug, Serialize)]
pub struct Version {
    pub code: String,
    pub version: String,
}

/// The whole verify run, as written to `verify.json`.
#[derive(Clone, Debug, Serialize)]
pub struct VerifyReport {
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    pub cases: Vec<CaseVerdict>,
    /// The engine and every code asked for, with their versions.
    pub versions: Vec<Version>,
    /// The machine the run ran on.
    pub machine: std::collections::BTreeMap<String, String>,
}

/// What this machine is: CPU model, cores, memory, OS.
pub fn machine() -> std::collections::BTreeMap<String, String> {
    let mut m = std::collections::BTreeMap::new();
    let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
    let cpu = read("/proc/cpuinfo");
    if let Some(model) = cpu.lines().find_map(|l| l.strip_prefix("model name")) {
        m.insert(
            "cpu".into(),
            model.trim_start_matches([' ', '\t', ':']).to_string(),
        );
    }
    m.insert(
        "cores".into(),
        std::thread::available_parallelism().map_or("?".into(), |n| n.to_string()),
    );
    if let Some(mem) = read("/proc/meminfo")
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))
    {
        m.insert("memory".into(), mem.trim().to_string());
    }
    if let Some(os) = read("/etc/os-release")
        .lines()
        .find_map(|l| l.strip_prefix("PRETTY_NAME="))
    {
        m.insert("os".into(), os.trim_matches('"').to_string());
    }
    m.insert(
        "engine threads".into(),
        rayon::current_num_threads().to_string(),
    );
    m
}

impl VerifyReport {
    pub fn from_verdicts(cases: Vec<CaseVerdict>) -> Self {
        let count = |s: &str| cases.iter().filter(|c| c.status == s).count();
        VerifyReport {
            passed: count("pass"),
            failed: count("fail"),
            errors: count("error"),
            cases,
            versions: vec![Version {
                code: "engine".into(),
                version: format!("dembench {}", env!("CARGO_PKG_VERSION")),
            }],
            machine: machine(),
        }
    }

    /// Records the versions of the external codes that ran.
    pub fn with_codes(mut self, codes: &[&dyn ExternalCode]) -> Self {
        for c in codes {
            let version = if crate::backend::on_path(c.binary()) {
                c.version().unwrap_or_else(|| "unknown version".into())
            } else {
                format!("not installed ({})", external::install_command(*c))
            };
            self.versions.push(Version {
                code: c.name().into(),
                version,
            });
        }
        self
    }

    pub fn ok(&self) -> bool {
        self.failed == 0 && self.errors == 0
    }
}

/// The check table as text: case, quantity, reference, measured, relative error, tolerance,
/// result.
pub fn table(verdicts: &[CaseVerdict]) -> String {
    let mut rows = vec![[
        "case".to_string(),
        "quantity".into(),
        "reference".into(),
        "measured".into(),
        "rel.error".into(),
        "tolerance".into(),
        "result".into(),
    ]];
    for v in verdicts {
        if v.checks.is_empty() {
            rows.push([
                v.name.clone(),
                "-".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                format!(
                    "{}: {}",
                    v.status.to_uppercase(),
                    v.message.clone().unwrap_or_default()
                ),
            ]);
        }
        let mut all: Vec<(String, &Check)> =
            v.checks.iter().map(|c| ("engine".to_string(), c)).collect();
        for r in &v.codes {
            if r.status != "finished" {
                rows.push([
                    v.name.clone(),
                    format!("[{}]", r.code),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    format!("{}: {}", r.status, r.message.clone().unwrap_or_default()),
                ]);
            }
            all.extend(r.checks.iter().map(|c| (r.code.clone(), c)));
            all.extend(r.cross.iter().map(|c| (format!("{} vs engine", r.code), c)));
        }
        for (who, c) in all {
            rows.push([
                v.name.clone(),
                if who == "engine" {
                    c.quantity.clone()
                } else {
                    format!("[{who}] {}", c.quantity)
                },
                format!("{:.6e}", c.reference),
                format!("{:.6e}", c.measured),
                format!("{:.2e}", c.error),
                format!("{:e}", c.tolerance),
                if c.pass { "pass" } else { "FAIL" }.into(),
            ]);
        }
    }
    let widths: Vec<usize> = (0..7)
        .map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for r in &rows {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(k, (cell, w))| {
                if k == 6 {
                    cell.clone()
                } else {
                    format!("{cell:<w$}")
                }
            })
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    out
}
