//! `dembench report DIR`: the HTML report and summary.md of an earlier verify run.

use super::bad_input;
use std::path::Path;
use std::process::ExitCode;

pub fn run(dir: &Path) -> ExitCode {
    match harness::report::write(dir) {
        Ok(index) => {
            println!("report: {}", index.display());
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(e),
    }
}
