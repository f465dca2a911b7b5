//! External codes on more than one core: `--ranks N`, or a case's `[run] ranks = N`, starts
//! LIGGGHTS and LAMMPS under `mpirun -np N` (OpenMPI, Debian's `openmpi-bin`) and YADE with
//! `-j N` threads. `--ranks` overrides the case's setting.
//!
//! The decks need nothing else: both MPI codes split the box into their default grid
//! (`processors * * *`, the grid of least surface between the ranks, which their log states:
//! `2 by 1 by 1 MPI processor grid`), their dumps are sorted by id (`dump_modify sort id`) and
//! their thermo sums are global, so the harness reads a 2-rank run as it reads a 1-rank one.
//!
//! OpenMPI refuses to start as root. As root, dembench passes `--allow-run-as-root` and says so
//! once on stderr, unless `OMPI_ALLOW_RUN_AS_ROOT` is set already (then the user has decided).
//! mpirun is started in a session of its own, as any code is, and the session is ended with it:
//! mpirun puts each rank in a process group of its own, so a group would not reach them. A
//! timeout, a signal or one rank's crash (mpirun aborts the others when one fails) leaves no
//! rank behind.

use super::external::ExternalCode;
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

/// How a code runs on more than one core.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parallel {
    /// MPI ranks, under mpirun.
    Mpi,
    /// Threads, set by this option and the count (`-j` for YADE).
    Threads(&'static str),
    /// One core only.
    Serial,
}

/// `--ranks`, when given.
static RANKS: OnceLock<usize> = OnceLock::new();

/// Sets the ranks (or threads) of every external run (`--ranks N`).
pub fn set_ranks(n: usize) {
    let _ = RANKS.set(n.max(1));
}

/// The ranks of a case's external runs: `--ranks`, else the case's `[run] ranks`, else 1.
pub fn ranks(case: &crate::case::Case) -> usize {
    RANKS
        .get()
        .copied()
        .or(case.file.run.ranks.map(|n| n.get()))
        .unwrap_or(1)
}

/// The MPI launcher looked up on PATH.
pub const MPIRUN: &str = "mpirun";

/// Whether the root note was printed.
static ROOT_NOTED: AtomicBool = AtomicBool::new(false);

/// The command that runs `code` on `ranks` cores, and how many processes it has (`None` for
/// one process, however many threads); `Err` with the install command when mpirun is missing.
pub fn command(code: &dyn ExternalCode, ranks: usize) -> Result<(Command, Option<usize>), String> {
    let serial = code.command();
    if ranks <= 1 {
        return Ok((serial, None));
    }
    match code.parallel() {
        Parallel::Serial => Ok((serial, None)),
        Parallel::Threads(option) => {
            let mut c = Command::new(serial.get_program());
            c.arg(option).arg(ranks.to_string()).args(serial.get_args());
            Ok((c, None))
        }
        Parallel::Mpi => {
            if !super::on_path(MPIRUN) {
                return Err("apt-get install -y openmpi-bin".into());
            }
            let mut c = Command::new(MPIRUN);
            c.arg("-np").arg(ranks.to_string());
            if as_root() && std::env::var_os("OMPI_ALLOW_RUN_AS_ROOT").is_none() {
                if !ROOT_NOTED.swap(true, Ordering::Relaxed) {
                    eprintln!(
                        "note: running as root, so mpirun is started with --allow-run-as-root \
                         (set OMPI_ALLOW_RUN_AS_ROOT to decide it yourself)"
                    );
                }
                c.arg("--allow-run-as-root");
            }
            c.arg(serial.get_program()).args(serial.get_args());
            Ok((c, Some(ranks)))
        }
    }
}

fn as_root() -> bool {
    // SAFETY: geteuid has no preconditions and cannot fail.
    unsafe { libc::geteuid() == 0 }
}
