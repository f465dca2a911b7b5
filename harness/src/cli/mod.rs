//! The command line: one file per command, each a thin layer over the library.

/// `print!` of a command's human lines: to stdout, or to stderr under `--json` (stdout then
/// holds the JSON document alone).
macro_rules! say {
    ($($t:tt)*) => {
        if $crate::cli::json() {
            eprint!($($t)*)
        } else {
            print!($($t)*)
        }
    };
}

/// `println!` of a command's human lines, as [`say!`].
macro_rules! sayln {
    ($($t:tt)*) => {
        if $crate::cli::json() {
            eprintln!($($t)*)
        } else {
            println!($($t)*)
        }
    };
}

mod bench;
mod check;
mod codes;
mod diff;
mod list;
mod particles;
mod plan;
mod prepare;
mod report;
mod run;
mod sweep;
mod verify;

use clap::{Parser, Subcommand};
use harness::backend::{self, Code};
use harness::outcome::in_ci;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use sweep::SweepKind;

#[derive(Parser)]
#[command(
    name = "dembench",
    version,
    about = "A DEM engine and its verification against closed forms and established codes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The time limit of each external code's run [s]. Default: 120 s plus 12 s per 1e6
    /// particle-steps of the case (four times what the slowest code here needs).
    #[arg(long, global = true, value_name = "SECONDS", value_parser = positive_seconds)]
    timeout: Option<f64>,
    /// Run LIGGGHTS and LAMMPS under `mpirun -np N` and YADE on N threads (`-j N`); the engine
    /// is unaffected (its threads are rayon's). Default 1.
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    ranks: Option<u32>,
    /// Print the result as JSON on stdout (verify, diff, bench, sweep, merge: the document the
    /// command writes to its .json file; verify's with its baseline comparison), and the lines
    /// meant for people on stderr.
    #[arg(long, global = true)]
    json: bool,
}

static JSON: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether `--json` was given.
pub fn json() -> bool {
    JSON.load(std::sync::atomic::Ordering::Relaxed)
}

/// Under `--json`, prints the command's result on stdout as one JSON document.
fn emit_json(value: &impl serde::Serialize) {
    if json() {
        match serde_json::to_string_pretty(value) {
            Ok(text) => println!("{text}"),
            Err(e) => eprintln!("error: cannot write the JSON: {e}"),
        }
    }
}

