//! A running simulation and its time step.

use super::forces::ChunkSums;
use super::meshes::MeshChunk;
use super::pairs::{PairHistories, Scratch};
use super::walls::WallHistories;
use super::{RunError, RunStats, Scene};
use crate::contact::Law;
use crate::integrate::Integrator;
use crate::neighbor::NeighborList;
use crate::observe::{Observer, PairContacts, ParticleSums, StepView, WallContacts};
use crate::stability::Instability;
use crate::state::ParticleState;
use crate::wall::{MeshGrid, Wall, WallControl, WallDrive};
use crate::Vec3;
use std::time::Instant;

/// Energy checks run every this many steps.
const ENERGY_CHECK_EVERY: u64 = 64;

/// A running simulation, monomorphised for its law.
///
/// [`Simulation::run`] runs a scene from start to end; [`start`](Self::start),
/// [`step`](Self::step) and [`reorder`](Self::reorder) drive it by hand.
pub struct Simulation<'a, L: Law> {
    pub(super) scene: &'a Scene,
    pub(super) law: L,
    pub(super) state: ParticleState,
    /// The walls at their current positions and velocities.
    pub(super) walls: Vec<Wall>,
    pub(super) controls: Vec<WallControl>,
    pub(super) drive: WallDrive,
    /// The next entry of the scene's wall stages to start.
    pub(super) next_stage: usize,
    /// The force the particles exert on each wall at the last evaluation [N].
    pub(super) wall_forces: Vec<Vec3>,
    /// The work the walls have done on the particles, ∫ F·v_w dt [J].
    pub(super) wall_work: f64,
    /// Per-chunk sums of the particle pass, and the wall forces it found, merged in id order.
    pub(super) chunks: Vec<ChunkSums>,
    pub(super) wall_log: Vec<(u32, u32, Vec3)>,
    /// One block's partial wall forces (scratch).
    pub(super) wall_partial: Vec<Vec3>,
    pub(super) neighbors: NeighborList,
    /// The interacting pairs by blocks of slots, their histories entry for entry, and each
    /// slot's index into its block's results (see `pairs`).
    pub(super) pair_contacts: Vec<PairContacts>,
    pub(super) pair_histories: Vec<PairHistories<L::History>>,
    pub(super) pair_local: Vec<u16>,
    pub(super) pair_scratch: Scratch<L::History>,
    /// m* and R* of each candidate pair, from the last rebuild [kg, m].
    pub(super) pair_reduced: Vec<[f64; 2]>,
    /// The sphere–wall contacts by chunks of the particle pass, and their histories, entry
    /// for entry (see `walls`).
    pub(super) wall_contacts: Vec<WallContacts>,
    pub(super) wall_histories: Vec<WallHistories<L::History>>,
    /// Each particle's candidate walls, one bit per wall: those within r + range + skin of it
    /// (or in contact) when they were found, at the list rebuild `wall_candidates_at`, with the
    /// walls where `wall_snapshot` has them. See `forces::Simulation::wall_candidates`.
    pub(super) wall_candidates: Vec<u32>,
    pub(super) wall_candidates_at: Option<u64>,
    pub(super) wall_snapshot: Vec<(Vec3, Vec3, crate::wall::WallShape)>,
    /// Each mesh's triangles binned for the search, its contacts per chunk of the particle
    /// pass, and the force and torque (about its origin) the particles exert on it [N, N·m].
    pub(super) mesh_grids: Vec<MeshGrid>,
    pub(super) mesh_chunks: Vec<MeshChunk<L::History>>,
    pub(super) mesh_forces: Vec<Vec3>,
    pub(super) mesh_torques: Vec<Vec3>,
    pub(super) mesh_log: Vec<(u32, u32, Vec3, Vec3)>,
    pub(super) mesh_partial: Vec<(Vec3, Vec3)>,
    /// The current index of the particle with each id.
    pub(super) index_of: Vec<u32>,
    /// In a periodic box, the box lengths each particle has crossed along each axis (empty
    /// otherwise): its unwrapped position is x + image·L.
    pub(super) image: Vec<[i32; 3]>,
    pub(super) step: u64,
    pub(super) energy0: f64,
    pub(super) energy_budget: f64,
    pub(super) stats: RunStats,
    pub(super) integrator: Box<dyn Integrator>,
    /// Per-step reductions, computed inside the force and integration passes.
    pub(super) momentum: Vec3,
    pub(super) wall_force: Vec3,
    pub(super) contacts: usize,
    /// The largest δ / min(r) of any contact at the last force evaluation.
    pub(super) max_overlap_fraction: f64,
    pub(super) started: bool,
    /// `Some(largest squared displacement since the list's reference)` when the last force pass
    /// also did this step's first half kick and drift (see [`Observer::reads_state`]).
    pub(super) drifted: Option<f64>,
    /// The particle sums the last force pass added up, where it was asked to.
    pub(super) sums: Option<ParticleSums>,
    /// Whether the simulation continues a checkpoint: its first state was seen before.
    pub(super) resumed: bool,
}

