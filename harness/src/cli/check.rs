//! `dembench check CASE...`: validation and time-step advice, without running.

use harness::case::{self, build};
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(paths: &[PathBuf]) -> ExitCode {
    let mut code = ExitCode::SUCCESS;
    for path in paths {
        let result = case::load(path)
            .and_then(|c| build::build(&c).map(|b| (c, b)))
            .map_err(|e| e.to_string())
            .and_then(|(c, b)| {
                harness::compare::cross::validate(&c, &harness::backend::all_code_names())
                    .map_err(|e| format!("{}: {e}", path.display()))
                    .map(|_| (c, b))
            });
        match result {
            Err(e) => {
                eprintln!("error: {e}");
                code = ExitCode::from(2);
            }
            Ok((case, built)) => {
                let s = &built.scene;
                println!(
                    "{}: ok: {} `{}`, {} particles, {} walls, dt = {:e} s, {} steps",
                    path.display(),
                    case.file.case.kind.as_str(),
                    case.name(),
                    s.particles.len(),
                    s.walls.len(),
                    s.dt,
                    s.steps
                );
                if let Some(a) = built.advice {
                    println!(
                        "  time step: stability limit 2/ω = {:.4e} s, recommended ≤ {:.4e} s \
                         (t_c/50; k = {:.4e} N/m, m* = {:.4e} kg, impact speed ≤ {:.3} m/s)",
                        a.critical, a.recommended, a.stiffness, a.reduced_mass, a.impact_speed
                    );
                    println!(
                        "  t_c/50 is stable with a margin, not accurate to the collision \
                         tolerances: a damped collision's restitution is 1.5 % off there \
                         (collision/linear-e0.5), first order in Δt; `dembench sweep dt {}` \
                         finds the Δt a tolerance needs",
                        path.display()
                    );
                    if s.dt > a.recommended {
                        println!(
                            "  warning: dt = {:e} s is above the recommended {:.4e} s",
                            s.dt, a.recommended
                        );
                    }
                }
            }
        }
    }
    code
}