/// A `--timeout`: positive, finite seconds.
fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(s) if s > 0.0 && s.is_finite() => Ok(s),
        _ => Err(format!("`{text}`: expected a positive number of seconds")),
    }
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
        #[arg(long, value_delimiter = ',', value_parser = code_name)]
        codes: Option<Vec<String>>,
        /// Also write VTK files of the engine run (DIR/engine/vtk/*.vtu, *.vtp, *.pvd) for
        /// ParaView.
        #[arg(long)]
        vtk: bool,
        /// Move the scene's particle N by 1e-12 m along x before running, in every code: the
        /// chaos probe. The spread of a bulk case's results over a few nudged reruns is its
        /// own noise floor, from which its cross-code tolerances are set.
        #[arg(long, value_name = "N")]
        nudge: Option<usize>,
        /// Write the engine's whole state to DIR/engine/checkpoint.bin after every N-th step
        /// (an interrupted run writes one after its last step in any case).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
        checkpoint_every: Option<u64>,
        /// Continue the engine run whose output folder is DIR from its checkpoint: the result is
        /// bitwise the run that never stopped. The engine only; DIR replaces --out.
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        resume: Option<PathBuf>,
        /// Write N frames of every particle's position and velocity, in every code that can
        /// (the engine, LIGGGHTS, LAMMPS): DIR/<code>/particles.csv, for `dembench particles`.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..),
              conflicts_with_all = ["checkpoint_every", "resume"])]
        particles: Option<u64>,
    },
    /// How far each code's particles are from the engine's, frame by frame, in a run folder
    /// written with `dembench run --particles N`.
    Particles {
        dir: PathBuf,
        /// How to read and join the frames: the csv crate, or polars (the `polars` feature).
        #[arg(long, value_enum, default_value = "csv")]
        with: particles::Reader,
    },
    /// Copies of every CSV table under a run folder (series, particle frames) in another
    /// format: Parquet, for analysis in Python (the `polars` feature).
    Export {
        dir: PathBuf,
        #[arg(long, value_enum, default_value = "parquet")]
        format: particles::Format,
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
        /// Codes to run, comma-separated: engine, liggghts, lammps, yade, liggghts-hysteresis.
        /// Default: the engine and every installed code.
        #[arg(long, value_delimiter = ',', value_parser = code_name)]
        codes: Option<Vec<String>>,
        /// Also write the run as JUnit XML to this file: one test case per case × code.
        #[arg(long)]
        junit: Option<PathBuf>,
        /// Compare with an earlier verify run's directory: every quantity and series column of
        /// every case and code both hold; exit 1 when one moved beyond the tolerance.
        #[arg(long)]
        baseline: Option<PathBuf>,
        /// The relative tolerance of `--baseline`.
        #[arg(long, default_value_t = harness::baseline::DEFAULT_TOLERANCE)]
        baseline_tolerance: f64,
        /// Write the plan of this verify (one run per case) to FILE for `run-plan`, and run
        /// nothing.
        #[arg(long, value_name = "FILE")]
        plan: Option<PathBuf>,
    },
    /// Run share i of N of a plan (`verify --plan`, `sweep dt --plan`): the runs whose index k
    /// has k mod N = i.
    RunPlan {
        plan: PathBuf,
        /// i/N, with 0 ≤ i < N.
        #[arg(long)]
        shard: String,
        #[arg(long)]
        out: PathBuf,
    },
    /// Gather the shares of a plan into the verify.json and report, or the sweep.json, of the
    /// whole; a share missing or unfinished is named.
    Merge {
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Sweep a case: `dembench sweep dt CASE` (time step) or `dembench sweep stability CASE`.
    Sweep {
        #[command(subcommand)]
        what: SweepKind,
    },
    /// Write the HTML report and summary.md of an earlier verify run's directory.
    Report { dir: PathBuf },
    /// `dembench baseline save RUN --out DIR`: a compact baseline of a verify run, to commit.
    Baseline {
        #[command(subcommand)]
        what: BaselineKind,
    },
    /// Print the installed codes, what each runs by kind of case, and which shipped case each
    /// can represent.
    Codes {
        #[arg(long)]
        cases: Option<PathBuf>,
    },
    /// What changed from run A to run B: two verify, sweep or bench folders. Prints each
    /// change, writes diff.json and index.html into --out, and exits 1 past the tolerance.
    Diff(diff::Args),
    /// Run the bench decks (every case in cases/bench) in each code, one after another, and
    /// compare throughput and memory.
    Bench(bench::Args),
    /// List the cases with their kind and description.
    List {
        #[arg(long)]
        cases: Option<PathBuf>,
    },
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    harness::interrupt::install();
    // A closed pipe (`dembench check … | head -1`) ends the process quietly, as for any Unix
    // tool, instead of a panic in println!.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    JSON.store(cli.json, std::sync::atomic::Ordering::Relaxed);
    if let Some(n) = cli.ranks {
        backend::parallel::set_ranks(n as usize);
    }
    if let Some(t) = cli.timeout {
        backend::external::set_timeout(std::time::Duration::from_secs_f64(t));
    }
    match cli.command {
        Command::Run {
            case,
            out,
            codes,
            vtk,
            nudge,
            checkpoint_every,
            resume,
            particles,
        } => run::run(
            &case,
            &out,
            codes,
            run::Options {
                vtk,
                nudge,
                checkpoint_every,
                resume,
                particles,
            },
        ),
        Command::Particles { dir, with } => particles::particles(&dir, with),
        Command::Export { dir, format } => particles::export(&dir, format),
        Command::Prepare { case, out } => prepare::run(&case, out.as_deref()),
        Command::Check { cases } => check::run(&cases),
        Command::Verify {
            cases,
            codes,
            plan: Some(file),
            ..
        } => match case_paths(cases) {
            Ok(paths) => plan::write(&harness::plan::Plan::verify(paths, codes), &file),
            Err(e) => bad_input(e),
        },
        Command::Verify {
            cases,
            out,
            codes,
            junit,
            baseline,
            baseline_tolerance,
            plan: None,
        } => verify::run(
            cases,
            out,
            codes,
            verify::Extras {
                junit,
                baseline: baseline.map(|dir| (dir, baseline_tolerance)),
            },
        ),
        Command::RunPlan { plan, shard, out } => plan::run_plan(&plan, &shard, &out),
        Command::Merge { dirs, out } => plan::merge(&dirs, &out),
        Command::Codes { cases } => codes::run(cases),
        Command::Sweep { what } => sweep::run(what),
        Command::Report { dir } => report::run(&dir),
        Command::Baseline {
            what: BaselineKind::Save { run, out, rows },
        } => save_baseline(&run, &out, rows),
        Command::Bench(args) => bench::run(args),
        Command::Diff(args) => diff::run(args),
        Command::List { cases } => list::run(cases),
    }
}

