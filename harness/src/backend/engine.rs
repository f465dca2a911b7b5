//! The built-in engine as a backend: runs a case in-process and writes its series and summary.

pub mod checkpoint;

use super::engine_biaxial::{BiaxialRecorder, StagedExtras};
use super::engine_clusters::ClusterRecorder;
pub use super::engine_summary::{summarize, Timing};
use super::{Code, RunStatus};
use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::measure::biaxial::{self, BiaxialBox};
use crate::measure::bulk::heap_growth;
use crate::measure::staged;
use crate::measure::{clusters, cooling, silo};
use crate::outcome::{BulkSummary, Failure, Summary};
use crate::series::{Series, SeriesWriter};
use engine::dimension::Dimension;
use engine::observe::{Body, Observer, StepView};
use engine::simulation::{self, RunError};
use engine::Vec3;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Column names of a two-body series with `bodies` particles.
pub fn two_body_columns(bodies: usize) -> Vec<String> {
    let mut c = vec!["t".to_string(), "overlap".into(), "normal_force".into()];
    for b in 1..=bodies {
        c.extend(["x", "y", "z"].map(|a| format!("{a}{b}")));
    }
    for p in ['v', 'w'] {
        for b in 1..=bodies {
            c.extend(["x", "y", "z"].map(|a| format!("{p}{b}{a}")));
        }
    }
    c
}

/// Column names of a bulk series.
pub const BULK_COLUMNS: [&str; 8] = [
    "t",
    "kinetic_energy",
    "rotational_energy",
    "elastic_energy",
    "contacts",
    "max_overlap",
    "wall_force_z",
    "center_of_mass_z",
];

/// Records series rows; writes them as they come.
struct Recorder {
    kind: CaseKind,
    every: u64,
    series: Series,
    writer: SeriesWriter,
    io_error: Option<std::io::Error>,
    progress: Option<ProgressBar>,
    /// Trapezoidal impulse of gravity and walls, and the initial momentum.
    impulse: Vec3,
    momentum0: Vec3,
    total_mass: f64,
    impulse_scale: f64,
    last_scale: f64,
    /// The momentum at the last step seen.
    momentum: Vec3,
    last_external: Vec3,
    biaxial: Option<BiaxialRecorder>,
    vtk: Option<crate::vtk::VtkWriter>,
    /// Every particle's frames (`--particles`).
    particles: Option<crate::particles::FrameWriter>,
    clusters: Option<ClusterRecorder>,
    /// A bulk run's heap in use at a tenth of its steps and at its end.
    heap_at_tenth: Option<usize>,
    heap_at_end: Option<usize>,
    /// A cooling gas: Σ m|v| at the start, and the largest |P − P₀| since.
    gas_momentum_scale: f64,
    gas_momentum_drift: f64,
    dimension: Dimension,
    checkpoints: checkpoint::Writer,
}

impl Recorder {
    /// The heap the kept series rows take [bytes]: the outer vector's buffer and each row's.
    fn rows_bytes(&self) -> usize {
        self.series.rows.capacity() * std::mem::size_of::<Vec<f64>>()
            + self
                .series
                .rows
                .iter()
                .map(|r| r.capacity() * std::mem::size_of::<f64>())
                .sum::<usize>()
    }

    fn push(&mut self, row: Vec<f64>) {
        if self.io_error.is_none() {
            if let Err(e) = self.writer.write(&row) {
                self.io_error = Some(e);
            }
        }
        self.series.rows.push(row);
    }

    fn two_body_row(view: &StepView<'_>) -> Vec<f64> {
        let s = view.state;
        // The scene's particles 0 and 1, wherever the engine keeps them.
        let (p0, p1) = (view.index(0), view.index(1 % s.len()));
        let (overlap, force) = match (view.walls.first(), view.meshes.first()) {
            // One sphere on a mesh: its overlap with the nearest point, the mesh's force on it
            // along the normal there.
            (None, Some(m)) => {
                let (q, n) = m.nearest_at(&s.position[p0], view.time);
                let overlap = s.radius[p0] - (s.position[p0] - q).dot(&n);
                (overlap, -view.mesh_forces[0].dot(&n))
            }
            (wall, _) => {
                let overlap = match wall {
                    Some(w) => s.radius[p0] - w.nearest(&s.position[p0]).distance,
                    None => s.radius[p0] + s.radius[p1] - view.separation(p0, p1).norm(),
                };
                let force = view
                    .contacts()
                    .find(|c| match c.b {
                        Body::Particle(b) => (c.a, b) == (p0, p1) || (c.a, b) == (p1, p0),
                        Body::Wall(0) => c.a == p0,
                        Body::Wall(_) => false,
                    })
                    .map_or(0.0, |c| c.normal_force);
                (overlap, force)
            }
        };
        let mut row = vec![view.time, overlap, force];
        for field in [&s.position, &s.velocity, &s.angular_velocity] {
            for k in 0..s.len() {
                row.extend(field[view.index(k)].iter());
            }
        }
        row
    }

