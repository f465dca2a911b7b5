//! `dembench`: run, check, verify, sweep, report and bench DEM cases.
//!
//! Exit codes: 0 success; 1 a verification failed; 2 bad input (the message names the file,
//! the field and what was expected); 3 a run went unstable or could not be measured.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
