//! `dembench bench`: the bench case in every code, side by side.

use super::{bad_input, default_cases, out_dir, select_codes};
use harness::bench;
use harness::outcome::{in_ci, CodeStatus};
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(
    codes: Option<Vec<String>>,
    steps: Option<u64>,
    case: Option<PathBuf>,
    out: Option<PathBuf>,
) -> ExitCode {
    let codes = select_codes(codes);
    let path = case.unwrap_or_else(|| default_cases().join("bench/settle-10k.toml"));
    let out = out_dir(out, "bench-");
    match bench::run(&path, &out, &codes, steps) {
        Err(e) => bad_input(e),
        Ok(report) => {
            print!("{}", bench::table(&report));
            println!("wrote {}", out.join("bench.json").display());
            let failed = report.results.iter().any(|r| {
                r.status == CodeStatus::Failed || (r.status == CodeStatus::NotInstalled && in_ci())
            });
            if failed {
                ExitCode::from(3)
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}
