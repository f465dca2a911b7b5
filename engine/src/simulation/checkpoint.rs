//! Checkpoints: the whole state of a running simulation, so that a run continued from one is
//! bitwise identical to a run that never stopped.
//!
//! Everything a later step reads is kept: the particles in their current order (with the last
//! forces), the walls and their controllers (stage, servo displacement and speed, the wall
//! forces the next kick uses), the Verlet list as built (its pairs and the positions it was
//! built at, so that the next rebuild comes at the same step), every contact's history and last
//! result, the periodic images, the integrator's own state (Gear's higher derivatives), the
//! energy bound and the run's counters. What a step recomputes before reading (the per-chunk
//! sums, the m*, R* of each pair) is rebuilt, not kept.
//!
//! The state is encoded with postcard (serde's compact binary form: a struct is its fields in
//! order, each f64 its 8 bytes, exactly) into [`Checkpoint::state`]; the engine does no I/O,
//! the caller stores the bytes. A checkpoint resumes only the law type and Δt that wrote it.

pub use crate::checkpoint::Checkpoint;

use super::meshes::MeshContact;
use super::pairs::PairEntry;
use super::step::Simulation;
use super::{RunError, RunStats, Scene};
use crate::contact::{Law, LawVisitor};
use crate::integrate::gear::GearState;
use crate::observe::{Observer, WallContact};
use crate::state::ParticleState;
use crate::wall::{Wall, WallControl, WallDrive};
use crate::Vec3;
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// What a checkpoint holds, for a law with history `H`.
#[derive(Serialize, Deserialize)]
#[serde(bound = "H: Serialize + DeserializeOwned")]
struct Saved<H> {
    state: ParticleState,
    walls: Vec<Wall>,
    controls: Vec<WallControl>,
    drive: WallDrive,
    next_stage: usize,
    wall_forces: Vec<Vec3>,
    wall_work: f64,
    pairs: Vec<[u32; 2]>,
    reference: Vec<Vec3>,
    rebuilds: u64,
    pair_contacts: Vec<PairEntry<H>>,
    wall_contacts: Vec<(WallContact, H)>,
    mesh_contacts: Vec<MeshContact<H>>,
    mesh_forces: Vec<Vec3>,
    mesh_torques: Vec<Vec3>,
    index_of: Vec<u32>,
    image: Vec<[i32; 3]>,
    energy0: f64,
    energy_budget: f64,
    stats: RunStats,
    integrator: Option<GearState>,
    momentum: Vec3,
    wall_force: Vec3,
    contacts: usize,
    max_overlap_fraction: f64,
}

impl<'a, L: Law> Simulation<'a, L> {
    /// The state after the last step. Before [`start`](Self::start) there is nothing to keep
    /// beyond the scene: the checkpoint then restarts the run from t = 0.
    pub fn checkpoint(&self) -> Checkpoint {
        debug_assert!(
            self.drifted.is_none(),
            "a checkpoint of a step drifted ahead"
        );
        let saved = Saved {
            state: self.state.clone(),
            walls: self.walls.clone(),
            controls: self.controls.clone(),
            drive: self.drive.clone(),
            next_stage: self.next_stage,
            wall_forces: self.wall_forces.clone(),
            wall_work: self.wall_work,
            pairs: self.neighbors.pairs.clone(),
            reference: self.neighbors.reference().to_vec(),
            rebuilds: self.neighbors.rebuilds,
            pair_contacts: self.pair_contact_list(),
            wall_contacts: self.wall_contact_list(),
            mesh_contacts: self.mesh_contacts(),
            mesh_forces: self.mesh_forces.clone(),
            mesh_torques: self.mesh_torques.clone(),
            index_of: self.index_of.clone(),
            image: self.image.clone(),
            energy0: self.energy0,
            energy_budget: self.energy_budget,
            stats: self.stats.clone(),
            integrator: self.integrator.saved(),
            momentum: self.momentum,
            wall_force: self.wall_force,
            contacts: self.contacts,
            max_overlap_fraction: self.max_overlap_fraction,
        };
        let state = postcard::to_stdvec(&saved).expect("encoding into memory cannot fail");
        Checkpoint {
            step: if self.started { self.step } else { 0 },
            particles: self.state.len(),
            law: std::any::type_name::<L>().to_string(),
            dt: self.scene.dt,
            state,
        }
    }

