//! `dembench`: run, check, verify and list DEM cases.
//!
//! Exit codes: 0 success; 1 a verification failed; 2 bad input (the message names the file,
//! the field and what was expected); 3 a run went unstable or could not be measured.

use clap::{Parser, Subcommand};
use harness::backend::{self, external, ExternalCode};
use harness::bench;
use harness::case::{self, build};
use harness::report;
use harness::verify::{self, VerifyReport};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "dembench",
    version,
    about = "A DEM engine and its verification against closed forms and established codes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one case in the engine and the installed codes; writes DIR/<code>/series.csv and
    /// summary.json, and prints each quantity beside its reference.
    Run {
        case: PathBuf,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Codes to run, comma-separated: engine, liggghts, lammps, yade. Default: the engine and
        /// every installed code.
        #[arg(long, value_delimiter = ',')]
        codes: Option<Vec<String>>,
        /// Also write VTK files of the engine run (DIR/engine/vtk/*.vtu, *.vtp, *.pvd) for
        /// ParaView.
        #[arg(long)]
        vtk: bool,
    },
    /// Make the packing a biaxial case starts from: a seeded loose packing compressed
    /// isotropically to the case's [preparation] pressure, written to its [packing] file.
    Prepare {
        case: PathBuf,
        /// Write the packing here instead of the case's [packing] file.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate cases without running them, and print the time-step advice.
    Check {
        #[arg(required = true)]
        cases: Vec<PathBuf>,
    },
    /// Run every case and compare each quantity with its reference and tolerance.
    Verify {
        /// A directory of cases (searched recursively) or a single case file.
        #[arg(long)]
        cases: Option<PathBuf>,
        /// Output directory; reports/<run-id> by default.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Codes to run, comma-separated: engine, liggghts, lammps, yade. Default: the engine and
        /// every installed code.
        #[arg(long, value_delimiter = ',')]
        codes: Option<Vec<String>>,
    },
    /// Sweep a case: `dembench sweep dt CASE` (time step) or `dembench sweep stability CASE`.
    Sweep {
        #[command(subcommand)]
        what: SweepKind,
    },
    /// Write the HTML report and summary.md of an earlier verify run's directory.
    Report { dir: PathBuf },
    /// Print the capability matrix of every code against the shipped cases, and the versions.
    Codes {
        #[arg(long)]
        cases: Option<PathBuf>,
    },
    /// Run cases/bench/settle-10k.toml in each code, one after another, and compare throughput.
    Bench {
        #[arg(long, value_delimiter = ',')]
        codes: Option<Vec<String>>,
        /// Run only this many steps (default: the case's).
        #[arg(long)]
        steps: Option<u64>,
        #[arg(long)]
        case: Option<PathBuf>,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// List the cases with their kind and description.
    List {
        #[arg(long)]
        cases: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum SweepKind {
    /// Run a case at Δt = t_c/n for each n; report errors, costs and fitted orders.
    Dt {
        case: PathBuf,
        /// The n of Δt = t_c/n, comma-separated.
        #[arg(long, value_delimiter = ',')]
        divisions: Option<Vec<f64>>,
        /// Engine integrators to compare: velocity_verlet, symplectic_euler, gear.
        #[arg(long, value_delimiter = ',')]
        integrators: Option<Vec<String>>,
        /// Precisions of the contact laws to compare: f64, f32.
        #[arg(long, value_delimiter = ',')]
        precisions: Option<Vec<String>>,
        #[arg(long, value_delimiter = ',')]
        codes: Option<Vec<String>>,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Sweep one parameter of a case to its extremes and classify each run.
    Stability {
        case: PathBuf,
        /// dt_omega, stiffness, speed, restitution, friction, size_ratio, k1_ratio, adhesion.
        #[arg(long, default_value = "dt_omega")]
        parameter: String,
        #[arg(long, value_delimiter = ',')]
        values: Option<Vec<f64>>,
        #[arg(long, value_delimiter = ',')]
        codes: Option<Vec<String>>,
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// `cases/` in the working directory, or the workspace's own.
fn default_cases() -> PathBuf {
    let local = PathBuf::from("cases");
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases")
    }
}

/// A run id from the UTC clock: YYYYMMDD-HHMMSS.
fn run_id() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

fn case_paths(cases: Option<PathBuf>) -> Result<Vec<PathBuf>, String> {
    let dir = cases.unwrap_or_else(default_cases);
    if dir.is_file() {
        return Ok(vec![dir]);
    }
    case::load::discover(&dir).map_err(|e| e.to_string())
}

fn bad_input(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

/// The external codes asked for, or every known one by default; unknown names are bad input.
/// Prints a loud line for each code that is not installed.
fn select_codes(codes: Option<Vec<String>>) -> Result<Vec<&'static dyn ExternalCode>, String> {
    let all = backend::external_codes();
    let chosen: Vec<&'static dyn ExternalCode> = match &codes {
        None => all.clone(),
        Some(names) => {
            let mut v = Vec::new();
            for n in names {
                if n == "engine" {
                    continue;
                }
                match all.iter().find(|c| c.name() == n) {
                    Some(c) => v.push(*c),
                    None => {
                        return Err(format!(
                            "--codes: unknown code `{n}`, expected engine, liggghts, lammps or yade"
                        ))
                    }
                }
            }
            v
        }
    };
    let ci = verify::in_ci();
    let mut out = Vec::new();
    for c in chosen {
        if backend::on_path(c.binary()) {
            out.push(c);
        } else {
            eprintln!(
                "{}: {} is not installed (`{}` not on PATH); install it with: {}",
                if ci { "error" } else { "NOT INSTALLED" },
                c.name(),
                c.binary(),
                external::install_command(c)
            );
            // In CI, or when asked for by name, a missing code is run anyway and reported as
            // not installed (a failure in CI).
            if ci || codes.is_some() {
                out.push(c);
            }
        }
    }
    Ok(out)
}

fn cmd_prepare(path: &Path, out: Option<&Path>) -> ExitCode {
    let case = match case::load(path) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    match harness::prepare::prepare(&case, out) {
        Ok(p) => {
            let s = p.packing.stress;
            println!(
                "{}: {} particles compressed to p0 = {:e} Pa in {:.1} s: stress xx {:.4e}, yy \
                 {:.4e}, zz {:.4e} Pa, solid fraction {:.4}, kinetic/elastic energy {:.2e}; \
                 wrote {}",
                case.name(),
                p.packing.particles.len(),
                p.packing.pressure,
                p.wall_seconds,
                s[0],
                s[1],
                s[2],
                p.packing.solid_fraction,
                p.kinetic_to_elastic,
                p.path.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}

fn cmd_run(path: &Path, out: &Path, codes: Option<Vec<String>>, vtk: bool) -> ExitCode {
    let codes = match select_codes(codes) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    let case = match case::load(path) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    let mut built = match build::build(&case) {
        Ok(b) => b,
        Err(e) => return bad_input(e),
    };
    built.vtk = vtk;
    if let Some(a) = built.advice {
        if built.scene.dt > a.recommended {
            eprintln!(
                "warning: {}: dt = {:e} s exceeds the recommended {:.4e} s (t_c/50 of the \
                 stiffest contact)",
                path.display(),
                built.scene.dt,
                a.recommended
            );
        }
    }
    let verdict = verify::verify_built(&case, &built, out, &codes);
    let Some(summary) = &verdict.summary else {
        eprintln!(
            "error: {}: {}",
            path.display(),
            verdict.message.as_deref().unwrap_or("the run failed")
        );
        return ExitCode::from(3);
    };
    println!(
        "{}: {} particles, {} steps in {:.3} s wall, {:.3} s CPU on {} threads: {:.4e} \
         particle-steps/s ({:.4e} per CPU-second)",
        summary.case,
        summary.particles,
        summary.steps,
        summary.wall_seconds,
        summary.cpu_seconds,
        summary.threads,
        summary.particle_steps_per_second,
        summary.particle_steps_per_cpu_second
    );
    if verdict.checks.is_empty() {
        println!(
            "no reference: {}",
            verdict.message.as_deref().unwrap_or("-")
        );
    } else {
        print!("{}", verify::table(std::slice::from_ref(&verdict)));
    }
    println!("wrote {}", out.join("engine").display());
    ExitCode::SUCCESS
}

fn cmd_check(paths: &[PathBuf]) -> ExitCode {
    let mut code = ExitCode::SUCCESS;
    for path in paths {
        let result = case::load(path).and_then(|c| build::build(&c).map(|b| (c, b)));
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

fn cmd_verify(
    cases: Option<PathBuf>,
    out: Option<PathBuf>,
    codes: Option<Vec<String>>,
) -> ExitCode {
    let codes = match select_codes(codes) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    let paths = match case_paths(cases) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let out = out.unwrap_or_else(|| PathBuf::from("reports").join(run_id()));
    if let Err(e) = std::fs::create_dir_all(&out) {
        return bad_input(format!("{}: {e}", out.display()));
    }
    let mut verdicts = Vec::new();
    for path in &paths {
        let v = verify::verify_path(path, &out, &codes);
        let codes_line: Vec<String> = v
            .codes
            .iter()
            .map(|c| format!("{} {}", c.code, c.status))
            .collect();
        eprintln!("{:<5} {}  {}", v.status, v.name, codes_line.join(", "));
        verdicts.push(v);
    }
    print!("{}", verify::table(&verdicts));
    let report = VerifyReport::from_verdicts(verdicts).with_codes(&codes);
    let json = out.join("verify.json");
    match serde_json::to_string_pretty(&report) {
        Ok(text) => {
            if let Err(e) = std::fs::write(&json, text + "\n") {
                eprintln!("error: {}: {e}", json.display());
                return ExitCode::from(3);
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(3);
        }
    }
    match report::write(&out) {
        Ok(index) => println!("report: {}", index.display()),
        Err(e) => eprintln!("error: cannot write the report: {e}"),
    }
    println!(
        "{} passed, {} failed, {} errors; wrote {}",
        report.passed,
        report.failed,
        report.errors,
        json.display()
    );
    if report.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn cmd_list(cases: Option<PathBuf>) -> ExitCode {
    let paths = match case_paths(cases) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let mut code = ExitCode::SUCCESS;
    for path in paths {
        match case::load(&path) {
            Ok(c) => println!(
                "{:<34} {:<10} {}",
                c.name(),
                c.file.case.kind.as_str(),
                c.file.case.description
            ),
            Err(e) => {
                eprintln!("error: {e}");
                code = ExitCode::from(2);
            }
        }
    }
    code
}

fn cmd_codes(cases: Option<PathBuf>) -> ExitCode {
    let paths = match case_paths(cases) {
        Ok(p) => p,
        Err(e) => return bad_input(e),
    };
    let codes = backend::external_codes();
    println!("code      installed  version");
    println!(
        "engine    yes        dembench {}",
        env!("CARGO_PKG_VERSION")
    );
    for c in &codes {
        let installed = backend::on_path(c.binary());
        let version = if installed {
            c.version().unwrap_or_else(|| "?".into())
        } else {
            format!("(install: {})", external::install_command(*c))
        };
        println!(
            "{:<9} {:<10} {}",
            c.name(),
            if installed { "yes" } else { "NO" },
            version
        );
    }
    println!();
    let mut header = format!("{:<34}", "case");
    for c in &codes {
        header.push_str(&format!(" {:<10}", c.name()));
    }
    println!("{header}");
    let mut reasons = Vec::new();
    for path in paths {
        let Ok(case) = case::load(&path) else {
            continue;
        };
        let Ok(built) = build::build(&case) else {
            continue;
        };
        let mut line = format!("{:<34}", case.name());
        for c in &codes {
            match c.supports(&case, &built) {
                Ok(()) => line.push_str(&format!(" {:<10}", "yes")),
                Err(r) => {
                    line.push_str(&format!(" {:<10}", "-"));
                    reasons.push(format!("{} / {}: unsupported: {r}", case.name(), c.name()));
                }
            }
        }
        println!("{line}");
    }
    println!();
    for r in reasons {
        println!("{r}");
    }
    ExitCode::SUCCESS
}

fn cmd_bench(
    codes: Option<Vec<String>>,
    steps: Option<u64>,
    case_path: Option<PathBuf>,
    out: Option<PathBuf>,
) -> ExitCode {
    let codes = match select_codes(codes) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    let path = case_path.unwrap_or_else(|| default_cases().join("bench/settle-10k.toml"));
    let out = out.unwrap_or_else(|| PathBuf::from("reports").join(format!("bench-{}", run_id())));
    match bench::run(&path, &out, &codes, steps) {
        Err(e) => bad_input(e),
        Ok(report) => {
            print!("{}", bench::table(&report));
            println!("wrote {}", out.join("bench.json").display());
            if report
                .results
                .iter()
                .any(|r| r.status == "failed" || (r.status == "not-installed" && verify::in_ci()))
            {
                ExitCode::from(3)
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            case,
            out,
            codes,
            vtk,
        } => cmd_run(&case, &out, codes, vtk),
        Command::Prepare { case, out } => cmd_prepare(&case, out.as_deref()),
        Command::Check { cases } => cmd_check(&cases),
        Command::Verify { cases, out, codes } => cmd_verify(cases, out, codes),
        Command::Codes { cases } => cmd_codes(cases),
        Command::Sweep {
            what:
                SweepKind::Stability {
                    case,
                    parameter,
                    values,
                    codes,
                    out,
                },
        } => {
            let codes = match select_codes(codes.or(Some(vec!["engine".into()]))) {
                Ok(c) => c,
                Err(e) => return bad_input(e),
            };
            if !harness::stability::PARAMETERS.contains(&parameter.as_str()) {
                return bad_input(format!(
                    "--parameter: unknown `{parameter}`, expected one of {}",
                    harness::stability::PARAMETERS.join(", ")
                ));
            }
            let values = values.unwrap_or_else(|| harness::stability::default_values(&parameter));
            let out = out.unwrap_or_else(|| {
                PathBuf::from("reports").join(format!("stability-{}", run_id()))
            });
            match harness::stability::sweep(&case, &parameter, &values, &codes, &out) {
                Ok(r) => {
                    print!("{}", harness::stability::table(&r));
                    println!("wrote {}", out.join("index.html").display());
                    ExitCode::SUCCESS
                }
                Err(e) => bad_input(e),
            }
        }
        Command::Sweep {
            what:
                SweepKind::Dt {
                    case,
                    divisions,
                    integrators,
                    precisions,
                    codes,
                    out,
                },
        } => {
            let mut chosen = Vec::new();
            for name in integrators.unwrap_or_default() {
                match name.as_str() {
                    "velocity_verlet" => chosen.push(harness::case::schema::Integrator::VelocityVerlet),
                    "symplectic_euler" => chosen.push(harness::case::schema::Integrator::SymplecticEuler),
                    "gear" => chosen.push(harness::case::schema::Integrator::Gear),
                    other => {
                        return bad_input(format!(
                            "--integrators: unknown `{other}`, expected velocity_verlet, symplectic_euler or gear"
                        ))
                    }
                }
            }
            let mut types = Vec::new();
            for name in precisions.unwrap_or_default() {
                match name.as_str() {
                    "f64" => types.push(harness::case::schema::PrecisionSpec::F64),
                    "f32" => types.push(harness::case::schema::PrecisionSpec::F32),
                    other => {
                        return bad_input(format!(
                            "--precisions: unknown `{other}`, expected f64 or f32"
                        ))
                    }
                }
            }
            let case_time = harness::case::load(&case).map(|c| c.file.time);
            let Ok(case_time) = case_time else {
                return bad_input(case_time.err().map(|e| e.to_string()).unwrap_or_default());
            };
            if chosen.is_empty() {
                chosen.push(case_time.integrator);
            }
            if types.is_empty() {
                types.push(case_time.precision);
            }
            let settings: Vec<harness::sweep::Setting> = chosen
                .iter()
                .flat_map(|i| types.iter().map(move |p| (*i, *p)))
                .collect();
            let codes = match select_codes(codes.or(Some(vec!["engine".into()]))) {
                Ok(c) => c,
                Err(e) => return bad_input(e),
            };
            let divisions = divisions.unwrap_or_else(|| harness::sweep::DEFAULT_DIVISIONS.to_vec());
            let out =
                out.unwrap_or_else(|| PathBuf::from("reports").join(format!("sweep-{}", run_id())));
            match harness::sweep::dt_sweep(&case, &divisions, &codes, &settings, &out) {
                Ok(r) => {
                    print!("{}", harness::sweep::table(&r));
                    println!("wrote {}", out.join("index.html").display());
                    ExitCode::SUCCESS
                }
                Err(e) => bad_input(e),
            }
        }
        Command::Report { dir } => match report::write(&dir) {
            Ok(index) => {
                println!("report: {}", index.display());
                ExitCode::SUCCESS
            }
            Err(e) => bad_input(e),
        },
        Command::Bench {
            codes,
            steps,
            case,
            out,
        } => cmd_bench(codes, steps, case, out),
        Command::List { cases } => cmd_list(cases),
    }
}
