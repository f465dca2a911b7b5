//! Backends run a case in one code and leave `series.csv` and `summary.json` under
//! `DIR/<code>/`, beside the generated inputs and the logs, so a run can be repeated by hand.
//!
//! - [`engine`]: the built-in engine, in-process.
//! - [`liggghts`], [`lammps`], [`yade`]: the external codes, as subprocesses
//!   ([`external`] runs them), from decks written by [`data_file`] and the backends themselves,
//!   parsed back through [`dump`].

pub mod biaxial_walls;
pub mod data_file;
pub mod dump;
pub mod engine;
pub mod engine_biaxial;
pub mod external;
pub mod lammps;
pub mod lammps_family;
pub mod liggghts;
pub mod liggghts_biaxial;
pub mod yade;
pub mod yade_biaxial;

use crate::case::build::BuiltCase;
use crate::case::Case;
use crate::series::Series;
use crate::summary::Summary;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The outcome of running a case in one code.
#[derive(Debug)]
pub enum RunStatus {
    /// The run finished; its summary is here.
    Finished(Box<Summary>),
    /// The run stopped: unstable, crashed, timed out or unparsable. `log` is where to look.
    Failed { message: String, log: PathBuf },
    /// The code cannot represent the case.
    Unsupported(String),
    /// The code is not installed here.
    NotInstalled { install: String },
}

impl RunStatus {
    /// A one-word status: finished, failed, unsupported, not-installed.
    pub fn word(&self) -> &'static str {
        match self {
            RunStatus::Finished(_) => "finished",
            RunStatus::Failed { .. } => "failed",
            RunStatus::Unsupported(_) => "unsupported",
            RunStatus::NotInstalled { .. } => "not-installed",
        }
    }
}

/// An external code: how to detect it, what it can represent, how to write its input, run it
/// and read its output.
pub trait ExternalCode: Sync {
    /// The code's name, also its output directory: `liggghts`, `lammps`, `yade`.
    fn name(&self) -> &'static str;
    /// The Debian package that provides it.
    fn package(&self) -> &'static str;
    /// The binary looked up on PATH.
    fn binary(&self) -> &'static str;
    /// The version line, when the code runs.
    fn version(&self) -> Option<String>;
    /// `Ok` when the code can represent the case, or the reason it cannot.
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String>;
    /// Writes the code's input files into `dir`.
    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String>;
    /// The command that runs the prepared input in `dir` (the working directory is set by the
    /// caller).
    fn command(&self, dir: &Path) -> Command;
    /// Reads the code's output in `dir` into a series in the common schema.
    fn parse(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String>;
    /// The log file a user should read when something goes wrong.
    fn log(&self, dir: &Path) -> PathBuf {
        dir.join("log.txt")
    }
    /// Seconds of the code's own main loop, from its log, when it reports one.
    fn loop_seconds(&self, _dir: &Path) -> Option<f64> {
        None
    }
}

/// Every external code dembench knows.
pub fn external_codes() -> Vec<&'static dyn ExternalCode> {
    vec![&liggghts::Liggghts, &lammps::Lammps, &yade::Yade]
}

/// The names of every code, the engine first.
pub fn all_code_names() -> Vec<&'static str> {
    let mut v = vec!["engine"];
    v.extend(external_codes().iter().map(|c| c.name()));
    v
}

/// Whether a binary is on PATH.
pub fn on_path(binary: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|d| {
            let p = d.join(binary);
            p.is_file()
        })
    })
}