    /// The simulation of `scene` at the checkpoint, as it was when the checkpoint was taken.
    /// Refuses a checkpoint of another law, Δt or particle count, or one that does not decode
    /// into a consistent state.
    pub fn resume(scene: &'a Scene, law: L, checkpoint: &Checkpoint) -> Result<Self, RunError> {
        let mut sim = Simulation::new(scene, law)?;
        let refuse = |what: String| Err(RunError::InvalidScene(format!("checkpoint: {what}")));
        if checkpoint.law != std::any::type_name::<L>() {
            return refuse(format!(
                "written under the law {}, not this scene's {}",
                checkpoint.law,
                std::any::type_name::<L>()
            ));
        }
        if checkpoint.dt.to_bits() != scene.dt.to_bits() {
            return refuse(format!(
                "dt = {:e} s, the scene's is {:e} s",
                checkpoint.dt, scene.dt
            ));
        }
        if checkpoint.particles != sim.state.len() {
            return refuse(format!(
                "{} particles, the scene has {}",
                checkpoint.particles,
                sim.state.len()
            ));
        }
        if checkpoint.step > scene.steps {
            return refuse(format!(
                "after step {}, past the scene's {} steps",
                checkpoint.step, scene.steps
            ));
        }
        if checkpoint.step == 0 {
            return Ok(sim);
        }
        let s: Saved<L::History> = postcard::from_bytes(&checkpoint.state)
            .map_err(|e| RunError::InvalidScene(format!("checkpoint: cannot decode: {e}")))?;
        let n = sim.state.len();
        let pairs = s.pairs.len();
        let consistent = s.state.len() == n
            && s.state.id.len() == n
            && s.walls.len() == sim.walls.len()
            && s.controls.len() == sim.walls.len()
            && s.wall_forces.len() == sim.walls.len()
            && s.reference.len() == n
            && s.pairs.iter().all(|p| p[0] < p[1] && (p[1] as usize) < n)
            && s.state.id.iter().all(|&id| (id as usize) < n)
            && s.index_of.len() == n
            && s.index_of.iter().all(|&k| (k as usize) < n)
            && Self::pair_contacts_fit(&s.pair_contacts, pairs)
            && Self::wall_contacts_fit(&s.wall_contacts, n, sim.walls.len())
            && s.mesh_forces.len() == scene.meshes.len()
            && s.mesh_torques.len() == scene.meshes.len()
            && s.mesh_contacts
                .iter()
                .all(|c| (c.index as usize) < n && (c.mesh as usize) < scene.meshes.len())
            && (s.image.is_empty() == scene.periodic.is_none())
            && (s.image.is_empty() || s.image.len() == n)
            && s.next_stage <= scene.wall_stages.len()
            && s.integrator.is_some() == sim.integrator.saved().is_some();
        if !consistent {
            return refuse(
                "its arrays do not fit the scene (another case, or a damaged file)".into(),
            );
        }
        sim.state = s.state;
        sim.walls = s.walls;
        sim.controls = s.controls;
        sim.drive = s.drive;
        sim.next_stage = s.next_stage;
        sim.wall_forces = s.wall_forces;
        sim.wall_work = s.wall_work;
        sim.neighbors
            .restore(s.pairs, s.reference, s.rebuilds, &sim.state.id);
        sim.reduce_pairs();
        sim.place_pair_contacts(s.pair_contacts);
        sim.place_wall_contacts(s.wall_contacts);
        sim.place_mesh_contacts(s.mesh_contacts);
        sim.mesh_forces = s.mesh_forces;
        sim.mesh_torques = s.mesh_torques;
        sim.index_of = s.index_of;
        sim.image = s.image;
        sim.step = checkpoint.step;
        sim.energy0 = s.energy0;
        sim.energy_budget = s.energy_budget;
        sim.stats = s.stats;
        if let Some(g) = s.integrator {
            sim.integrator.restore(g);
        }
        sim.momentum = s.momentum;
        sim.wall_force = s.wall_force;
        sim.contacts = s.contacts;
        sim.max_overlap_fraction = s.max_overlap_fraction;
        sim.started = true;
        sim.resumed = true;
        Ok(sim)
    }
}

/// Continues a scene from a checkpoint with its own law, to the scene's end; the observer sees
/// the steps after the checkpoint's (not its state again).
pub fn resume(
    scene: &Scene,
    checkpoint: &Checkpoint,
    observer: &mut dyn Observer,
) -> Result<RunStats, RunError> {
    struct Resumer<'a, 'o> {
        scene: &'a Scene,
        checkpoint: &'a Checkpoint,
        observer: &'o mut dyn Observer,
    }
    impl LawVisitor for Resumer<'_, '_> {
        type Output = Result<RunStats, RunError>;
        fn visit<L: Law + 'static>(self, law: L) -> Self::Output {
            Simulation::resume(self.scene, law, self.checkpoint)?
                .run(self.observer)
                .map_err(RunError::Unstable)
        }
    }
    scene.with_law(Resumer {
        scene,
        checkpoint,
        observer,
    })?
}
