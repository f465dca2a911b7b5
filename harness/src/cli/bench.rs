//! `dembench bench`: the bench decks in every code, side by side.

use super::{bad_input, code_name, default_cases, emit_json, out_dir, run_id, select_codes};
use harness::bench::{self, BenchOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long, value_delimiter = ',', value_parser = code_name)]
    codes: Option<Vec<String>>,
    /// Run only this many steps (default: the case's; for --scaling, 1e7 particle-steps and at
    /// least 1000 steps).
    #[arg(long)]
    steps: Option<u64>,
    /// A deck to run instead of the default ones (repeatable).
    #[arg(long = "case")]
    cases: Vec<PathBuf>,
    /// Engine thread counts, as in --threads 1,2; the first is the reference row.
    #[arg(long, value_delimiter = ',')]
    threads: Vec<usize>,
    /// Also run the first deck (bench/settle-10k by default) at 1e3, 1e4, 1e5 and 1e6
    /// particles in the engine, LIGGGHTS and LAMMPS.
    #[arg(long)]
    scaling: bool,
    /// The particle counts of the scaling study, as in --sizes 1000,10000.
    #[arg(long, value_delimiter = ',')]
    sizes: Option<Vec<usize>>,
    /// Run every deck this many times, round after round (every code once per round): each
    /// row is the median round's, and the spread of the rounds is the noise `dembench diff`
    /// judges a slowdown against.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
    repeat: u32,
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> ExitCode {
    let codes = select_codes(args.codes);
    if let Some(&0) = args.threads.iter().min() {
        return bad_input("--threads: expected thread counts of 1 or more, as in --threads 1,2");
    }
    // Without --case: every deck in cases/bench, settle-10k first (the scaling deck).
    let cases = if args.cases.is_empty() {
        let dir = default_cases().join("bench");
        match harness::case::load::discover(&dir) {
            Ok(mut found) => {
                found.sort_by_key(|p| !p.ends_with("settle-10k.toml"));
                found
            }
            Err(e) => return bad_input(e),
        }
    } else {
        args.cases
    };
    let id = run_id();
    let options = BenchOptions {
        cases,
        threads: args.threads,
        steps: args.steps,
        scaling: match (args.scaling, args.sizes) {
            (_, Some(sizes)) => sizes,
            (true, None) => bench::SCALING_SIZES.to_vec(),
            (false, None) => Vec::new(),
        },
        date: format!("{}-{}-{} UTC", &id[0..4], &id[4..6], &id[6..8]),
        repeat: args.repeat as usize,
    };
    let out = out_dir(args.out, "bench-");
    match bench::run(&options, &out, &codes) {
        Err(e) => bad_input(e),
        Ok(suite) => {
            for report in &suite.cases {
                say!("{}", bench::table(report));
                sayln!();
            }
            say!("{}", bench::scaling_table(&suite));
            sayln!("wrote {}", out.join("bench.json").display());
            emit_json(&suite);
            if bench::failed(&suite) {
                ExitCode::from(3)
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}
