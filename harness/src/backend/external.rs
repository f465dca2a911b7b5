//! External codes: what each declares ([`ExternalCode`], and per case kind a [`CaseWriter`]),
//! and the one runner they share: detect the code, check the case is representable, write its
//! input, run it as a subprocess in its own directory with a timeout, and parse its output into
//! `series.csv` and `summary.json`.
//!
//! Every failure (not installed, unsupported, crash, timeout, unreadable output) becomes a
//! status with a message and the path of the log; nothing already written is removed.

use super::parallel::{self, Parallel};
use super::{on_path, Code, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::outcome::Failure;
use crate::reference::luding::AdhesiveUpdate;
use crate::series::Series;
use std::io::{Read, Write};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The time limit of a run with no particle-steps; each 1e6 particle-steps add
/// [`SECONDS_PER_MEGA_STEP`].
pub const BASE_TIMEOUT: Duration = Duration::from_secs(120);

/// Seconds of time limit per 1e6 particle-steps. The slowest run here, YADE on the dense
/// adhesive packing of `staged/pc-3d`, took 2.9 CPU-s per 1e6 particle-steps (1174 s in CI on
/// a slow day, within 9 % of the earlier limit of 3 s). `verify` shares the cores among
/// the engine and the external runs, so a run may take twice its CPU time; the limit leaves
/// about twice that again.
pub const SECONDS_PER_MEGA_STEP: f64 = 12.0;

/// `--timeout`, when given: the limit of every external run instead of the default.
static TIMEOUT: OnceLock<Duration> = OnceLock::new();

/// Sets the time limit of every external run (`--timeout SECONDS`).
pub fn set_timeout(limit: Duration) {
    let _ = TIMEOUT.set(limit);
}

/// The time limit of an external run of a built case: `--timeout`, or
/// [`BASE_TIMEOUT`] + [`SECONDS_PER_MEGA_STEP`] per 1e6 particle-steps.
pub fn timeout_for(built: &BuiltCase) -> Duration {
    if let Some(t) = TIMEOUT.get() {
        return *t;
    }
    let particle_steps = built.scene.particles.len() as f64 * built.scene.steps as f64;
    BASE_TIMEOUT + Duration::from_secs_f64(SECONDS_PER_MEGA_STEP * particle_steps / 1e6)
}

/// How much of each of a code's stdout and stderr is kept: 64 MB, or `DEMBENCH_OUTPUT_CAP`
/// bytes. The rest is read and dropped, and a last line says how much.
pub fn output_cap() -> u64 {
    std::env::var("DEMBENCH_OUTPUT_CAP")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64 << 20)
}

/// Copies `from` into `to` up to `cap` bytes, then drains the rest and notes its size.
fn copy_capped(mut from: impl Read, to: std::fs::File, cap: u64) {
    let mut to = std::io::BufWriter::new(to);
    let (mut kept, mut dropped) = (0u64, 0u64);
    let mut buf = [0u8; 64 * 1024];
    loop {
        let n = match from.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => n,
        };
        let keep = (cap.saturating_sub(kept) as usize).min(n);
        if keep > 0 && to.write_all(&buf[..keep]).is_err() {
            break;
        }
        kept += keep as u64;
        dropped += (n - keep) as u64;
    }
    if dropped > 0 {
        let _ = writeln!(
            to,
            "\n[dembench: output cut at {cap} bytes; {dropped} more bytes were dropped]"
        );
    }
    let _ = to.flush();
}

