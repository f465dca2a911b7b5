//! `dembench sweep dt|settings|stability|map CASE`.

use super::{bad_input, code_name, emit_json, engine_unless, out_dir};
use clap::Subcommand;
use harness::case::schema::{Integrator, Parameter, PrecisionSpec};
use harness::study::bulk_sweep::{self, Axes};
use harness::study::{bulk_map, bulk_report, dt_sweep, map_report, stability};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Subcommand)]
pub enum SweepKind {
    /// Run a case at Δt = t_c/n for each n; report errors, costs and fitted orders.
    Dt {
        case: PathBuf,
        /// The n of Δt = t_c/n, comma-separated.
        #[arg(long, value_delimiter = ',')]
        divisions: Option<Vec<f64>>,
        #[command(flatten)]
        engine: EngineAxes,
        #[command(flatten)]
        target: Target,
        /// Write the plan of this sweep (one run per setting and Δt) to FILE for `run-plan`,
        /// and run nothing.
        #[arg(long, value_name = "FILE")]
        plan: Option<PathBuf>,
        /// A bulk case's reference: the n of its finest run (the largest of --divisions).
        #[arg(long)]
        reference: Option<f64>,
        /// A bulk case's noise floor: how many runs with one particle moved by 1e-12 m (each
        /// a sample of the chaos; a new sample passes the largest of k with odds 1/(k+1)).
        #[arg(long, default_value_t = 3)]
        nudges: usize,
    },
    /// A bulk case with each engine setting varied alone around its own (integrator,
    /// precision, Verlet skin, thread count), against its finest run and its noise floor.
    Settings {
        case: PathBuf,
        /// The n of Δt = t_c/n of the settings (the case's own Δt when absent).
        #[arg(long)]
        divisions: Option<f64>,
        #[command(flatten)]
        engine: EngineAxes,
        /// Verlet skins as multiples of the largest radius (the default is 0.4).
        #[arg(long, value_delimiter = ',')]
        skins: Option<Vec<f64>>,
        /// Thread counts: a cost axis (the trajectories are the same on any count).
        #[arg(long, value_delimiter = ',')]
        threads: Option<Vec<usize>>,
        /// The n of the reference run, Δt = t_c/n.
        #[arg(long, default_value_t = 200.0)]
        reference: f64,
        #[arg(long, default_value_t = 3)]
        nudges: usize,
        #[command(flatten)]
        target: Target,
    },
    /// A bulk case's stability map: one parameter to its extremes against Δt·ω_max, each run
    /// stable, inaccurate (against the value's finest run and noise floor) or unstable.
    Map {
        case: PathBuf,
        #[arg(long, value_enum)]
        parameter: Parameter,
        #[arg(long, value_delimiter = ',', required = true)]
        values: Vec<f64>,
        /// Δt·ω_max of the runs, ω_max of each value's stiffest pair; the smallest is the
        /// reference.
        #[arg(long, value_delimiter = ',')]
        dt_omega: Option<Vec<f64>>,
        /// Runs per value with one particle moved by 1e-12 m: the noise floor.
        #[arg(long, default_value_t = 1)]
        nudges: usize,
        /// A run is accurate when every error is within max(floor, limit).
        #[arg(long, default_value_t = 0.05)]
        limit: f64,
        #[command(flatten)]
        target: Target,
    },
    /// Sweep one parameter of a case to its extremes and classify each run.
    Stability {
        case: PathBuf,
        #[arg(long, value_enum, default_value = "dt_omega")]
        parameter: Parameter,
        #[arg(long, value_delimiter = ',')]
        values: Option<Vec<f64>>,
        #[command(flatten)]
        target: Target,
        /// Write the plan of this sweep (one run per value) to FILE for `run-plan`, and run
        /// nothing.
        #[arg(long, value_name = "FILE")]
        plan: Option<PathBuf>,
    },
}

/// The engine settings a sweep compares.
#[derive(clap::Args)]
pub struct EngineAxes {
    /// Engine integrators to compare.
    #[arg(long, value_delimiter = ',')]
    integrators: Option<Vec<Integrator>>,
    /// Precisions of the contact laws to compare.
    #[arg(long, value_delimiter = ',')]
    precisions: Option<Vec<PrecisionSpec>>,
}