/// A `--codes` entry: the name of a known code.
pub(super) fn code_name(name: &str) -> Result<String, String> {
    let names = backend::all_code_names();
    if names.contains(&name) {
        Ok(name.to_string())
    } else {
        Err(format!(
            "unknown code `{name}`, expected one of {}",
            names.join(", ")
        ))
    }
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

/// The output directory: the one given, or reports/<prefix><run id>.
fn out_dir(out: Option<PathBuf>, prefix: &str) -> PathBuf {
    out.unwrap_or_else(|| PathBuf::from("reports").join(format!("{prefix}{}", run_id())))
}

fn case_paths(cases: Option<PathBuf>) -> Result<Vec<PathBuf>, String> {
    let dir = cases.unwrap_or_else(default_cases);
    if dir.is_file() {
        return Ok(vec![dir]);
    }
    harness::case::load::discover(&dir).map_err(|e| e.to_string())
}

fn bad_input(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

/// The external codes asked for (`engine` in the list only says the engine runs, which it always
/// does), or every external code by default. Prints a loud line for each code that is not
/// installed; in CI, or when asked for by name, a missing code is kept and reported as not
/// installed (a failure in CI).
fn select_codes(codes: Option<Vec<String>>) -> Vec<&'static dyn Code> {
    let chosen: Vec<&'static dyn Code> = backend::external_codes()
        .into_iter()
        .filter(|c| {
            codes
                .as_ref()
                .is_none_or(|n| n.iter().any(|n| n == c.name()))
        })
        .collect();
    let ci = in_ci();
    let mut out = Vec::new();
    for c in chosen {
        match c.installed() {
            Ok(()) => out.push(c),
            Err(install) => {
                eprintln!(
                    "{}: {} is not installed; install it with: {install}",
                    if ci { "error" } else { "NOT INSTALLED" },
                    c.name(),
                );
                if ci || codes.is_some() {
                    out.push(c);
                }
            }
        }
    }
    out
}

/// Engine-only unless codes are asked for: what the sweeps run by default.
fn engine_unless(codes: Option<Vec<String>>) -> Vec<&'static dyn Code> {
    select_codes(codes.or(Some(vec!["engine".into()])))
}

#[derive(Subcommand)]
pub enum BaselineKind {
    /// Write the run's verify.json and its series downsampled to about --rows rows (no dumps,
    /// logs or plots) into --out, for `verify --baseline`.
    Save {
        /// A verify run's directory.
        run: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Rows kept of each series.
        #[arg(long, default_value_t = 400)]
        rows: usize,
    },
}

fn save_baseline(run: &Path, out: &Path, rows: usize) -> ExitCode {
    match harness::baseline::save(run, out, rows) {
        Ok(s) => {
            println!(
                "baseline: {} series and verify.json, {:.1} MB, in {}",
                s.series,
                s.bytes as f64 / 1e6,
                out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(e),
    }
}
