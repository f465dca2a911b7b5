//! `dembench bench`: the bench decks in every code, side by side.

use super::{bad_input, default_cases, out_dir, run_id, select_codes};
use harness::bench::{self, BenchOptions};
use std::path::PathBuf;
use std::process::ExitCode;

pub struct Args {
    pub codes: Option<Vec<String>>,
    pub steps: Option<u64>,
    pub cases: Vec<PathBuf>,
    pub threads: Vec<usize>,
    pub scaling: bool,
    pub sizes: Option<Vec<usize>>,
    pub out: Option<PathBuf>,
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
    };
    let out = out_dir(args.out, "bench-");
    match bench::run(&options, &out, &codes) {
        Err(e) => bad_input(e),
        Ok(suite) => {
            for report in &suite.cases {
                print!("{}", bench::table(report));
                println!();
            }
            print!("{}", bench::scaling_table(&suite));
            println!("wrote {}", out.join("bench.json").display());
            if bench::failed(&suite) {
                ExitCode::from(3)
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}