    /// t, T = Σm|v − v_cm|²/(D·M), T_rot = ΣI|ω|²/(D_rot·M), the two kinetic energies and
    /// the contacts.
    fn cooling_row(view: &StepView<'_>, dimension: Dimension) -> Vec<f64> {
        let s = view.state;
        let mass: f64 = s.mass.iter().sum();
        let (dim, dim_rot) = match dimension {
            Dimension::Two => (2.0, 1.0),
            Dimension::Three => (3.0, 3.0),
        };
        let (translational, rotational) = (s.translational_energy(), s.rotational_energy());
        let v_cm = view.momentum / mass;
        let peculiar = translational - 0.5 * mass * v_cm.norm_squared();
        vec![
            view.time,
            2.0 * peculiar / (dim * mass),
            2.0 * rotational / (dim_rot * mass),
            translational,
            rotational,
            view.contacts as f64,
        ]
    }
}

impl Observer for Recorder {
    fn stop(&self) -> bool {
        crate::interrupt::received().is_some()
    }

    fn checkpoint_due(&self, step: u64, stopping: bool) -> bool {
        self.checkpoints.due(step, stopping)
    }

    fn checkpoint(&mut self, checkpoint: engine::checkpoint::Checkpoint) {
        self.save_checkpoint(checkpoint);
    }

    /// The rows read the particles at their steps, a bulk row only their sums (the last step's
    /// view is always whole); the biaxial, VTK, particle and cluster writers at every step.
    fn reads_state(&self, step: u64) -> bool {
        self.biaxial.is_some()
            || self.vtk.is_some()
            || self.particles.is_some()
            || self.clusters.is_some()
            || (step.is_multiple_of(self.every) && self.kind != CaseKind::Bulk)
    }

    /// A bulk case's row ([`super::engine_rows::bulk`]).
    fn reads_sums(&self, step: u64) -> bool {
        self.kind == CaseKind::Bulk && step.is_multiple_of(self.every)
    }

    fn observe(&mut self, view: &StepView<'_>) {
        if self.kind.is_gas() {
            if view.step == 0 {
                self.momentum0 = view.momentum;
                let s = view.state;
                self.gas_momentum_scale = s
                    .mass
                    .iter()
                    .zip(&s.velocity)
                    .map(|(m, v)| m * v.norm())
                    .sum();
            }
            let drift = (view.momentum - self.momentum0).norm();
            self.gas_momentum_drift = self.gas_momentum_drift.max(drift);
        }
        if self.kind == CaseKind::Bulk {
            if view.step == 0 {
                self.total_mass = view.state.mass.iter().sum();
            }
            // The gross impulse, Σ|M·g| + |F_walls| + |F_meshes| (the meshes' on the particles),
            // scales the balance: the net impulse of a sample resting on a floor is zero.
            let meshes = -view.mesh_forces.iter().sum::<Vec3>();
            let external = self.total_mass * view.gravity + view.wall_force + meshes;
            let external_scale =
                (self.total_mass * view.gravity).norm() + view.wall_force.norm() + meshes.norm();
            if view.step == 0 {
                self.momentum0 = view.momentum;
            } else {
                self.impulse += 0.5 * view.dt * (self.last_external + external);
                self.impulse_scale += 0.5 * view.dt * (self.last_scale + external_scale);
            }
            self.last_external = external;
            self.last_scale = external_scale;
            self.momentum = view.momentum;
            // Less the recorder's own rows, which grow by design.
            if view.step == view.total_steps / 10 || view.step == view.total_steps {
                let heap =
                    crate::alloc::in_use_bytes().map(|b| b.saturating_sub(self.rows_bytes()));
                if view.step == view.total_steps {
                    self.heap_at_end = heap;
                } else {
                    self.heap_at_tenth = heap;
                }
            }
        }
        if let Some(b) = &mut self.biaxial {
            if let Err(e) = b.observe(view) {
                self.io_error.get_or_insert(e);
            }
        }
        if let Some(v) = &mut self.vtk {
            if let Err(e) = v.observe(view) {
                self.io_error.get_or_insert(e);
            }
        }
        if let Some(p) = &mut self.particles {
            if let Err(e) = p.observe(view) {
                self.io_error.get_or_insert(e);
            }
        }
        if view.step.is_multiple_of(self.every) || view.step == view.total_steps {
            let row = match (&self.biaxial, self.kind) {
                (Some(b), _) => b.row(view),
                (None, CaseKind::Bulk) => super::engine_rows::bulk(view),
                (None, CaseKind::Cooling) => Self::cooling_row(view, self.dimension),
                (None, CaseKind::Silo) => super::engine_rows::silo(view),
                (None, CaseKind::Pile) => super::engine_rows::pile(view),
                (None, CaseKind::Agglomeration) => {
                    // The cooling row, the clusters, then the contacts.
                    let mut row = Self::cooling_row(view, self.dimension);
                    let contacts = row.pop();
                    if let Some(c) = &mut self.clusters {
                        match c.observe(view) {
                            Ok(columns) => row.extend(columns),
                            Err(e) => {
                                self.io_error.get_or_insert(std::io::Error::other(e));
                                row.extend([f64::NAN; 4]);
                            }
                        }
                    }
                    row.extend(contacts);
                    row
                }
                _ => Self::two_body_row(view),
            };
            self.push(row);
        }
        if let Some(p) = &self.progress {
            if view.step.is_multiple_of(1000) {
                p.set_position(view.step);
            }
        }
    }
}

