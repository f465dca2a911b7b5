//! What an observer sees after each step, and the quantities it can measure.
//!
//! The engine calls [`Observer::observe`] once after the initial force evaluation (step 0) and
//! once after every step. The view borrows the engine's arrays; nothing is copied.
//!
//! Arrays are indexed by the particles' current order; `state.id` gives each particle's stable
//! id. The order is the scene's own unless the simulation was reordered
//! (`Simulation::reorder` in the simulation module).

pub mod energy;
pub mod stress;
mod sums;

pub use sums::{ParticleSums, SUM_CHUNK};

use crate::boundary::PeriodicBox;
use crate::state::ParticleState;
use crate::wall::Wall;
use crate::Vec3;

/// The outcome of a candidate pair (or a particle–wall pair) at the last force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairResult {
    /// Force on the pair's first body [N]; the second body gets its negative.
    pub force_on_a: Vec3,
    /// Torques on the first and the second body [N·m].
    pub torque_on_a: Vec3,
    pub torque_on_b: Vec3,
    /// f_n [N], positive when repulsive.
    pub normal_force: f64,
    /// δ [m]; zero when the pair does not interact.
    pub overlap: f64,
}

impl PairResult {
    /// The same result seen with the two bodies swapped.
    pub fn swapped(self) -> Self {
        PairResult {
            force_on_a: -self.force_on_a,
            torque_on_a: self.torque_on_b,
            torque_on_b: self.torque_on_a,
            ..self
        }
    }
}

/// A sphere's contact with a wall at the last force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallContact {
    /// The particle's current index.
    pub particle: u32,
    /// The wall's index in the scene.
    pub wall: u32,
    pub result: PairResult,
}

/// The wall contacts of one chunk of particles (`PARTICLE_CHUNK` consecutive indices), in
/// index then wall order. Only the contacts are kept, so a particle far from every wall costs
/// nothing; while a force evaluation runs, the last one's contacts are kept beside them.
#[derive(Clone, Debug, Default)]
pub struct WallContacts {
    pub(crate) new: Vec<WallContact>,
    pub(crate) old: Vec<WallContact>,
}

impl WallContacts {
    /// The chunk's contacts at the last force evaluation.
    pub fn current(&self) -> &[WallContact] {
        &self.new
    }
}

/// The interacting pairs of one block of candidate slots (`PAIR_BLOCK` consecutive slots of
/// the neighbour list) at the last force evaluation, in slot order. Only the interacting pairs
/// are kept: a candidate pair apart costs no result.
#[derive(Clone, Debug)]
pub struct PairContacts {
    /// The block's first slot.
    pub(crate) base: usize,
    /// Each contact's slot, less `base`.
    pub(crate) slot: Vec<u16>,
    /// `results[0]` is zero, what a slot apart reads; contact k's result is `results[k + 1]`.
    pub(crate) results: Vec<PairResult>,
}

impl PairContacts {
    /// The empty block that starts at slot `base`.
    pub(crate) fn new(base: usize) -> Self {
        PairContacts {
            base,
            slot: Vec::new(),
            results: vec![PairResult::default()],
        }
    }

    /// Each interacting pair's slot (an index into [`StepView::pairs`]) and result, in slot
    /// order.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &PairResult)> + '_ {
        let base = self.base;
        self.slot
            .iter()
            .zip(&self.results[1..])
            .map(move |(s, r)| (base + *s as usize, r))
    }

    /// The number of interacting pairs.
    pub fn len(&self) -> usize {
        self.slot.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slot.is_empty()
    }
}

/// The second body of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    Particle(usize),
    Wall(usize),
}

/// One active contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRecord {
    /// The first body, always a particle.
    pub a: usize,
    pub b: Body,
    pub overlap: f64,
    pub normal_force: f64,
    /// The force on `a` [N].
    pub force_on_a: Vec3,
}

/// A read-only view of the simulation after a step.
pub struct StepView<'a> {
    pub step: u64,
    pub total_steps: u64,
    pub time: f64,
    pub dt: f64,
    pub gravity: Vec3,
    pub state: &'a ParticleState,
    /// The walls at their current positions and velocities.
    pub walls: &'a [Wall],
    /// The force the particles exert on each wall [N].
    pub wall_forces: &'a [Vec3],
    /// The mesh walls (at t = 0; each is displaced by its velocity × t), and the force and the
    /// torque about its moving origin that the particles exert on each [N, N·m].
    pub meshes: &'a [crate::wall::TriangleMesh],
    pub mesh_forces: &'a [Vec3],
    pub mesh_torques: &'a [Vec3],
    pub pairs: &'a [[u32; 2]],
    /// The candidate pairs that interact (touch, or are within the law's range), by blocks of
    /// slots; see [`StepView::interacting_pairs`].
    pub pair_contacts: &'a [PairContacts],
    /// The sphere–wall contacts, by chunks of particles, in index then wall order.
    pub wall_contacts: &'a [WallContacts],
    /// The current index of the particle with each id (the scene's index).
    pub index_of: &'a [u32],
    /// The periodic box, if the scene has one.
    pub periodic: Option<&'a PeriodicBox>,
    /// In a periodic box, the box lengths each particle (current index) has crossed (see
    /// [`StepView::unwrapped`]); empty otherwise.
    pub image: &'a [[i32; 3]],
    /// Σ m·v after the step [kg·m/s].
    pub momentum: Vec3,
    /// The particle sums after the step, where the force pass added them up (it does where the
    /// observer asked, [`Observer::reads_sums`], and the integrator kicks inside the pass); read
    /// them through [`StepView::particle_sums`].
    pub sums: Option<ParticleSums>,
    /// The total force of the walls on the particles at the last evaluation [N].
    pub wall_force: Vec3,
    /// Active contacts, sphere–sphere and sphere–wall.
    pub contacts: usize,
    /// Computes, on demand, the elastic energy of every active contact's normal spring [J].
    pub elastic_energy: &'a dyn Fn() -> f64,
    /// The current (k1, k̂2, kc) [N/m] of candidate pair k (an index into `pairs`) where the
    /// law changes them in time (sintering); `None` otherwise.
    pub contact_stiffness: &'a dyn Fn(usize) -> Option<[f64; 3]>,
}

