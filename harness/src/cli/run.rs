//! `dembench run CASE`: one case in the engine and the chosen codes.

use super::{bad_input, select_codes};
use harness::case;
use harness::case::build::{self, Checkpoints};
use harness::report::text;
use harness::runner;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// How far `--nudge` moves a particle [m].
const NUDGE: f64 = 1.0e-12;

/// What `dembench run` does beyond running the case.
pub struct Options {
    pub vtk: bool,
    pub nudge: Option<usize>,
    pub checkpoint_every: Option<u64>,
    /// The output folder of the run to continue.
    pub resume: Option<PathBuf>,
    /// Frames of every particle (`--particles N`).
    pub particles: Option<u64>,
}

pub fn run(path: &Path, out: &Path, codes: Option<Vec<String>>, options: Options) -> ExitCode {
    let Options {
        vtk,
        nudge,
        checkpoint_every,
        resume,
        particles,
    } = options;
    let out = resume.as_deref().unwrap_or(out);
    let codes = match (&resume, codes) {
        (None, codes) => select_codes(codes),
        (Some(_), Some(c)) if c.iter().any(|c| c != "engine") => {
            return bad_input(format!(
                "--resume continues the engine's run only, expected --codes engine, got --codes {}",
                c.join(",")
            ))
        }
        (Some(_), _) => Vec::new(),
    };
    let case = match case::load(path) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    let mut built = match build::build(&case) {
        Ok(b) => b,
        Err(e) => return bad_input(e),
    };
    if let Err(e) = harness::compare::cross::validate(&case, &harness::backend::all_code_names()) {
        return bad_input(format!("{}: {e}", path.display()));
    }
    built.vtk = vtk;
    // A silo or a pile writes its frames unasked; a checkpointed run writes none (a resumed run could
    // not continue them).
    if particles.is_some() || checkpoint_every.is_some() || resume.is_some() {
        built.particle_frames = particles;
    }
    built.checkpoints = Checkpoints {
        every: checkpoint_every,
        resume: resume.is_some(),
        nudge,
    };
    let loop_case = case.file.case.kind == harness::case::CaseKind::Loop;
    if loop_case && (checkpoint_every.is_some() || resume.is_some()) {
        return bad_input(format!(
            "{}: a loop case is a prescribed overlap path with no checkpoints, expected no \
             --checkpoint-every or --resume",
            path.display()
        ));
    }
    if resume.is_some() {
        // Refused before anything in the folder changes.
        if let Err(e) = harness::backend::engine::checkpoint::read(out, &case, nudge) {
            return bad_input(e);
        }
    }
    if let Some(k) = nudge {
        let n = built.scene.particles.len();
        let Some(x) = built.scene.particles.position.get_mut(k) else {
            eprintln!(
                "error: --nudge {k}: the case has particles 0 to {}, expected one of them",
                n.saturating_sub(1)
            );
            return ExitCode::from(2);
        };
        x.x += NUDGE;
        eprintln!(
            "nudged particle {k} ({}) by {NUDGE:e} m along x",
            built.origins[k]
        );
    }
    if let Some(a) = built.advice {
        if built.scene.dt > a.recommended {
            eprintln!(
                "warning: {}: dt = {:e} s exceeds the recommended {:.4e} s (t_c/50 of the \
                 stiffest contact)",
                path.display(),
                built.scene.dt,
                a.recommended
            );
        }
    }
    let verdict = runner::run_case(&case, &built, out, &codes);
    if let Some(signal) = harness::interrupt::received() {
        eprintln!(
            "interrupted by {}: {}; what finished is in {}",
            harness::interrupt::name(signal),
            verdict.message.as_deref().unwrap_or("the run stopped"),
            out.display()
        );
        return ExitCode::from(harness::interrupt::exit_code(signal));
    }
    let Some(summary) = &verdict.summary else {
        eprintln!(
            "error: {}: {}",
            path.display(),
            verdict.message.as_deref().unwrap_or("the run failed")
        );
        return ExitCode::from(3);
    };
    println!(
        "{}: {} particles, {} steps in {:.3} s wall, {:.3} s CPU on {} threads: {:.4e} \
         particle-steps/s ({:.4e} per CPU-second)",
        summary.case,
        summary.particles,
        summary.steps,
        summary.wall_seconds,
        summary.cpu_seconds,
        summary.threads,
        summary.particle_steps_per_second,
        summary.particle_steps_per_cpu_second
    );
    if verdict.checks.is_empty() {
        println!(
            "no reference: {}",
            verdict.message.as_deref().unwrap_or("-")
        );
    } else {
        print!("{}", text::table(std::slice::from_ref(&verdict)));
    }
    println!("wrote {}", out.join("engine").display());
    // As `verify`: 1 when a check failed or a code's run failed (or, in CI, a code is missing).
    match verdict.status {
        harness::outcome::CaseStatus::Pass => ExitCode::SUCCESS,
        harness::outcome::CaseStatus::Fail => ExitCode::from(1),
        harness::outcome::CaseStatus::Error => ExitCode::from(3),
    }
}