impl<'a, L: Law> Simulation<'a, L> {
    /// Prepares a simulation at t = 0; [`start`](Self::start) evaluates the first forces.
    pub fn new(scene: &'a Scene, law: L) -> Result<Self, RunError> {
        scene.check()?;
        let state = scene.particles.clone();
        let r_max = state.radius.iter().copied().fold(0.0, f64::max);
        let skin = scene.skin.unwrap_or(0.4 * r_max);
        let n = state.len();
        let walls = scene.walls.clone();
        let mut controls = scene.wall_controls.clone();
        controls.resize(walls.len(), WallControl::Fixed);
        let drive = WallDrive::staged(&walls, &controls, &scene.wall_stages);
        let range = law.range();
        if let Some(b) = &scene.periodic {
            b.check_reach(2.0 * r_max + range + skin)
                .map_err(RunError::InvalidScene)?;
        }
        Ok(Simulation {
            scene,
            law,
            state,
            wall_forces: vec![Vec3::zeros(); walls.len()],
            walls,
            controls,
            drive,
            next_stage: 0,
            wall_work: 0.0,
            chunks: Vec::new(),
            wall_log: Vec::new(),
            wall_partial: vec![Vec3::zeros(); scene.walls.len()],
            neighbors: NeighborList::with_range(skin, range),
            pair_contacts: Vec::new(),
            pair_histories: Vec::new(),
            pair_local: Vec::new(),
            pair_scratch: Scratch::new(),
            pair_reduced: Vec::new(),
            wall_contacts: Vec::new(),
            wall_histories: Vec::new(),
            wall_candidates: Vec::new(),
            wall_candidates_at: None,
            wall_snapshot: Vec::new(),
            mesh_grids: scene
                .meshes
                .iter()
                .map(|m| MeshGrid::new(m, r_max + range.max(0.0)))
                .collect(),
            mesh_chunks: Vec::new(),
            mesh_forces: vec![Vec3::zeros(); scene.meshes.len()],
            mesh_torques: vec![Vec3::zeros(); scene.meshes.len()],
            mesh_log: Vec::new(),
            mesh_partial: Vec::new(),
            index_of: (0..n as u32).collect(),
            image: if scene.periodic.is_some() {
                vec![[0; 3]; n]
            } else {
                Vec::new()
            },
            step: 0,
            energy0: 0.0,
            energy_budget: 0.0,
            stats: RunStats::default(),
            integrator: scene.integrator.make(),
            momentum: Vec3::zeros(),
            wall_force: Vec3::zeros(),
            contacts: 0,
            max_overlap_fraction: 0.0,
            started: false,
            drifted: None,
            sums: None,
            resumed: false,
        })
    }

    /// Builds the neighbour list and evaluates the forces at t = 0.
    pub fn start(&mut self) -> Result<(), Instability> {
        self.started = true;
        self.rebuild_neighbors();
        self.compute_forces(false, false, false);
        self.momentum = self.state.momentum();
        if self.max_overlap_fraction > self.scene.max_overlap_fraction {
            return Err(self.excessive_overlap());
        }
        self.init_energy_budget();
        Ok(())
    }

    /// Advances the simulation by one time step.
    pub fn step(&mut self) -> Result<(), Instability> {
        self.advance(false, false)
    }

    /// One time step; with `drift_next`, the next step's first half kick and drift are done in
    /// this step's force pass where the integrator allows (velocity Verlet), unless this step
    /// ends with an energy check or is the last; with `sums`, the force pass adds up the
    /// particle sums where it kicks.
    fn advance(&mut self, drift_next: bool, sums: bool) -> Result<(), Instability> {
        if !self.started {
            self.start()?;
        }
        self.step += 1;
        let dt = self.scene.dt;
        let t = (self.step - 1) as f64 * dt;
        self.begin_stage();
        self.drive
            .kick_drift(&mut self.walls, &self.controls, &self.wall_forces, t, dt);
        let t0 = Instant::now();
        let moved = match self.drifted.take() {
            Some(moved) => moved,
            None => {
                let reference = self.neighbors.reference();
                self.integrator
                    .before_forces(&mut self.state, dt, reference)
            }
        };
        let t1 = Instant::now();
        self.stats.phases.integrate += (t1 - t0).as_secs_f64();
        if self.neighbors.moved_too_far(moved) {
            self.rebuild_neighbors();
            self.stats.phases.neighbors += t1.elapsed().as_secs_f64();
        }
        let fused = self.integrator.fused_half_kick();
        let drift = drift_next
            && self.integrator.fused_drift()
            && self.step < self.scene.steps
            && !self.step.is_multiple_of(ENERGY_CHECK_EVERY);
        let fused_report = self.compute_forces(fused, drift, sums);
        self.drive.kick(
            &mut self.walls,
            &self.controls,
            &self.wall_forces,
            t + dt,
            dt,
        );
        if !self.scene.meshes.is_empty() {
            self.wall_work += self.mesh_power() * dt;
        }
        if self.drive.is_active() {
            // The walls' power on the particles at mid-step: −F_on_wall·v_w.
            let power: f64 = self
                .walls
                .iter()
                .zip(&self.wall_forces)
                .map(|(w, f)| -f.dot(&w.velocity))
                .sum();
            self.wall_work += power * dt;
        }
        let kick = if fused {
            fused_report
        } else {
            let t = Instant::now();
            let kick = self.integrator.after_forces(&mut self.state, dt);
            self.stats.phases.integrate += t.elapsed().as_secs_f64();
            kick
        };
        self.momentum = kick.momentum;
        if !kick.finite {
            return Err(self.non_finite());
        }
        if self.max_overlap_fraction > self.scene.max_overlap_fraction
            || self.max_overlap_fraction.is_nan()
        {
            return Err(self.excessive_overlap());
        }
        if self.step.is_multiple_of(ENERGY_CHECK_EVERY) {
            self.check_energy()?;
        }
        Ok(())
    }

