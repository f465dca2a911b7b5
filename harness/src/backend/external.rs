//! Running an external code: detect it, check the case is representable, write its input, run
//! it as a subprocess in its own directory with a timeout, and parse its output into
//! `series.csv` and `summary.json`.
//!
//! Every failure (not installed, unsupported, crash, timeout, unparsable output) becomes a
//! status with a message and the path of the log; nothing already written is removed.

use super::{on_path, ExternalCode, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::Case;
use crate::series::SeriesWriter;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// The default time limit of one external run.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(900);

/// The install command for a code.
pub fn install_command(code: &dyn ExternalCode) -> String {
    format!("apt-get install -y {}", code.package())
}

/// Runs a case in an external code under `out/<code>/`.
pub fn run(
    code: &dyn ExternalCode,
    case: &Case,
    built: &BuiltCase,
    out: &std::path::Path,
    timeout: Duration,
) -> RunStatus {
    if !on_path(code.binary()) {
        return RunStatus::NotInstalled {
            install: install_command(code),
        };
    }
    if let Err(reason) = code.supports(case, built) {
        return RunStatus::Unsupported(reason);
    }
    let dir = out.join(code.name());
    let log = code.log(&dir);
    let fail = |message: String| RunStatus::Failed {
        message,
        log: log.clone(),
    };
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return fail(format!("{}: {e}", dir.display()));
    }
    if let Err(e) = code.prepare(case, built, &dir) {
        return fail(format!("cannot write the input: {e}"));
    }
    let (stdout, stderr) = match (
        std::fs::File::create(dir.join("stdout.txt")),
        std::fs::File::create(dir.join("stderr.txt")),
    ) {
        (Ok(o), Ok(e)) => (o, e),
        _ => return fail(format!("cannot create the logs in {}", dir.display())),
    };
    let cpu0 = crate::cpu::children_seconds();
    let start = Instant::now();
    let mut child = match code
        .command(&dir)
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
    {
        Ok(c) => c,
        Err(e) => return fail(format!("cannot start {}: {e}", code.binary())),
    };
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if start.elapsed() > timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return fail(format!("timed out after {} s", timeout.as_secs()));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => return fail(format!("cannot wait for {}: {e}", code.binary())),
        }
    };
    let wall = start.elapsed().as_secs_f64();
    let cpu = crate::cpu::children_seconds() - cpu0;
    if !status.success() {
        return fail(format!(
            "{} exited with {status}; see {} and {}",
            code.binary(),
            dir.join("stderr.txt").display(),
            dir.join("stdout.txt").display()
        ));
    }
    let series = match code.parse(case, built, &dir) {
        Ok(s) => s,
        Err(e) => return fail(format!("unparsable output: {e}")),
    };
    let series_path = dir.join("series.csv");
    let written = SeriesWriter::create(&series_path, &series.columns).and_then(|mut w| {
        for r in &series.rows {
            w.write(r)?;
        }
        w.flush()
    });
    if let Err(e) = written {
        return fail(format!("{}: {e}", series_path.display()));
    }
    let timing = super::engine::Timing {
        wall_seconds: code.loop_seconds(&dir).unwrap_or(wall),
        cpu_seconds: cpu,
        threads: 1,
        neighbor_rebuilds: 0,
        contact_steps: 0,
    };
    match super::engine::summarize(case, built, code.name(), &series, timing, None) {
        Ok(summary) => match super::engine::write_summary(&dir, &summary) {
            Ok(_) => RunStatus::Finished(Box::new(summary)),
            Err(e) => fail(e),
        },
        Err(e) => fail(format!("cannot measure the output: {e}")),
    }
}