/// The engine as a [`Code`]: every kind of case, in-process.
pub struct Engine;

impl Code for Engine {
    fn name(&self) -> &'static str {
        "engine"
    }

    fn installed(&self) -> Result<(), String> {
        Ok(())
    }

    fn version(&self) -> Option<String> {
        Some(format!("dembench {}", env!("CARGO_PKG_VERSION")))
    }

    fn runs_kind(&self, _kind: CaseKind) -> Result<(), &'static str> {
        Ok(())
    }

    fn supports(&self, _case: &Case, _built: &BuiltCase) -> Result<(), String> {
        Ok(())
    }

    fn run(&self, case: &Case, built: &BuiltCase, out: &Path) -> RunStatus {
        run(case, built, out).unwrap_or_else(|message| RunStatus::Failed {
            failure: Failure::Io,
            message,
            log: out.join("engine"),
        })
    }
}

/// Runs a built case in the engine, writing `out/engine/series.csv` and `summary.json`.
pub fn run(case: &Case, built: &BuiltCase, out: &Path) -> Result<RunStatus, String> {
    let dir = out.join("engine");
    let scene = &built.scene;
    let kind = case.file.case.kind;
    let resume = if built.checkpoints.resume {
        if kind == CaseKind::Loop {
            return Err("a loop case has no checkpoints: it is a prescribed path, rerun it".into());
        }
        let cp = checkpoint::read(out, case, built.checkpoints.nudge)?;
        // This run's results replace the earlier ones; the snapshots and VTK frames written
        // before the checkpoint stay, those after it are written again.
        for stale in ["summary.json", "error.txt"] {
            let path = dir.join(stale);
            if path.exists() {
                std::fs::remove_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            }
        }
        Some(cp)
    } else {
        super::fresh_dir(&dir)?;
        None
    };
    if kind == CaseKind::Loop {
        return run_loop(case, built, &dir);
    }
    let columns = match kind {
        CaseKind::Bulk => BULK_COLUMNS.iter().map(|s| s.to_string()).collect(),
        CaseKind::Silo => silo::COLUMNS.iter().map(|s| s.to_string()).collect(),
        CaseKind::Pile => crate::measure::pile::COLUMNS
            .iter()
            .map(|s| s.to_string())
            .collect(),
        CaseKind::Cooling => cooling::COLUMNS
            .iter()
            .chain(&["contacts"])
            .map(|s| s.to_string())
            .collect(),
        CaseKind::Agglomeration => cooling::COLUMNS
            .iter()
            .chain(&clusters::COLUMNS)
            .chain(&["contacts"])
            .map(|s| s.to_string())
            .collect(),
        CaseKind::Biaxial | CaseKind::Cyclic => biaxial::COLUMNS
            .iter()
            .chain(&biaxial::ENGINE_COLUMNS)
            .map(|s| s.to_string())
            .collect(),
        CaseKind::Staged => biaxial::COLUMNS
            .iter()
            .chain(&biaxial::ENGINE_COLUMNS)
            .chain(&staged::STAGED_COLUMNS)
            .map(|s| s.to_string())
            .collect(),
        _ => two_body_columns(scene.particles.len()),
    };
    let series_path = dir.join("series.csv");
    let writer = SeriesWriter::create(&series_path, &columns)
        .map_err(|e| format!("{}: {e}", series_path.display()))?;
    let every = case.series_every(scene.steps);
    let progress = (std::io::stderr().is_terminal() && scene.steps >= 20_000).then(|| {
        let p = ProgressBar::new(scene.steps);
        p.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} steps, eta {eta}")
                .expect("static template")
                .progress_chars("=> "),
        );
        p.set_message(case.name().to_string());
        p
    });
    let mut recorder = Recorder {
        kind,
        every,
        series: Series {
            columns,
            rows: Vec::new(),
        },
        writer,
        io_error: None,
        progress,
        impulse: Vec3::zeros(),
        momentum0: Vec3::zeros(),
        total_mass: 0.0,
        impulse_scale: 0.0,
        last_scale: 0.0,
        momentum: Vec3::zeros(),
        last_external: Vec3::zeros(),
        biaxial: match kind {
            CaseKind::Biaxial | CaseKind::Cyclic => Some(BiaxialRecorder::new(
                BiaxialBox::of(scene)?,
                &case.file.output.snapshots,
                &dir,
            )),
            CaseKind::Staged => Some(BiaxialRecorder::staged(
                staged::staged_box(scene)?,
                StagedExtras {
                    stages: built.stages.clone(),
                    solid: staged::solid_volume(scene),
                    law: scene.law.normal,
                },
                &dir,
            )),
            _ => None,
        },
        vtk: built.vtk.then(|| {
            let frames = case.file.output.vtk_frames.unwrap_or(20).max(1);
            crate::vtk::VtkWriter::new(&dir.join("vtk"), (scene.steps / frames).max(1))
        }),
        particles: crate::particles::every_for(built)
            .map(|every| crate::particles::FrameWriter::new(&dir, every))
            .transpose()
            .map_err(|e| format!("{}: {e}", dir.join(crate::particles::FILE).display()))?,
        heap_at_tenth: None,
        heap_at_end: None,
        clusters: (kind == CaseKind::Agglomeration)
            .then(|| ClusterRecorder::new(&dir, scene.dimension)),
        gas_momentum_scale: 0.0,
        gas_momentum_drift: 0.0,
        dimension: scene.dimension,
        checkpoints: checkpoint::Writer::new(case, &dir, &built.checkpoints)?,
    };
    let heap0 = crate::alloc::reset_peak();
    let cpu0 = crate::cpu::process_seconds();
    let result = match resume {
        Some(cp) => {
            recorder
                .resume_from(cp.recorder)
                .map_err(|e| format!("{}: {e}", series_path.display()))?;
            if let Some(p) = &recorder.progress {
                p.set_position(cp.engine.step);
            }
            simulation::resume(scene, &cp.engine, &mut recorder)
        }
        None => simulation::run(scene, &mut recorder),
    };
    let cpu_seconds = crate::cpu::process_seconds() - cpu0;
    let peak_memory_bytes =
        crate::alloc::peak_bytes_since_reset().map(|p| p.saturating_sub(heap0) as u64);
    if let Some(p) = &recorder.progress {
        p.finish_and_clear();
    }
    let flushed = recorder
        .writer
        .flush()
        .and_then(|()| match &mut recorder.particles {
            Some(p) => p.flush(),
            None => Ok(()),
        });
    if let Some(e) = recorder.io_error.take().or(flushed.err()) {
        return Err(format!("{}: {e}", series_path.display()));
    }
    let stats = match result {
        Ok(stats) => stats,
        Err(RunError::Unstable(i)) => {
            let log = dir.join("error.txt");
            let origin = built.origins.get(i.particle()).cloned().unwrap_or_default();
            let message = format!(
                "{i} [{origin}; dt = {:e} s{}]; the series up to the failure is in {}",
                scene.dt,
                built
                    .advice
                    .map(|a| format!(", recommended ≤ {:.4e} s", a.recommended))
                    .unwrap_or_default(),
                series_path.display()
            );
            std::fs::write(&log, format!("{message}\n")).map_err(|e| e.to_string())?;
            return Ok(RunStatus::Failed {
                failure: Failure::Unstable,
                message,
                log,
            });
        }
        Err(e @ RunError::InvalidScene(_)) => return Err(e.to_string()),
    };
    if stats.steps < scene.steps {
        let written = recorder.checkpoints.written;
        return checkpoint::interrupted(case, out, [stats.steps, scene.steps], written);
    }

    recorder.checkpoints.remove()?;
    let bulk = (kind == CaseKind::Bulk).then(|| {
        let delta_p = recorder.momentum - recorder.momentum0;
        BulkSummary {
            final_kinetic_energy: 0.0,
            max_contacts: stats.max_contacts,
            momentum_balance: Some(
                (delta_p - recorder.impulse).norm() / recorder.impulse_scale.max(1e-300),
            ),
            energy_gain: 0.0,
            energy_drift_per_step: 0.0,
            energy_drift_per_second: 0.0,
            heap_growth: heap_growth(recorder.heap_at_tenth, recorder.heap_at_end, heap0),
        }
    });
    let timing = Timing {
        wall_seconds: stats.wall_seconds,
        cpu_seconds,
        threads: rayon::current_num_threads(),
        neighbor_rebuilds: stats.neighbor_rebuilds,
        contact_steps: stats.contact_steps,
        phases: Some(stats.phases),
        peak_memory_bytes,
        ranks: None,
    };
    match summarize(case, built, "engine", &recorder.series, timing, bulk) {
        Ok(mut summary) => {
            summary.largest_overlap = Some(stats.max_overlap_fraction);
            if kind.is_gas() {
                summary.measured.insert(
                    "momentum_balance".into(),
                    recorder.gas_momentum_drift / recorder.gas_momentum_scale.max(1e-300),
                );
            }
            write_summary(&dir, &summary)?;
            Ok(RunStatus::Finished(Box::new(summary)))
        }
        Err(message) => Ok(RunStatus::Failed {
            failure: Failure::Unreadable,
            message: format!("cannot measure the run: {message}"),
            log: series_path,
        }),
    }
}