    /// Switches the walls to the next stage's controls when it starts at this step.
    fn begin_stage(&mut self) {
        let Some(stage) = self.scene.wall_stages.get(self.next_stage) else {
            return;
        };
        if stage.start_step + 1 != self.step {
            return;
        }
        self.next_stage += 1;
        self.controls.clone_from(&stage.controls);
        self.controls.resize(self.walls.len(), WallControl::Fixed);
        let t = stage.start_step as f64 * self.scene.dt;
        self.drive.begin_stage(&mut self.walls, &self.controls, t);
    }

    /// Runs the remaining steps of the scene, calling the observer after the start and after
    /// every step.
    ///
    /// Before each step it asks the observer whether it will read the particles' positions and
    /// velocities after it ([`Observer::reads_state`]); where not, the step's force pass also
    /// does the next step's first half kick and drift (the trajectory is the same, bit for bit).
    /// A checkpoint, a stop and the end of the run always see a whole step; after an
    /// instability the state may stand one drift past the step named.
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<RunStats, Instability> {
        // The loop runs on a worker of the thread pool, so that every parallel pass starts from a
        // worker: started from outside the pool, each pass would hand its work over and wait for
        // it through the kernel (a futex wake and wait per pass, 15 % of a bench step measured).
        rayon::scope(|_| self.run_here(observer))
    }

    fn run_here(&mut self, observer: &mut dyn Observer) -> Result<RunStats, Instability> {
        let start = Instant::now();
        if !self.started {
            self.start()?;
        }
        // A resumed run's observer saw the checkpoint's state before the stop.
        if !std::mem::take(&mut self.resumed) {
            self.observe(observer);
        }
        // A stop after a step that drifted ahead finishes the next step first.
        let mut stop = false;
        while self.step < self.scene.steps {
            stop = stop || observer.stop();
            if stop && self.drifted.is_none() {
                if observer.checkpoint_due(self.step, true) {
                    observer.checkpoint(self.checkpoint());
                }
                break;
            }
            let next = self.step + 1;
            let drift_next =
                !stop && !observer.reads_state(next) && !observer.checkpoint_due(next, false);
            self.advance(drift_next, observer.reads_sums(next))?;
            let t = Instant::now();
            self.observe(observer);
            if self.step < self.scene.steps && observer.checkpoint_due(self.step, false) {
                observer.checkpoint(self.checkpoint());
            }
            self.stats.phases.observe += t.elapsed().as_secs_f64();
        }
        self.stats.steps = self.step;
        // A resumed run's counters hold the time before its checkpoint.
        self.stats.wall_seconds += start.elapsed().as_secs_f64();
        self.stats.neighbor_rebuilds = self.neighbors.rebuilds;
        Ok(self.stats.clone())
    }

    /// Shows the observer the state after the last step.
    pub fn observe(&self, observer: &mut dyn Observer) {
        let stiffness = |k: usize| {
            self.pair_history_at(k)
                .and_then(|h| L::contact_stiffness(h))
        };
        observer.observe(&self.view(&|| self.elastic_energy(), &stiffness));
    }

    /// The particles, in their current order (see [`ParticleState::id`]).
    pub fn state(&self) -> &ParticleState {
        &self.state
    }

    /// The walls at their current positions.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Steps done so far.
    pub fn steps_done(&self) -> u64 {
        self.step
    }

    fn view<'s>(
        &'s self,
        elastic: &'s dyn Fn() -> f64,
        stiffness: &'s dyn Fn(usize) -> Option<[f64; 3]>,
    ) -> StepView<'s> {
        StepView {
            step: self.step,
            total_steps: self.scene.steps,
            time: self.step as f64 * self.scene.dt,
            dt: self.scene.dt,
            gravity: self.scene.gravity,
            state: &self.state,
            walls: &self.walls,
            wall_forces: &self.wall_forces,
            meshes: &self.scene.meshes,
            mesh_forces: &self.mesh_forces,
            mesh_torques: &self.mesh_torques,
            pairs: &self.neighbors.pairs,
            pair_contacts: &self.pair_contacts,
            wall_contacts: &self.wall_contacts,
            index_of: &self.index_of,
            periodic: self.scene.periodic.as_ref(),
            image: &self.image,
            momentum: self.momentum,
            sums: self.sums,
            wall_force: self.wall_force,
            contacts: self.contacts,
            elastic_energy: elastic,
            contact_stiffness: stiffness,
        }
    }
}