/// The codes a sweep runs in, and its folder.
#[derive(clap::Args)]
pub struct Target {
    #[arg(long, value_delimiter = ',', value_parser = code_name)]
    codes: Option<Vec<String>>,
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Whether the case is a bulk case with macroscopic quantities (the bulk sweep's).
fn bulk(case: &std::path::Path) -> bool {
    harness::case::load(case).is_ok_and(|c| bulk_sweep::macroscopic(c.file.case.kind).is_some())
}

fn bulk_run(
    case: &std::path::Path,
    axes: &Axes,
    codes: Option<Vec<String>>,
    out: Option<PathBuf>,
) -> ExitCode {
    let codes = engine_unless(codes);
    let out = out_dir(out, "sweep-");
    let result = bulk_sweep::sweep(case, axes, &codes, &out);
    finish(result, bulk_report::table, &out)
}

/// Prints a sweep's table, where its page is and (under `--json`) its report; or the error.
fn finish<T: serde::Serialize>(
    result: Result<T, String>,
    table: fn(&T) -> String,
    out: &std::path::Path,
) -> ExitCode {
    match result {
        Ok(r) => {
            say!("{}", table(&r));
            sayln!("wrote {}", out.join("index.html").display());
            emit_json(&r);
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(e),
    }
}

pub fn run(what: SweepKind) -> ExitCode {
    match what {
        SweepKind::Settings {
            case,
            divisions,
            engine:
                EngineAxes {
                    integrators,
                    precisions,
                },
            skins,
            threads,
            reference,
            nudges,
            target: Target { codes, out },
        } => {
            if !bulk(&case) {
                return bad_input(format!(
                    "{}: case.kind: a settings sweep needs a biaxial, cyclic, cooling, agglomeration or silo \
                     case (use `sweep dt` for the others)",
                    case.display()
                ));
            }
            let axes = Axes {
                divisions: divisions.into_iter().collect(),
                integrators: integrators.unwrap_or_default(),
                precisions: precisions.unwrap_or_default(),
                skins: skins.unwrap_or_default(),
                threads: threads.unwrap_or_default(),
                reference: Some(reference),
                nudges,
                settings: true,
            };
            bulk_run(&case, &axes, codes, out)
        }
        SweepKind::Map {
            case,
            parameter,
            values,
            dt_omega,
            nudges,
            limit,
            target: Target { codes, out },
        } => {
            let spec = bulk_map::MapSpec {
                parameter,
                values,
                dt_omega: dt_omega.unwrap_or_else(|| bulk_map::DT_OMEGA.to_vec()),
                nudges,
                limit,
            };
            let codes = engine_unless(codes);
            let out = out_dir(out, "map-");
            let result = bulk_map::sweep(&case, spec, &codes, &out);
            finish(result, map_report::table, &out)
        }
        SweepKind::Stability {
            case,
            parameter,
            values,
            target: Target { codes, out },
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
            let result = stability::sweep(&case, parameter, &values, &codes, &out);
            finish(result, stability::table, &out)
        }
        SweepKind::Dt {
            case,
            divisions,
            engine:
                EngineAxes {
                    integrators,
                    precisions,
                },
            target: Target { codes, out },
            plan,
            reference,
            nudges,
        } => {
            if bulk(&case) {
                if plan.is_some() {
                    return bad_input(format!(
                        "{}: --plan: a bulk sweep runs in one process, expected no --plan",
                        case.display()
                    ));
                }
                let axes = Axes {
                    divisions: divisions.unwrap_or_default(),
                    integrators: integrators.unwrap_or_default(),
                    precisions: precisions.unwrap_or_default(),
                    reference,
                    nudges,
                    ..Axes::default()
                };
                return bulk_run(&case, &axes, codes, out);
            }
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
            let result = dt_sweep::dt_sweep(&case, &divisions, &codes, &settings, &out);
            finish(result, dt_sweep::table, &out)
        }
    }
}
