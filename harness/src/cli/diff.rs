//! `dembench diff RUN_A RUN_B`: what changed from one run to another ([`harness::diff`]).

use super::{bad_input, emit_json, out_dir};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The reference run's folder (a verify, sweep or bench run).
    a: PathBuf,
    /// The run judged against it, of the same kind.
    b: PathBuf,
    /// The relative tolerance of measured values and curves.
    #[arg(long, default_value_t = harness::baseline::DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// The slowdown of a bench row, in percent, that counts as a change (when it also exceeds
    /// the noise of the rows' repeats).
    #[arg(long, default_value_t = 5.0)]
    threshold: f64,
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> ExitCode {
    let non_negative = |x: f64| x >= 0.0 && x.is_finite();
    if !non_negative(args.tolerance) || !non_negative(args.threshold) {
        return bad_input("--tolerance and --threshold: expected finite numbers ≥ 0");
    }
    let d = match harness::diff::diff(&args.a, &args.b, args.tolerance, args.threshold) {
        Ok(d) => d,
        Err(e) => return bad_input(e),
    };
    say!("{}", d.text());
    let out = out_dir(args.out, "diff-");
    if let Err(e) = harness::diff::write(&d, &out) {
        eprintln!("error: {e}");
        return ExitCode::from(3);
    }
    sayln!("wrote {}", out.join("index.html").display());
    emit_json(&d);
    if d.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
