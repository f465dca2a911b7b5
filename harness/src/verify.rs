//! `dembench verify`: every case run through the [`crate::runner`], each case's fixed
//! `[sweep]` run as a regression, and the verdicts collected into a [`VerifyReport`].

use crate::backend::Code;
use crate::case::build;
use crate::case::schema::{Integrator, PrecisionSpec, SweepSpec};
use crate::case::{self, Case};
use crate::outcome::{case_dir, CaseStatus, CaseVerdict, Check, VerifyReport, Version};
use crate::runner;
use crate::study;
use std::path::Path;

/// The fitted orders (to ±0.2) and the stability boundary (to 2 %) of a case's `[sweep]`.
fn sweep_checks(case: &Case, spec: &SweepSpec, out_dir: &Path) -> Result<Vec<Check>, String> {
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
        let report = study::dt_sweep::dt_sweep(
            &case.path,
            &spec.divisions,
            &[],
            &settings,
            &out_dir.join("sweep-dt"),
        )?;
        let label = study::dt_sweep::setting_label(&own);
        for (q, expected) in &spec.orders {
            let fitted = report
                .orders
                .iter()
                .find(|o| o.code == label && &o.quantity == q)
                .map(|o| o.order)
                .ok_or(format!("no fitted order for `{q}`"))?;
            checks.push(Check::absolute(
                &format!("order[{q}]"),
                *expected,
                fitted,
                0.2,
                "dt sweep: fitted slope of log(error) against log(dt), ±0.2",
            ));
        }
    }
    if let (Some(parameter), Some(expected)) = (&spec.parameter, spec.boundary) {
        let report = study::stability::sweep(
            &case.path,
            *parameter,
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
        checks.push(Check::new(
            &format!("stability_boundary[{}]", parameter.as_str()),
            expected,
            found,
            0.02,
            "stability sweep: the first unstable value after a stable one",
        ));
    }
    Ok(checks)
}

/// Loads, builds, runs and checks one case file.
pub fn verify_path(path: &Path, out: &Path, codes: &[&dyn Code]) -> CaseVerdict {
    let fail = |name: String, message: String| CaseVerdict::error(&name, path, out, message);
    let case = match case::load(path) {
        Ok(c) => c,
        Err(e) => return fail(path.display().to_string(), e.to_string()),
    };
    let built = match build::build(&case) {
        Ok(b) => b,
        Err(e) => return fail(case.name().to_string(), e.to_string()),
    };
    if let Err(e) = crate::compare::cross::validate(&case, &crate::backend::all_code_names()) {
        return fail(case.name().to_string(), format!("{}: {e}", path.display()));
    }
    let mut verdict = runner::run_case_beside(&case, &built, &case_dir(out, case.name()), codes);
    // A case's fixed sweep is a verify regression (not part of `dembench run`).
    if let Some(spec) = &case.file.sweep {
        if verdict.summary.is_some() {
            match sweep_checks(&case, spec, &case_dir(out, case.name())) {
                Ok(checks) => {
                    if checks.iter().any(|c| !c.pass) && verdict.status == CaseStatus::Pass {
                        verdict.status = CaseStatus::Fail;
                    }
                    verdict.checks.extend(checks);
                }
                Err(e) => {
                    verdict.status = CaseStatus::Error;
                    verdict.message = Some(format!("sweep: {e}"));
                }
            }
        }
    }
    verdict
}

/// The report of a run: the verdicts, the engine's and each code's version, and the machine.
pub fn report(verdicts: Vec<CaseVerdict>, codes: &[&dyn Code]) -> VerifyReport {
    let versions = std::iter::once(&crate::backend::engine::Engine as &dyn Code)
        .chain(codes.iter().copied())
        .map(|c| Version {
            code: c.name().into(),
            version: match c.installed() {
                Ok(()) => c.version().unwrap_or_else(|| "unknown version".into()),
                Err(install) => format!("not installed ({install})"),
            },
        })
        .collect();
    VerifyReport::new(verdicts, versions, machine())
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
