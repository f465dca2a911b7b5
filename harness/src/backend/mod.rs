//! Backends run a case in one code and leave `series.csv` and `summary.json` under
//! `DIR/<code>/`.

pub mod engine;

use crate::summary::Summary;
use std::path::PathBuf;

/// The outcome of running a case in one code.
#[derive(Debug)]
pub enum RunStatus {
    /// The run finished; its summary is here.
    Finished(Box<Summary>),
    /// The run stopped: unstable, crashed or unparsable. `log` is where to look.
    Failed { message: String, log: PathBuf },
}
