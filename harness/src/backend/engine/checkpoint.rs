//! Checkpoints of an engine run. `dembench run --checkpoint-every N` writes
//! `DIR/engine/checkpoint.bin` after every N-th step, and an interrupted run (SIGINT, SIGTERM)
//! writes one after its last step whether asked or not; `dembench run CASE --resume DIR`
//! continues from it.
//!
//! The file holds the engine's [`Checkpoint`] (the whole simulation state) and what the run's
//! recorder has gathered: the series rows so far, the momentum balance's running sums, the
//! rotations and snapshots of a biaxial box, the VTK frames. A resumed run therefore writes the
//! same `series.csv` and `summary.json` as a run that never stopped, bit for bit (the timings
//! aside, and the heap growth, which one process cannot measure of another). It is postcard
//! (serde's compact binary form), written to a temporary file, synced and renamed into place,
//! so that a run killed while writing leaves the previous checkpoint whole. A finished run
//! removes it: nothing is left to continue.

use super::Recorder;
use crate::backend::engine_biaxial::BiaxialProgress;
use crate::backend::RunStatus;
use crate::case::build::Checkpoints;
use crate::case::Case;
use crate::outcome::Failure;
use engine::checkpoint::Checkpoint;
use engine::Vec3;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The checkpoint's file name in the engine's folder.
pub const FILE: &str = "checkpoint.bin";

/// The layout of the file, the engine's state included; a checkpoint of another layout is
/// refused. 2 since the mesh contacts keep their overlap (2026-12-25).
const FORMAT: u32 = 2;

/// A checkpoint file: the engine's state and the recorder's.
#[derive(Serialize, Deserialize)]
pub struct RunCheckpoint {
    format: u32,
    /// The dembench version that wrote it.
    dembench: String,
    /// The case file's text when the run started: a checkpoint continues only that case.
    case_text: String,
    nudge: Option<usize>,
    pub engine: Checkpoint,
    pub(super) recorder: RecorderState,
}

/// What the recorder has gathered up to the checkpoint's step.
#[derive(Serialize, Deserialize)]
pub(super) struct RecorderState {
    rows: Vec<Vec<f64>>,
    impulse: Vec3,
    momentum0: Vec3,
    total_mass: f64,
    impulse_scale: f64,
    last_scale: f64,
    momentum: Vec3,
    last_external: Vec3,
    heap_at_tenth: Option<usize>,
    heap_at_end: Option<usize>,
    gas_momentum_scale: f64,
    gas_momentum_drift: f64,
    biaxial: Option<BiaxialProgress>,
    vtk_frames: Option<Vec<(f64, String, String)>>,
    clusters: Option<Vec<f64>>,
}

/// Where a case's output folder keeps its checkpoint.
pub fn path(out: &Path) -> PathBuf {
    out.join("engine").join(FILE)
}

/// Reads the checkpoint in the output folder `out` and checks that it continues this case, run
/// with this `--nudge`.
pub fn read(out: &Path, case: &Case, nudge: Option<usize>) -> Result<RunCheckpoint, String> {
    let path = path(out);
    let bytes = std::fs::read(&path).map_err(|e| {
        format!(
            "{}: {e}; a run writes its checkpoint with --checkpoint-every N, or when interrupted",
            path.display()
        )
    })?;
    let cp: RunCheckpoint = postcard::from_bytes(&bytes)
        .map_err(|e| format!("{}: not a dembench checkpoint ({e})", path.display()))?;
    let refuse = |what: String| Err(format!("{}: {what}", path.display()));
    if cp.format != FORMAT {
        return refuse(format!(
            "checkpoint layout {}, expected {FORMAT}",
            cp.format
        ));
    }
    let version = env!("CARGO_PKG_VERSION");
    if cp.dembench != version {
        return refuse(format!(
            "written by dembench {}, this is {version}: a checkpoint continues only the version \
             that wrote it",
            cp.dembench
        ));
    }
    if cp.case_text != case_text(case)? {
        return refuse(format!(
            "written for another text of {}: the case changed since, so the run cannot continue",
            case.path.display()
        ));
    }
    if cp.nudge != nudge {
        let said =
            |n: Option<usize>| n.map_or("no --nudge".to_string(), |k| format!("--nudge {k}"));
        return refuse(format!(
            "written by a run with {}, expected {} as now",
            said(cp.nudge),
            said(nudge)
        ));
    }
    Ok(cp)
}

fn case_text(case: &Case) -> Result<String, String> {
    std::fs::read_to_string(&case.path).map_err(|e| format!("{}: {e}", case.path.display()))
}

/// Writes the recorder's checkpoints.
pub(super) struct Writer {
    every: Option<u64>,
    path: PathBuf,
    case_text: String,
    nudge: Option<usize>,
    /// The step of the last checkpoint written.
    pub written: Option<u64>,
}

impl Writer {
    pub fn new(case: &Case, dir: &Path, options: &Checkpoints) -> Result<Self, String> {
        Ok(Writer {
            every: options.every,
            path: dir.join(FILE),
            case_text: case_text(case)?,
            nudge: options.nudge,
            written: None,
        })
    }

