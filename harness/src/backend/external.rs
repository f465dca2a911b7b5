//! External codes: what each declares ([`ExternalCode`], and per case kind a [`CaseWriter`]),
//! and the one runner they share: detect the code, check the case is representable, write its
//! input, run it as a subprocess in its own directory with a timeout, and parse its output into
//! `series.csv` and `summary.json`.
//!
//! Every failure (not installed, unsupported, crash, timeout, unreadable output) becomes a
//! status with a message and the path of the log; nothing already written is removed.

use super::{on_path, Code, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::outcome::Failure;
use crate::reference::luding::AdhesiveUpdate;
use crate::series::Series;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The default time limit of one external run.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(900);

/// An external code: how to find and start it, and which kinds of case it can take.
pub trait ExternalCode: Sync {
    /// The code's name, also its output directory: `liggghts`, `lammps`, `yade`.
    fn name(&self) -> &'static str;
    /// The Debian package that provides it.
    fn package(&self) -> &'static str;
    /// The binary looked up on PATH.
    fn binary(&self) -> &'static str;
    /// The version line, when the code runs.
    fn version(&self) -> Option<String>;
    /// The writer of this kind of case, or why the code has none.
    fn writer(&self, kind: CaseKind) -> Result<&'static dyn CaseWriter, &'static str>;
    /// The command that runs the prepared input (the caller sets the working directory).
    fn command(&self) -> Command;
    /// The log file a user should read when something goes wrong.
    fn log(&self, dir: &Path) -> PathBuf {
        dir.join("log.txt")
    }
    /// Seconds of the code's own main loop, from its log, when it reports one.
    fn loop_seconds(&self, _dir: &Path) -> Option<f64> {
        None
    }
    /// How the code moves δ_max on Luding's adhesive branch.
    fn adhesive_update(&self) -> AdhesiveUpdate {
        AdhesiveUpdate::KeepK2
    }
}

/// One code's input for one kind of case: whether a case maps, the files, and reading the
/// output back.
pub trait CaseWriter: Sync {
    /// `Ok` when the case maps, or why not.
    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String>;
    /// Writes the input files into `dir`.
    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String>;
    /// Reads the output in `dir` into a series in the common schema.
    fn parse(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String>;
}

/// The install command for a code.
pub fn install_command(code: &dyn ExternalCode) -> String {
    format!("apt-get install -y {}", code.package())
}

impl<T: ExternalCode> Code for T {
    fn name(&self) -> &'static str {
        ExternalCode::name(self)
    }

    fn installed(&self) -> Result<(), String> {
        if on_path(self.binary()) {
            Ok(())
        } else {
            Err(install_command(self))
        }
    }

    fn version(&self) -> Option<String> {
        ExternalCode::version(self)
    }

    fn runs_kind(&self, kind: CaseKind) -> Result<(), &'static str> {
        self.writer(kind).map(|_| ())
    }

    fn supports(&self, case: &Case, built: &BuiltCase) -> Result<(), String> {
        self.writer(case.file.case.kind)?.supports(case, built)
    }

    fn run(&self, case: &Case, built: &BuiltCase, out: &Path) -> RunStatus {
        run(self, case, built, out, DEFAULT_TIMEOUT)
    }

    fn adhesive_update(&self) -> AdhesiveUpdate {
        ExternalCode::adhesive_update(self)
    }
}

/// Runs a case in an external code under `out/<code>/`.
pub fn run(
    code: &dyn ExternalCode,
    case: &Case,
    built: &BuiltCase,
    out: &Path,
    timeout: Duration,
) -> RunStatus {
    if !on_path(code.binary()) {
        return RunStatus::NotInstalled {
            install: install_command(code),
        };
    }
    let writer = match code.writer(case.file.case.kind) {
        Ok(w) => w,
        Err(reason) => return RunStatus::Unsupported(reason.into()),
    };
    if let Err(reason) = writer.supports(case, built) {
        return RunStatus::Unsupported(reason);
    }
    let dir = out.join(code.name());
    let log = code.log(&dir);
    let fail = |failure: Failure, message: String| RunStatus::Failed {
        failure,
        message,
        log: log.clone(),
    };
    if let Err(e) = super::fresh_dir(&dir) {
        return fail(Failure::Io, e);
    }
    if let Err(e) = writer.prepare(case, built, &dir) {
        return fail(Failure::Io, format!("cannot write the input: {e}"));
    }
    let (stdout, stderr) = match (
        std::fs::File::create(dir.join("stdout.txt")),
        std::fs::File::create(dir.join("stderr.txt")),
    ) {
        (Ok(o), Ok(e)) => (o, e),
        _ => {
            return fail(
                Failure::Io,
                format!("cannot create the logs in {}", dir.display()),
            )
        }
    };
    let start = Instant::now();
    let mut child = match code
        .command()
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
    {
        Ok(c) => c,
        Err(e) => {
            return fail(
                Failure::Crashed,
                format!("cannot start {}: {e}", code.binary()),
            )
        }
    };
    // The peak resident set, read while the child runs (every 10 ms; it can only grow).
    let mut peak_rss = None;
    let usage = loop {
        if let Some(b) = crate::cpu::peak_rss_bytes(child.id()) {
            peak_rss = Some(b);
        }
        match crate::cpu::try_wait_child(child.id()) {
            Ok(Some(usage)) => break usage,
            Ok(None) if start.elapsed() > timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return fail(
                    Failure::TimedOut,
                    format!("timed out after {} s", timeout.as_secs()),
                );
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => {
                return fail(
                    Failure::Crashed,
                    format!("cannot wait for {}: {e}", code.binary()),
                )
            }
        }
    };
    let wall = start.elapsed().as_secs_f64();
    let (status, cpu) = (usage.status, usage.cpu_seconds);
    if !status.success() {
        return fail(
            Failure::Crashed,
            format!(
                "{} exited with {status}; see {} and {}",
                code.binary(),
                dir.join("stderr.txt").display(),
                dir.join("stdout.txt").display()
            ),
        );
    }
    let series = match writer.parse(case, built, &dir) {
        Ok(s) => s,
        Err(e) => return fail(Failure::Unreadable, format!("unparsable output: {e}")),
    };
    let series_path = dir.join("series.csv");
    if let Err(e) = series.write_csv(&series_path) {
        return fail(Failure::Io, format!("{}: {e}", series_path.display()));
    }
    let timing = super::engine::Timing {
        wall_seconds: code.loop_seconds(&dir).unwrap_or(wall),
        cpu_seconds: cpu,
        threads: 1,
        neighbor_rebuilds: 0,
        contact_steps: 0,
        phases: None,
        peak_memory_bytes: peak_rss,
    };
    match super::engine::summarize(case, built, code.name(), &series, timing, None) {
        Ok(summary) => match super::engine::write_summary(&dir, &summary) {
            Ok(_) => RunStatus::Finished(Box::new(summary)),
            Err(e) => fail(Failure::Io, e),
        },
        Err(e) => fail(
            Failure::Unreadable,
            format!("cannot measure the output: {e}"),
        ),
    }
}
