//! Measuring any code's series into a [`Summary`], by the case's kind: the one function every
//! backend's run ends in, and the cost figures ([`Timing`]) it carries.

use crate::case::build::BuiltCase;
use crate::case::{Case, CaseKind};
use crate::measure::biaxial::{self, BiaxialBox};
use crate::measure::bulk::{energy_gain, total_energy};
use crate::measure::collision::{self, TwoBodies};
use crate::measure::motion;
use crate::measure::staged;
use crate::measure::{agglomeration, cooling};
use crate::outcome::{BulkSummary, Phases, Summary};
use crate::series::Series;
use engine::contact::NormalModel;
use std::collections::BTreeMap;

/// The restitution a law's dashpot is calibrated to realise, if any.
fn restitution_target(normal: &NormalModel) -> Option<f64> {
    use engine::contact::normal::calibrate::RestitutionRule::Realised;
    match normal {
        NormalModel::Linear(p) if p.damping.is_none() && p.restitution_rule == Realised => {
            p.restitution.filter(|e| *e < 1.0)
        }
        NormalModel::Hertz(p) if p.restitution_rule == Realised => {
            p.restitution.filter(|e| *e < 1.0)
        }
        _ => None,
    }
}
/// The cost of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timing {
    pub wall_seconds: f64,
    pub cpu_seconds: f64,
    pub threads: usize,
    pub neighbor_rebuilds: u64,
    pub contact_steps: u64,
    /// The engine's wall seconds by phase of the step.
    pub phases: Option<Phases>,
    /// The memory the run took: the engine's peak heap during the run above what was in use
    /// before it, or an external code's peak resident set.
    pub peak_memory_bytes: Option<u64>,
    /// The MPI ranks of a code run under mpirun.
    pub ranks: Option<usize>,
}

/// Measures a series of any code into a summary, by the case's kind. `bulk` carries what only
/// the engine measures in-process (the momentum balance, the contact count).
pub fn summarize(
    case: &Case,
    built: &BuiltCase,
    code: &str,
    series: &Series,
    timing: Timing,
    bulk: Option<BulkSummary>,
) -> Result<Summary, String> {
    let scene = &built.scene;
    let kind = case.file.case.kind;
    let mut measured = BTreeMap::new();
    let mut collision_summary = None;
    let mut bulk_summary = None;
    match kind {
        CaseKind::Collision => {
            let bodies = TwoBodies {
                mass: scene.particles.mass.clone(),
                inertia: scene.particles.inertia.clone(),
                wall: scene.walls.first().cloned(),
                periodic: scene.periodic,
            };
            collision_summary = Some(collision::measure(series, &bodies)?);
        }
        CaseKind::Motion => {
            let expect = case
                .file
                .motion
                .as_ref()
                .map(|m| m.expect)
                .ok_or("a motion case needs [motion]")?;
            measured = motion::measure(series, &motion::MotionGeometry::of(scene), expect)?;
        }
        CaseKind::Bulk => {
            let last = series.rows.last().ok_or("empty series")?;
            let energy = |name: &str| series.index(name).map_or(0.0, |k| last[k]);
            let mut b = bulk.unwrap_or(BulkSummary {
                final_kinetic_energy: 0.0,
                max_contacts: 0,
                momentum_balance: None,
                energy_gain: 0.0,
                energy_drift_per_step: 0.0,
                energy_drift_per_second: 0.0,
                heap_growth: None,
            });
            b.final_kinetic_energy = energy("kinetic_energy") + energy("rotational_energy");
            b.energy_gain = energy_gain(series, scene).unwrap_or(0.0);
            if let Some(e) = total_energy(series, scene) {
                let (first, last) = (e[0], e[e.len() - 1]);
                let drift = (last - first) / first.abs().max(1e-300);
                b.energy_drift_per_step = drift / scene.steps.max(1) as f64;
                b.energy_drift_per_second = drift / (scene.steps as f64 * scene.dt);
            }
            bulk_summary = Some(b);
        }
        CaseKind::Biaxial => {
            let geometry = BiaxialBox::of(scene)?;
            measured = biaxial::measure(series, &geometry)?;
        }
        CaseKind::Cyclic => {
            measured = crate::measure::cyclic::measure(series, scene)?;
        }
        CaseKind::Staged => {
            measured = staged::measure(series, scene, &built.stages)?;
        }
        CaseKind::Cooling => {
            measured = cooling::measure(series, case.file.cooling.fit_until)?;
        }
        CaseKind::Agglomeration => {
            measured = agglomeration::measure(series, scene.particles.len())?;
        }
        CaseKind::Silo => {
            let spec = case.file.silo.as_ref().ok_or("a silo case needs [silo]")?;
            let total: f64 = scene.particles.mass.iter().sum();
            measured = crate::measure::silo::measure(series, spec.steady_from, total)?;
        }
        CaseKind::Pile => {
            let setup = crate::measure::pile::Setup::of(case, scene)?;
            measured = crate::measure::pile::measure(series, &setup)?;
        }
        CaseKind::Loop => {
            let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
            let (d, f) = (col("overlap")?, col("normal_force")?);
            let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
            measured.insert("max_overlap".into(), max(&d));
            measured.insert("max_normal_force".into(), max(&f));
            measured.insert("min_normal_force".into(), min(&f));
        }
    }
    let n = scene.particles.len();
    let particle_steps = (n as u64 * scene.steps) as f64;
    Ok(Summary {
        case: case.name().to_string(),
        code: code.into(),
        kind,
        model: case.file.contact.normal.name().into(),
        limit_force: case.file.contact.normal.limit_force(),
        restitution_target: restitution_target(&case.file.contact.normal),
        dt: scene.dt,
        steps: scene.steps,
        particles: n,
        wall_seconds: timing.wall_seconds,
        cpu_seconds: timing.cpu_seconds,
        particle_steps_per_second: particle_steps / timing.wall_seconds.max(1e-12),
        particle_steps_per_cpu_second: particle_steps / timing.cpu_seconds.max(1e-12),
        threads: timing.threads,
        ranks: timing.ranks,
        neighbor_rebuilds: timing.neighbor_rebuilds,
        contact_steps: timing.contact_steps,
        phases: timing.phases,
        peak_memory_bytes: timing.peak_memory_bytes,
        largest_overlap: None,
        collision: collision_summary,
        bulk: bulk_summary,
        measured,
    })
}