/// Ends a code's session (the child leads it, `sid` its pid): SIGTERM to its process group and
/// to every other process of the session (mpirun puts each rank in a group of its own), then
/// SIGKILL to whatever is left after `grace`.
fn end_session(sid: u32, grace: Duration) {
    let signal = |sig: libc::c_int| {
        // SAFETY: kill only sends a signal; a pid that has gone makes it fail harmlessly.
        unsafe { libc::kill(-(sid as libc::pid_t), sig) };
        for pid in crate::cpu::session_processes(sid) {
            unsafe { libc::kill(pid as libc::pid_t, sig) };
        }
    };
    signal(libc::SIGTERM);
    let start = Instant::now();
    while start.elapsed() < grace {
        if crate::cpu::session_processes(sid).is_empty() {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    signal(libc::SIGKILL);
}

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
    /// The command that runs the prepared input on one core (the caller sets the working
    /// directory).
    fn command(&self) -> Command;
    /// How the code runs on more cores ([`super::parallel`]).
    fn parallel(&self) -> Parallel {
        Parallel::Serial
    }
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
    /// `Ok` when the deck maps triangle-mesh walls (`[[mesh]]`), or why not; checked before
    /// [`Self::supports`] for a case that has them.
    fn meshes(&self, _case: &Case, _scene: &engine::simulation::Scene) -> Result<(), String> {
        Err("this code's deck maps plane walls only, not `[[mesh]]` walls".into())
    }
    /// Writes the input files into `dir`.
    fn prepare(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<(), String>;
    /// Reads the output in `dir` into a series in the common schema.
    fn parse(&self, case: &Case, built: &BuiltCase, dir: &Path) -> Result<Series, String>;
}

/// Whether a writer maps the case: its meshes first, then the rest.
fn supported(writer: &dyn CaseWriter, case: &Case, built: &BuiltCase) -> Result<(), String> {
    if !built.scene.meshes.is_empty() {
        writer.meshes(case, &built.scene)?;
    }
    writer.supports(case, built)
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
        supported(self.writer(case.file.case.kind)?, case, built)
    }

    fn run(&self, case: &Case, built: &BuiltCase, out: &Path) -> RunStatus {
        run(self, case, built, out, timeout_for(built))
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
    if let Err(reason) = supported(writer, case, built) {
        return RunStatus::Unsupported(reason);
    }
    let ranks = parallel::ranks(case);
    let (mut command, processes) = match parallel::command(code, ranks) {
        Ok(c) => c,
        Err(install) => return RunStatus::NotInstalled { install },
    };
    // mpirun under --ranks, else the code's binary: what a crash message names.
    let program = command.get_program().to_string_lossy().into_owned();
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
    // Its own session (and process group), so that a timeout or an interruption ends
    // everything it started.
    // SAFETY: between fork and exec the child only calls setsid, which is async-signal-safe.
    unsafe {
        command.pre_exec(|| {
            if libc::setsid() < 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        })
    };
    let mut child = match command
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => return fail(Failure::Crashed, format!("cannot start {program}: {e}")),
    };
    let cap = output_cap();
    let copiers: Vec<_> = [
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    ]
    .into_iter()
    .zip([stdout, stderr])
    .filter_map(|(pipe, file)| pipe.map(|p| std::thread::spawn(move || copy_capped(p, file, cap))))
    .collect();
    let sid = child.id();
    // The peak resident set, read while the child runs (every 10 ms; it can only grow): of the
    // code, or summed over the ranks of an MPI run (each at its own peak; mpirun left out).
    let mut peak_rss = None;
    let mut rank_peaks = std::collections::HashMap::new();
    let mut polls = 0u64;
    let waited = loop {
        if processes.is_none() {
            if let Some(b) = crate::cpu::peak_rss_bytes(child.id()) {
                peak_rss = Some(b);
            }
        } else if polls.is_multiple_of(10) {
            for (pid, b) in crate::cpu::session_peak_rss(sid, child.id()) {
                let peak = rank_peaks.entry(pid).or_insert(0);
                *peak = b.max(*peak);
            }
            peak_rss = (!rank_peaks.is_empty()).then(|| rank_peaks.values().sum());
        }
        polls += 1;
        match crate::cpu::try_wait_child(child.id()) {
            Ok(Some(usage)) => break Ok(usage),
            Ok(None) if start.elapsed() > timeout => {
                break Err((
                    Failure::TimedOut,
                    format!(
                        "timed out after {} s (the limit scales with the particle-steps; \
                         --timeout SECONDS sets it)",
                        timeout.as_secs()
                    ),
                ))
            }
            Ok(None) if crate::interrupt::received().is_some() => {
                let signal =
                    crate::interrupt::received().map_or("a signal".into(), crate::interrupt::name);
                break Err((
                    Failure::Interrupted,
                    format!(
                        "interrupted by {signal}; {} and its children ended",
                        code.binary()
                    ),
                ));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => {
                break Err((
                    Failure::Crashed,
                    format!("cannot wait for {}: {e}", code.binary()),
                ))
            }
        }
    };
    // Whatever the code left running in its group ends with it.
    end_session(sid, Duration::from_secs(2));
    if waited.is_err() {
        let _ = child.kill();
        let _ = child.wait();
    }
    for c in copiers {
        let _ = c.join();
    }
    let usage = match waited {
        Ok(usage) => usage,
        Err((failure, message)) => return fail(failure, message),
    };
    let wall = start.elapsed().as_secs_f64();
    let (status, cpu) = (usage.status, usage.cpu_seconds);
    if !status.success() {
        return fail(
            Failure::Crashed,
            format!(
                "{program} exited with {status}; see {} and {}",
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
        threads: if code.parallel() == Parallel::Serial {
            1
        } else {
            ranks
        },
        ranks: processes,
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
