//! `dembench`: run, check, verify, sweep, report and bench DEM cases.
//!
//! Exit codes: 0 success; 1 a verification failed; 2 bad input (the message names the file,
//! the field and what was expected); 3 a run went unstable or could not be measured.

mod cli;

/// Counts the heap, for the engine's memory figure in `dembench bench`.
#[global_allocator]
static ALLOCATOR: harness::alloc::Counting = harness::alloc::Counting;

fn main() -> std::process::ExitCode {
    ALLOCATOR.install();
    cli::main()
}