    /// Whether a checkpoint is due after `step`: every `--checkpoint-every` steps, and always
    /// when the run stops early.
    pub fn due(&self, step: u64, stopping: bool) -> bool {
        stopping || self.every.is_some_and(|n| step.is_multiple_of(n))
    }

    /// Removes the checkpoint of a finished run.
    pub fn remove(&self) -> Result<(), String> {
        match std::fs::remove_file(&self.path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(format!("{}: {e}", self.path.display()))
            }
            _ => Ok(()),
        }
    }
}

impl Recorder {
    /// What the recorder has gathered, for a checkpoint.
    fn state(&self) -> RecorderState {
        RecorderState {
            rows: self.series.rows.clone(),
            impulse: self.impulse,
            momentum0: self.momentum0,
            total_mass: self.total_mass,
            impulse_scale: self.impulse_scale,
            last_scale: self.last_scale,
            momentum: self.momentum,
            last_external: self.last_external,
            heap_at_tenth: self.heap_at_tenth,
            heap_at_end: self.heap_at_end,
            gas_momentum_scale: self.gas_momentum_scale,
            gas_momentum_drift: self.gas_momentum_drift,
            biaxial: self.biaxial.as_ref().map(|b| b.progress()),
            vtk_frames: self.vtk.as_ref().map(|v| v.frames().to_vec()),
            clusters: self.clusters.as_ref().map(|c| c.pending().to_vec()),
        }
    }

    /// Writes a checkpoint of the engine's state and the recorder's, atomically.
    pub(super) fn save_checkpoint(&mut self, engine: Checkpoint) {
        let step = engine.step;
        let w = &self.checkpoints;
        let file = RunCheckpoint {
            format: FORMAT,
            dembench: env!("CARGO_PKG_VERSION").to_string(),
            case_text: w.case_text.clone(),
            nudge: w.nudge,
            engine,
            recorder: self.state(),
        };
        let tmp = w.path.with_extension("bin.tmp");
        let written = std::fs::File::create(&tmp)
            .and_then(|f| {
                let mut out = std::io::BufWriter::new(f);
                postcard::to_io(&file, &mut out).map_err(std::io::Error::other)?;
                out.flush()?;
                out.get_ref().sync_all()
            })
            .and_then(|()| std::fs::rename(&tmp, &w.path));
        match written {
            Ok(()) => self.checkpoints.written = Some(step),
            Err(e) => {
                let e = std::io::Error::new(e.kind(), format!("{}: {e}", w.path.display()));
                self.io_error.get_or_insert(e);
            }
        }
    }

    /// Continues from a checkpoint: takes its state and writes its rows into the new series.
    pub(super) fn resume_from(&mut self, s: RecorderState) -> std::io::Result<()> {
        for row in &s.rows {
            self.writer.write(row)?;
        }
        self.writer.flush()?;
        self.series.rows = s.rows;
        (self.impulse, self.momentum0) = (s.impulse, s.momentum0);
        (self.total_mass, self.impulse_scale) = (s.total_mass, s.impulse_scale);
        (self.last_scale, self.momentum) = (s.last_scale, s.momentum);
        self.last_external = s.last_external;
        // The heap of the process that wrote the checkpoint says nothing of this one's: a
        // resumed run measures no heap growth across the checkpoint.
        let _ = (s.heap_at_tenth, s.heap_at_end);
        self.gas_momentum_scale = s.gas_momentum_scale;
        self.gas_momentum_drift = s.gas_momentum_drift;
        if let (Some(b), Some(p)) = (&mut self.biaxial, s.biaxial) {
            b.resume(p);
        }
        if let (Some(v), Some(frames)) = (&mut self.vtk, s.vtk_frames) {
            v.resume(frames);
        }
        if let (Some(c), Some(pending)) = (&mut self.clusters, s.clusters) {
            c.resume(pending);
        }
        Ok(())
    }
}

/// The end of a run of `steps` that a signal stopped after `last_step`: the series up to it is on disk
/// (flushed), the summary is a marker saying `incomplete`, with the step of the checkpoint
/// written at the stop, and the message says how to continue.
pub(super) fn interrupted(
    case: &Case,
    out: &Path,
    [last_step, steps]: [u64; 2],
    checkpoint: Option<u64>,
) -> Result<RunStatus, String> {
    let signal = crate::interrupt::received().map_or("a signal".into(), crate::interrupt::name);
    let dir = out.join("engine");
    let path = dir.join("summary.json");
    let marker = serde_json::json!({
        "case": case.name(),
        "code": "engine",
        "incomplete": true,
        "signal": signal,
        "last_step": last_step,
        "steps": steps,
        "checkpoint_step": checkpoint,
    });
    std::fs::write(&path, format!("{marker:#}\n"))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let resume = match checkpoint {
        Some(k) if k == last_step => format!(
            "; continue it with: dembench run {} --resume {}",
            case.path.display(),
            out.display()
        ),
        _ => String::new(),
    };
    Ok(RunStatus::Failed {
        failure: Failure::Interrupted,
        message: format!(
            "interrupted by {signal} after step {last_step} of {steps}; the series up to it is in \
             {}{resume}",
            dir.join("series.csv").display(),
        ),
        log: path,
    })
}