impl StepView<'_> {
    /// The current index of the scene's particle k.
    #[inline]
    pub fn index(&self, k: usize) -> usize {
        self.index_of[k] as usize
    }

    /// The branch vector from particle a to particle b (current indices): x_b − x_a, through
    /// the nearest image in a periodic box.
    #[inline]
    pub fn separation(&self, a: usize, b: usize) -> Vec3 {
        let x = &self.state.position;
        match self.periodic {
            Some(p) => p.separation(&x[a], &x[b]),
            None => x[b] - x[a],
        }
    }

    /// Particle i's position (current index) as if no periodic face had brought it back: it
    /// moves continuously, so displacements and potential energies can be taken from it.
    #[inline]
    pub fn unwrapped(&self, i: usize) -> Vec3 {
        match (self.periodic, self.image.get(i)) {
            (Some(p), Some(image)) => p.unwrapped(&self.state.position[i], image),
            _ => self.state.position[i],
        }
    }

    /// Σ ½ m |v|², Σ ½ I |ω|² and Σ m x after the step: the force pass's, else summed over the
    /// state now, the same bits either way ([`ParticleSums`]). Summed over the state, they are
    /// a read of it in the sense of [`Observer::reads_state`].
    pub fn particle_sums(&self) -> ParticleSums {
        self.sums.unwrap_or_else(|| ParticleSums::of(self.state))
    }

    /// Every candidate pair that interacts now: its slot (an index into [`StepView::pairs`])
    /// and its result, in slot order.
    pub fn interacting_pairs(&self) -> impl Iterator<Item = (usize, &PairResult)> + '_ {
        self.pair_contacts.iter().flat_map(PairContacts::iter)
    }

    /// Every contact that interacts now (touches, or is within the law's range):
    /// sphere–sphere first, then sphere–wall.
    pub fn contacts(&self) -> impl Iterator<Item = ContactRecord> + '_ {
        let pairs = self.interacting_pairs().map(|(k, r)| {
            let [a, b] = self.pairs[k];
            ContactRecord {
                a: a as usize,
                b: Body::Particle(b as usize),
                overlap: r.overlap,
                normal_force: r.normal_force,
                force_on_a: r.force_on_a,
            }
        });
        let walls = self
            .wall_contacts
            .iter()
            .flat_map(WallContacts::current)
            .map(|c| ContactRecord {
                a: c.particle as usize,
                b: Body::Wall(c.wall as usize),
                overlap: c.result.overlap,
                normal_force: c.result.normal_force,
                force_on_a: c.result.force_on_a,
            });
        pairs.chain(walls)
    }
}

/// Receives a view after every step. Observers are `Send`: the time loop runs on a worker of
/// the thread pool.
pub trait Observer: Send {
    fn observe(&mut self, view: &StepView<'_>);
    /// Asked after every observation: `true` ends the run there, with the steps done so far
    /// (the run's step count then falls short of the scene's). After a step whose state this
    /// observer said it would not read ([`reads_state`](Self::reads_state)), the run first
    /// finishes the next step, already begun, and ends after that one. An interrupted caller
    /// says so here; the engine itself never stops early.
    fn stop(&self) -> bool {
        false
    }
    /// Asked after each observation (`stopping`: the run is about to end on [`stop`]): `true`
    /// hands [`checkpoint`](Self::checkpoint) the state after this step.
    ///
    /// [`stop`]: Self::stop
    fn checkpoint_due(&self, _step: u64, _stopping: bool) -> bool {
        false
    }
    /// Receives the state after a step that [`checkpoint_due`](Self::checkpoint_due) asked for.
    fn checkpoint(&mut self, _checkpoint: crate::checkpoint::Checkpoint) {}
    /// Asked before each step: whether the observation after `step` reads the particles'
    /// positions, velocities or angular velocities ([`StepView::state`]'s `position`,
    /// `velocity` and `angular_velocity`), directly or through a method of the view. `false`
    /// lets `Simulation::run` do the next step's first half kick and drift inside this step's
    /// force pass (one pass over the particles fewer): the view
    /// after `step` then shows those three arrays one drift ahead. Everything else the view holds
    /// (forces, torques, the sums, the contacts, the walls, the masses and radii) is the step's
    /// own. The view after the scene's last step is always whole. The default, `true`, never
    /// lets it.
    fn reads_state(&self, _step: u64) -> bool {
        true
    }
    /// Asked before each step: whether the observation after `step` reads
    /// [`StepView::particle_sums`]. `true` has the force pass add them up after its second half
    /// kick, where it kicks (velocity Verlet), so that an observer that reads nothing else of
    /// the particles can answer `false` to [`reads_state`](Self::reads_state) at that step.
    /// The default is `false`.
    fn reads_sums(&self, _step: u64) -> bool {
        false
    }
}

/// An observer that does nothing.
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _: &StepView<'_>) {}
}
