//! `summary.json`: what one code measured in one case.

use crate::case::CaseKind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The summary of one collision (measured by the `measure::collision` module).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CollisionSummary {
    #[serde(deserialize_with = "super::nan::or_null")]
    pub restitution: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub contact_duration: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub force_duration: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub max_overlap: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub max_normal_force: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub kinetic_energy_before: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub kinetic_energy_after: f64,
    /// Time of first touch [s].
    #[serde(deserialize_with = "super::nan::or_null")]
    pub contact_start: f64,
    /// Approach and separation normal speeds [m/s].
    #[serde(deserialize_with = "super::nan::or_null")]
    pub approach_speed: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub separation_speed: f64,
    /// Whether the bodies were still in contact at the end of the run: they stuck, and the
    /// restitution is 0 and the durations are lower bounds.
    pub stuck: bool,
    /// The tangential speed of the centre and the spin magnitude after the contact.
    #[serde(deserialize_with = "super::nan::or_null")]
    pub tangential_speed_after: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub spin_after: f64,
    /// Two spheres (no wall): |L_end − L_0| over the scale Σ(m·|x|·|v| + I·|ω|) of the first
    /// and last rows, with L = Σ(m·x × v + I·ω) about the origin. Contacts exert no external
    /// torque, so only the torque arms' consistency with the forces can change it. NaN with a
    /// wall.
    #[serde(
        default = "super::nan::missing",
        deserialize_with = "super::nan::or_null"
    )]
    pub angular_momentum_balance: f64,
}

/// The summary of a bulk run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BulkSummary {
    #[serde(deserialize_with = "super::nan::or_null")]
    pub final_kinetic_energy: f64,
    pub max_contacts: usize,
    /// |ΔP − J| / J_gross: the change of total momentum against the impulse J of gravity and
    /// walls, relative to the gross impulse ∫(|M·g| + |F_walls|) dt,
    /// integrated with the same trapezoidal weights velocity Verlet applies. Pair forces cancel
    /// in this balance only if they are equal and opposite. Engine only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub momentum_balance: Option<f64>,
    /// The largest gain of kinetic plus gravitational energy, relative to the initial kinetic
    /// energy plus M·|g|·r_max (gravity along z).
    #[serde(deserialize_with = "super::nan::or_null")]
    pub energy_gain: f64,
    /// (E_end − E_0)/|E_0| of kinetic + elastic + gravitational energy, per step and per second.
    #[serde(deserialize_with = "super::nan::or_null")]
    pub energy_drift_per_step: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    pub energy_drift_per_second: f64,
    /// (heap at the end − heap at a tenth of the run)/heap at a tenth of the run: the engine
    /// allocates only at neighbour-list rebuilds, so a steady run's heap stops growing once its
    /// lists have their size. Engine only, with the counting allocator (`dembench`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heap_growth: Option<f64>,
}

/// The engine's wall seconds by phase of the step, as the engine measures them.
pub use engine::simulation::PhaseTimes as Phases;

/// The summary of one run. In JSON its kind's measures sit beside the common fields; reading
/// it back, the kind says which they are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SummaryFile")]
pub struct Summary {
    pub case: String,
    pub code: String,
    pub kind: CaseKind,
    pub model: String,
    pub limit_force: bool,
    /// The restitution the case asks the dashpot to realise (a linear or Hertz law with a
    /// target e < 1 and the default rule); none otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution_target: Option<f64>,
    pub dt: f64,
    pub steps: u64,
    pub particles: usize,
    pub wall_seconds: f64,
    pub cpu_seconds: f64,
    pub particle_steps_per_second: f64,
    pub particle_steps_per_cpu_second: f64,
    pub threads: usize,
    pub neighbor_rebuilds: u64,
    pub contact_steps: u64,
    /// The engine's phase times; none for an external code.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases: Option<Phases>,
    /// The memory the run took [bytes]: the engine's peak heap above what was in use before the
    /// run, or an external code's peak resident set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_memory_bytes: Option<u64>,
    /// The MPI ranks of an external code run under mpirun (`--ranks`); none for one process.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranks: Option<usize>,
    /// The largest overlap of the run over the smaller radius of its pair (of the sphere's at
    /// a wall). Engine only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub largest_overlap: Option<f64>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub collision: Option<CollisionSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub bulk: Option<BulkSummary>,
    /// Further named measurements (loop, motion and biaxial cases).
    #[serde(flatten)]
    pub measured: BTreeMap<String, f64>,
}

/// A summary as it stands in JSON: the common fields, and the rest.
#[derive(Deserialize)]
struct SummaryFile {
    case: String,
    code: String,
    kind: CaseKind,
    model: String,
    limit_force: bool,
    #[serde(default)]
    restitution_target: Option<f64>,
    dt: f64,
    steps: u64,
    particles: usize,
    wall_seconds: f64,
    cpu_seconds: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    particle_steps_per_second: f64,
    #[serde(deserialize_with = "super::nan::or_null")]
    particle_steps_per_cpu_second: f64,
    threads: usize,
    neighbor_rebuilds: u64,
    contact_steps: u64,
    #[serde(default)]
    phases: Option<Phases>,
    #[serde(default)]
    peak_memory_bytes: Option<u64>,
    #[serde(default)]
    ranks: Option<usize>,
    #[serde(default)]
    largest_overlap: Option<f64>,
    #[serde(flatten)]
    rest: serde_json::Map<String, serde_json::Value>,
}

impl TryFrom<SummaryFile> for Summary {
    type Error = String;