/// Runs a loop case: the scene's law driven along the prescribed overlap path.
fn run_loop(case: &Case, built: &BuiltCase, dir: &Path) -> Result<RunStatus, String> {
    let path: Vec<(f64, f64)> = case
        .file
        .overlap_loop
        .as_ref()
        .ok_or("a loop case needs a [loop] path")?
        .path
        .iter()
        .map(|p| (p[0], p[1]))
        .collect();
    let start = std::time::Instant::now();
    let cpu0 = crate::cpu::process_seconds();
    let samples =
        engine::prescribed::overlap_path(&built.scene, &path).map_err(|e| e.to_string())?;
    let (wall, cpu) = (
        start.elapsed().as_secs_f64(),
        crate::cpu::process_seconds() - cpu0,
    );
    let columns: Vec<String> = LOOP_COLUMNS.iter().map(|c| c.to_string()).collect();
    let series = Series {
        columns,
        rows: samples
            .iter()
            .map(|p| vec![p.time, p.overlap, p.overlap_rate, p.normal_force])
            .collect(),
    };
    let series_path = dir.join("series.csv");
    series
        .write_csv(&series_path)
        .map_err(|e| format!("{}: {e}", series_path.display()))?;
    let timing = Timing {
        wall_seconds: wall,
        cpu_seconds: cpu,
        threads: 1,
        neighbor_rebuilds: 0,
        contact_steps: samples.iter().filter(|p| p.overlap > 0.0).count() as u64,
        phases: None,
        peak_memory_bytes: None,
        ranks: None,
    };
    let summary = summarize(case, built, "engine", &series, timing, None)?;
    write_summary(dir, &summary)?;
    Ok(RunStatus::Finished(Box::new(summary)))
}

/// Column names of a loop series.
pub const LOOP_COLUMNS: [&str; 4] = ["t", "overlap", "overlap_rate", "normal_force"];

/// Writes `summary.json` into a code's directory.
pub fn write_summary(dir: &Path, summary: &Summary) -> Result<PathBuf, String> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(summary).map_err(|e| e.to_string())?;
    std::fs::write(&path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}
