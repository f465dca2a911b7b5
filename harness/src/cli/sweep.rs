//! `dembench sweep dt|stability CASE`.

use super::{bad_input, emit_json, engine_unless, out_dir, SweepKind};
use harness::study::{dt_sweep, stability};
use std::process::ExitCode;

pub fn run(what: SweepKind) -> ExitCode {
    match what {
        SweepKind::Stability {
            case,
            parameter,
            values,
            codes,
            out,
            plan,
        } => {
            let values = values.unwrap_or_else(|| stability::default_values(parameter));
            if let Some(file) = plan {
                return match harness::plan::Plan::sweep_stability(case, parameter, values, codes) {
                    Ok(p) => super::plan::write(&p, &file),
                    Err(e) => bad_input(e),
                };
            }
            let codes = engine_unless(codes);
            let out = out_dir(out, "stability-");
            match stability::sweep(&case, parameter, &values, &codes, &out) {
                Ok(r) => {
                    say!("{}", stability::table(&r));
                    sayln!("wrote {}", out.join("index.html").display());
                    emit_json(&r);
                    ExitCode::SUCCESS
                }
                Err(e) => bad_input(e),
            }
        }
        SweepKind::Dt {
            case,
            divisions,
            integrators,
            precisions,
            codes,
            out,
            plan,
        } => {
            let time = match harness::case::load(&case) {
                Ok(c) => c.file.time,
                Err(e) => return bad_input(e),
            };
            let integrators = integrators.unwrap_or_else(|| vec![time.integrator]);
            let precisions = precisions.unwrap_or_else(|| vec![time.precision]);
            let settings: Vec<dt_sweep::Setting> = integrators
                .iter()
                .flat_map(|i| precisions.iter().map(move |p| (*i, *p)))
                .collect();
            let divisions = divisions.unwrap_or_else(|| dt_sweep::DEFAULT_DIVISIONS.to_vec());
            if let Some(file) = plan {
                return match harness::plan::Plan::sweep_dt(case, divisions, settings, codes) {
                    Ok(p) => super::plan::write(&p, &file),
                    Err(e) => bad_input(e),
                };
            }
            let codes = engine_unless(codes);
            let out = out_dir(out, "sweep-");
            match dt_sweep::dt_sweep(&case, &divisions, &codes, &settings, &out) {
                Ok(r) => {
                    say!("{}", dt_sweep::table(&r));
                    sayln!("wrote {}", out.join("index.html").display());
                    emit_json(&r);
                    ExitCode::SUCCESS
                }
                Err(e) => bad_input(e),
            }
        }
    }
}