    fn try_from(f: SummaryFile) -> Result<Self, String> {
        let rest = serde_json::Value::Object(f.rest);
        let (mut collision, mut bulk, mut measured) = (None, None, BTreeMap::new());
        match f.kind {
            CaseKind::Collision => {
                collision = Some(serde_json::from_value(rest).map_err(|e| e.to_string())?)
            }
            CaseKind::Bulk => bulk = Some(serde_json::from_value(rest).map_err(|e| e.to_string())?),
            _ => {
                measured = super::nan::map_or_null(rest).map_err(|e| e.to_string())?;
            }
        }
        Ok(Summary {
            case: f.case,
            code: f.code,
            kind: f.kind,
            model: f.model,
            limit_force: f.limit_force,
            restitution_target: f.restitution_target,
            dt: f.dt,
            steps: f.steps,
            particles: f.particles,
            wall_seconds: f.wall_seconds,
            cpu_seconds: f.cpu_seconds,
            particle_steps_per_second: f.particle_steps_per_second,
            particle_steps_per_cpu_second: f.particle_steps_per_cpu_second,
            threads: f.threads,
            neighbor_rebuilds: f.neighbor_rebuilds,
            contact_steps: f.contact_steps,
            phases: f.phases,
            peak_memory_bytes: f.peak_memory_bytes,
            ranks: f.ranks,
            largest_overlap: f.largest_overlap,
            collision,
            bulk,
            measured,
        })
    }
}

impl Summary {
    /// The value of a quantity this summary holds.
    pub fn get(&self, quantity: &str) -> Option<f64> {
        if let Some(c) = &self.collision {
            return match quantity {
                "restitution" => Some(c.restitution),
                "contact_duration" => Some(c.contact_duration),
                "force_duration" => Some(c.force_duration),
                "max_overlap" => Some(c.max_overlap),
                "max_normal_force" => Some(c.max_normal_force),
                "kinetic_energy_ratio" => Some(c.kinetic_energy_after / c.kinetic_energy_before),
                "tangential_speed_after" => Some(c.tangential_speed_after),
                "spin_after" => Some(c.spin_after),
                "angular_momentum_balance" => Some(c.angular_momentum_balance),
                _ => None,
            };
        }
        if let Some(b) = &self.bulk {
            return match quantity {
                "momentum_balance" => b.momentum_balance,
                "energy_drift_per_step" => Some(b.energy_drift_per_step),
                "heap_growth" => b.heap_growth,
                _ => None,
            };
        }
        self.measured.get(quantity).copied()
    }

    /// The quantities codes are compared on: a collision's measures, and every named one.
    pub fn comparable(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        if let Some(c) = &self.collision {
            for (q, v) in [
                ("restitution", c.restitution),
                ("contact_duration", c.contact_duration),
                ("force_duration", c.force_duration),
                ("max_overlap", c.max_overlap),
                ("max_normal_force", c.max_normal_force),
                (
                    "kinetic_energy_ratio",
                    c.kinetic_energy_after / c.kinetic_energy_before,
                ),
                ("tangential_speed_after", c.tangential_speed_after),
                ("spin_after", c.spin_after),
            ] {
                out.push((q.to_string(), v));
            }
        }
        for (q, v) in &self.measured {
            out.push((q.clone(), *v));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A collision summary with NaN fields, and a biaxial one with named measures, read back as
    /// written.
    #[test]
    fn summaries_round_trip_through_json() {
        let collision = CollisionSummary {
            restitution: 0.5,
            contact_duration: 1e-5,
            force_duration: 9e-6,
            max_overlap: 1e-6,
            max_normal_force: 1e-3,
            kinetic_energy_before: 1.0,
            kinetic_energy_after: 0.25,
            contact_start: 0.0,
            approach_speed: 1.0,
            separation_speed: 0.5,
            stuck: false,
            tangential_speed_after: f64::NAN,
            spin_after: f64::NAN,
            angular_momentum_balance: f64::NAN,
        };
        let mut s = Summary {
            case: "c".into(),
            code: "engine".into(),
            kind: CaseKind::Collision,
            model: "linear".into(),
            limit_force: false,
            restitution_target: None,
            dt: 1e-7,
            steps: 10,
            particles: 2,
            wall_seconds: 1.0,
            cpu_seconds: 1.0,
            particle_steps_per_second: 20.0,
            particle_steps_per_cpu_second: 20.0,
            threads: 1,
            neighbor_rebuilds: 1,
            contact_steps: 5,
            phases: None,
            peak_memory_bytes: Some(12_345),
            ranks: Some(2),
            largest_overlap: None,
            collision: Some(collision),
            bulk: None,
            measured: BTreeMap::new(),
        };
        let back: Summary = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        let c = back.collision.as_ref().unwrap();
        assert_eq!(c.restitution, 0.5);
        assert!(c.spin_after.is_nan());
        assert!(back.measured.is_empty(), "{:?}", back.measured);
        s.collision = None;
        s.kind = CaseKind::Loop;
        s.measured.insert("max_overlap".into(), 1e-6);
        s.measured.insert("loop_force_error".into(), f64::NAN);
        let back: Summary = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert!(back.collision.is_none() && back.bulk.is_none());
        assert_eq!(
            back.ranks,
            Some(2),
            "the ranks are read back, not taken as a measurement"
        );
        assert_eq!(back.measured.len(), 2, "{:?}", back.measured);
        assert_eq!(back.measured.get("max_overlap"), Some(&1e-6));
        assert!(back.measured["loop_force_error"].is_nan());
    }
}
