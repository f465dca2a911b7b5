//! The codes a case runs in, behind one trait: [`Code`]. The engine runs in-process
//! ([`engine`]); LIGGGHTS, LAMMPS and YADE run as subprocesses ([`external`]) from inputs their
//! writers generate, and are parsed back into the same series. Every code leaves `series.csv`
//! and `summary.json` under `DIR/<code>/`, beside its generated inputs and logs, so that a run
//! can be repeated by hand.
//!
//! - [`engine`]: the built-in engine; [`engine_biaxial`] its biaxial recorder.
//! - [`external`]: the subprocess runner, and [`ExternalCode`] / [`CaseWriter`], what an external
//!   code declares: per case kind, the writer of its input, or why it has none.
//! - [`liggghts`], [`lammps`], [`yade`]: the external codes; [`lammps_family`] what LIGGGHTS and
//!   LAMMPS share, [`data_file`] their data file, [`dump`] their output.
//! - [`liggghts_hysteresis`]: LIGGGHTS once more, with Luding's law in its documented
//!   `model hooke/hysteresis` (a code of its own: `liggghts-hysteresis`).
//! - [`liggghts_biaxial`], [`yade_biaxial`], [`biaxial_walls`]: the biaxial box in the external
//!   codes.
//!
//! Adding a fifth code is one file here (an [`ExternalCode`] and its writers), its mappings in
//! `translate/`, and a line in [`codes`].

pub mod biaxial_walls;
pub mod data_file;
pub mod deck_walls;
pub mod dump;
pub mod engine;
pub mod engine_biaxial;
pub mod engine_clusters;
pub mod engine_rows;
pub mod engine_summary;
pub mod external;
pub mod lammps;
pub mod lammps_family;
pub mod liggghts;
pub mod liggghts_biaxial;
pub mod liggghts_hysteresis;
pub mod motion_expr;
pub mod parallel;
pub mod stl;
pub mod thermo;
pub mod yade;
pub mod yade_biaxial;
pub mod yade_cohfrict;
pub mod yade_facets;
pub mod yade_rows;
pub mod yade_staged;

pub use external::{CaseWriter, ExternalCode};

use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::outcome::{CodeStatus, Failure, Summary};
use crate::reference::luding::AdhesiveUpdate;
use std::path::{Path, PathBuf};

/// The outcome of running a case in one code.
#[derive(Debug)]
pub enum RunStatus {
    /// The run finished; its summary is here.
    Finished(Box<Summary>),
    /// The run stopped: unstable, crashed, timed out or unreadable. `log` is where to look.
    Failed {
        failure: Failure,
        message: String,
        log: PathBuf,
    },
    /// The code cannot represent the case.
    Unsupported(String),
    /// The code is not installed here.
    NotInstalled { install: String },
}

impl RunStatus {
    pub fn status(&self) -> CodeStatus {
        match self {
            RunStatus::Finished(_) => CodeStatus::Finished,
            RunStatus::Failed { .. } => CodeStatus::Failed,
            RunStatus::Unsupported(_) => CodeStatus::Unsupported,
            RunStatus::NotInstalled { .. } => CodeStatus::NotInstalled,
        }
    }
}

/// A code that runs cases: the engine, or an external code.
pub trait Code: Sync {
    /// The code's name, also its output directory: `engine`, `liggghts`, `lammps`, `yade`.
    fn name(&self) -> &'static str;
    /// `Err` with the install command when the code is not on this machine.
    fn installed(&self) -> Result<(), String>;
    /// The version line, when the code runs.
    fn version(&self) -> Option<String>;
    /// Whether the code runs this kind of case at all, or why not.
    fn runs_kind(&self, kind: CaseKind) -> Result<(), &'static str>;
    /// `Ok` when the code can represent the case, or the reason it cannot.
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String>;
    /// Runs the case, writing into `out/<name>/`.
    fn run(&self, case: &Case, built: &BuiltCase, out: &Path) -> RunStatus;
    /// How the code moves δ_max on Luding's adhesive branch, for the loop references.
    fn adhesive_update(&self) -> AdhesiveUpdate {
        AdhesiveUpdate::KeepK2
    }
}

/// Every code dembench knows, the engine first.
pub fn codes() -> Vec<&'static dyn Code> {
    vec![
        &engine::Engine,
        &liggghts::Liggghts,
        &lammps::Lammps,
        &yade::Yade,
        &liggghts_hysteresis::LiggghtsHysteresis,
    ]
}

/// Every code but the engine.
pub fn external_codes() -> Vec<&'static dyn Code> {
    codes().into_iter().skip(1).collect()
}

/// The names of every code, the engine first.
pub fn all_code_names() -> Vec<&'static str> {
    codes().iter().map(|c| c.name()).collect()
}

/// Makes `dir` an empty folder: a code's run never reads a file an earlier run left there, and
/// a folder never mixes two runs' results (an old summary beside a new error, say).
pub fn fresh_dir(dir: &Path) -> Result<(), String> {
    if dir.exists() {
        std::fs::remove_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))
}

/// Removes every code's folder under a case's output folder but `keep`'s, so that it holds this
/// run's codes only (a code not asked for, or that cannot run the case, leaves no earlier results
/// behind). A resumed engine run keeps its folder.
pub fn clear_code_dirs(out: &Path, keep: Option<&str>) -> Result<(), String> {
    for name in all_code_names().into_iter().filter(|n| Some(*n) != keep) {
        let dir = out.join(name);
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
    }
    Ok(())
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
