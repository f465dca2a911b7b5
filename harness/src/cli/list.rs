//! `dembench list`: the cases, their kinds and descriptions.

use super::{bad_input, case_paths};
use harness::case;
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(cases: Option<PathBuf>) -> ExitCode {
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
