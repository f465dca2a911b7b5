//! `dembench particles DIR` (each code's particles against the engine's) and `dembench export
//! DIR --format parquet` (Parquet copies of a run's tables, with the `polars` feature).

use super::bad_input;
use std::path::Path;
use std::process::ExitCode;

/// How `dembench particles` reads and joins the frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Reader {
    /// The csv crate and a merge of the two sorted tables (every build).
    Csv,
    /// A polars lazy query: its CSV reader, a join and a group-by (the `polars` feature).
    Polars,
}

/// The formats `dembench export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Parquet,
}

#[cfg(not(feature = "polars"))]
const WITHOUT: &str = "this dembench was built without the polars feature; build it with: \
                       cargo build --release --features polars";

pub fn particles(dir: &Path, reader: Reader) -> ExitCode {
    let compared = match reader {
        Reader::Csv => harness::particles::compare_run(dir),
        #[cfg(feature = "polars")]
        Reader::Polars => {
            harness::particles::compare_run_with(dir, harness::columnar::compare_frames)
        }
        #[cfg(not(feature = "polars"))]
        Reader::Polars => return bad_input(format!("--with polars: {WITHOUT}")),
    };
    let c = match compared {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    say!("{}", harness::particles::table(&c));
    match harness::particles::write(&c)
        .and_then(|()| harness::report::semilog::particle_distances(&c))
    {
        Ok(()) => {
            sayln!("wrote {}", dir.join("particles-vs-engine.csv").display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}

pub fn export(dir: &Path, format: Format) -> ExitCode {
    let Format::Parquet = format;
    #[cfg(not(feature = "polars"))]
    {
        bad_input(format!("export {}: {WITHOUT}", dir.display()))
    }
    #[cfg(feature = "polars")]
    {
        let files = match harness::columnar::csv_files(dir) {
            Ok(f) if !f.is_empty() => f,
            Ok(_) => return bad_input(format!("{}: no .csv file to export", dir.display())),
            Err(e) => return bad_input(e),
        };
        for csv in &files {
            match harness::columnar::to_parquet(csv) {
                Ok(out) => sayln!("wrote {}", out.display()),
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(3);
                }
            }
        }
        ExitCode::SUCCESS
    }
}
