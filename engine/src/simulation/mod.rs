//! The scene description and the time loop.
//!
//! A [`Scene`] is law-agnostic data. [`run`] picks the concrete contact law once, from the
//! scene's [`LawSpec`] ([`crate::contact::select`]), and runs a loop that is monomorphised for
//! that law: no per-contact branch on the choice of model or option. [`run_with`] runs a scene
//! with a law built by the caller (a law the registry does not know, in a test or an example).
//!
//! One step ([`Simulation::step`], velocity Verlet by default): walls and particles move to
//! t + Δt → neighbour-list rebuild when needed, carrying contact history → pair forces in
//! parallel over pairs → per-particle sums of pair, wall and gravity forces in parallel over
//! particles → the integrator's second pass → stability checks. The observer sees the state
//! after every step.
//!
//! - [`step`]: the running simulation and its step.
//! - `forces`: the two force passes.
//! - `history`: neighbour-list rebuilds, contact history carried by particle ids, reordering.
//! - `checks`: the diagnostics of a run that goes unstable, and the energy bound.
//! - [`checkpoint`]: the whole state after a step, and a run continued from it bit for bit.

pub mod checkpoint;
mod checks;
mod forces;
mod history;
mod meshes;
mod pairs;
pub mod step;
mod walls;

pub use checkpoint::{resume, Checkpoint};
pub use step::Simulation;

use crate::boundary::PeriodicBox;
use crate::contact::real::Precision;
use crate::contact::{with_law, Law, LawSpec, LawVisitor};
use crate::dimension::Dimension;
use crate::integrate::IntegratorKind;
use crate::material::Elastic;
use crate::observe::Observer;
use crate::stability::Instability;
use crate::state::ParticleState;
use crate::wall::{TriangleMesh, Wall, WallControl, WallStage};
use crate::Vec3;
use std::fmt;

/// Everything the engine needs to run a scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub particles: ParticleState,
    pub walls: Vec<Wall>,
    /// How each wall moves, index by index; missing entries are fixed walls.
    pub wall_controls: Vec<WallControl>,
    /// Triangle-mesh walls, each fixed or moving at its velocity.
    pub meshes: Vec<TriangleMesh>,
    /// Later changes of the wall controls, in order of their start steps (a staged run).
    pub wall_stages: Vec<WallStage>,
    /// 2D (discs in the x–z plane) or 3D.
    pub dimension: Dimension,
    /// The elastic constants of every contact partner: the materials, then the walls
    /// ([`Elastic::RIGID`] for a rigid wall). `None` where a material has no elastic constants.
    pub elastic: Vec<Option<Elastic>>,
    pub gravity: Vec3,
    /// Δt [s].
    pub dt: f64,
    pub steps: u64,
    pub law: LawSpec,
    /// Verlet-list skin [m]; `None` picks 0.4 × the largest radius.
    pub skin: Option<f64>,
    /// A run stops when an overlap exceeds this fraction of the smaller radius.
    pub max_overlap_fraction: f64,
    /// The time integrator.
    pub integrator: IntegratorKind,
    /// The floating-point type of the contact laws.
    pub precision: Precision,
    /// Whether the particles are sorted in space at each neighbour-list rebuild.
    pub spatial_sort: SpatialSort,
    /// The box that repeats along its periodic axes; `None` for an open scene.
    pub periodic: Option<PeriodicBox>,
}

/// Sorting the particles in space at each neighbour-list rebuild, so that neighbours are near in
/// memory: the pair and particle passes then read near-sequentially. It changes no trajectory
/// (sums follow ids, `Simulation::reorder`), only the order observers see the particles in, and
/// so the round-off of sums an observer takes in that order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpatialSort {
    /// From [`SpatialSort::AUTO_FROM`] particles on.
    #[default]
    Auto,
    Always,
    Never,
}

impl SpatialSort {
    /// The scene size from which `Auto` sorts: below it every array fits a core's cache.
    pub const AUTO_FROM: usize = 4096;

    pub fn applies(self, particles: usize) -> bool {
        match self {
            SpatialSort::Auto => particles >= Self::AUTO_FROM,
            SpatialSort::Always => true,
            SpatialSort::Never => false,
        }
    }
}

impl Scene {
    /// A scene of these particles and nothing else: no walls, no gravity, 3D, no elastic
    /// constants, the default skin, integrator and precision.
    pub fn new(particles: ParticleState, law: LawSpec, dt: f64, steps: u64) -> Self {
        let materials = particles.material.iter().max().map_or(0, |m| m + 1);
        Scene {
            particles,
            walls: Vec::new(),
            wall_controls: Vec::new(),
            meshes: Vec::new(),
            wall_stages: Vec::new(),
            dimension: Dimension::Three,
            elastic: vec![None; materials],
            gravity: Vec3::zeros(),
            dt,
            steps,
            law,
            skin: None,
            max_overlap_fraction: 0.5,
            integrator: IntegratorKind::default(),
            precision: Precision::default(),
            spatial_sort: SpatialSort::default(),
            periodic: None,
        }
    }

    /// The number of particle materials: the partners of the E* table before the walls' and
    /// the meshes'.
    pub fn materials(&self) -> usize {
        self.elastic.len() - self.walls.len() - self.meshes.len()
    }

    /// The diagonal of the box around the particles and the wall points [m]; 0 without
    /// particles.
    pub fn extent(&self) -> f64 {
        if self.particles.is_empty() {
            return 0.0;
        }
        let points = self
            .particles
            .position
            .iter()
            .chain(self.walls.iter().map(|w| &w.point));
        let (lo, hi) = points.fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), x| (lo.inf(x), hi.sup(x)),
        );
        (hi - lo).norm()
    }

    /// Calls `f` with the scene's concrete law (see [`crate::contact::with_law`]).
    pub fn with_law<R>(&self, f: impl LawVisitor<Output = R>) -> Result<R, RunError> {
        with_law(&self.law, self.precision, &self.elastic, f).map_err(RunError::InvalidScene)
    }

    /// What the engine cannot run, whatever the law.
    fn check(&self) -> Result<(), RunError> {
        if self.wall_controls.len() > self.walls.len() {
            return Err(RunError::InvalidScene(format!(
                "{} wall controls for {} walls",
                self.wall_controls.len(),
                self.walls.len()
            )));
        }
        for (k, stage) in self.wall_stages.iter().enumerate() {
            if stage.controls.len() > self.walls.len() {
                return Err(RunError::InvalidScene(format!(
                    "wall stage {k}: {} wall controls for {} walls",
                    stage.controls.len(),
                    self.walls.len()
                )));
            }
            let after = k.checked_sub(1).map(|j| self.wall_stages[j].start_step);
            if after.is_some_and(|a| stage.start_step <= a) {
                return Err(RunError::InvalidScene(format!(
                    "wall stage {k}: starts at step {}, not after the stage before it",
                    stage.start_step
                )));
            }
        }
        if let Some(b) = &self.periodic {
            if self.dimension == Dimension::Two && b.periodic[1] {
                return Err(RunError::InvalidScene(
                    "periodic box along y in 2D: discs move in the x–z plane; make x or z \
                     periodic"
                        .into(),
                ));
            }
        }
        let n = self.particles.len();
        if !self.particles.temperature.is_empty() && self.particles.temperature.len() != n {
            return Err(RunError::InvalidScene(format!(
                "{} temperatures for {n} particles",
                self.particles.temperature.len()
            )));
        }
        Ok(())
    }
}

/// Counters of a finished run.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunStats {
    pub steps: u64,
    pub wall_seconds: f64,
    pub neighbor_rebuilds: u64,
    /// The most sphere–sphere contacts at any step.
    pub max_contacts: usize,
    /// Σ over steps of the number of active contacts (sphere–sphere and sphere–wall).
    pub contact_steps: u64,
    /// The largest overlap at any step, as a fraction of the smaller radius of its pair (of
    /// the sphere's at a wall); NaN once an overlap was not finite.
    #[serde(default)]
    pub max_overlap_fraction: f64,
    /// Where the wall time went.
    pub phases: PhaseTimes,
}

/// Wall seconds of a run by phase of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PhaseTimes {
    /// The integrator's passes: the first where it is not fused into the last step's particle
    /// pass, the second where it is not fused into this step's.
    pub integrate: f64,
    /// Neighbour-list rebuilds, with the history carried across them.
    pub neighbors: f64,
    /// The pair pass: contact detection and the pair laws.
    pub pairs: f64,
    /// The particle pass: sums of pair results, wall contacts, gravity (and the fused kick, and
    /// the next step's fused kick and drift).
    pub particles: f64,
    /// The wall forces summed in id order.
    pub walls: f64,
    /// The observer.
    pub observe: f64,
}

/// Why a run could not finish.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// The scene cannot be run as given.
    InvalidScene(String),
    /// The run went unstable.
    Unstable(Instability),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::InvalidScene(m) => write!(f, "{m}"),
            RunError::Unstable(i) => write!(f, "{i}"),
        }
    }
}

impl std::error::Error for RunError {}

/// Runs a scene to the end with its own law, calling the observer after step 0 and after every
/// step.
pub fn run(scene: &Scene, observer: &mut dyn Observer) -> Result<RunStats, RunError> {
    struct Runner<'a, 'o> {
        scene: &'a Scene,
        observer: &'o mut dyn Observer,
    }
    impl LawVisitor for Runner<'_, '_> {
        type Output = Result<RunStats, RunError>;
        fn visit<L: Law + 'static>(self, law: L) -> Self::Output {
            run_with(self.scene, law, self.observer)
        }
    }
    scene.with_law(Runner { scene, observer })?
}

/// Runs a scene with the given law instead of the scene's own.
pub fn run_with<L: Law>(
    scene: &Scene,
    law: L,
    observer: &mut dyn Observer,
) -> Result<RunStats, RunError> {
    Simulation::new(scene, law)?
        .run(observer)
        .map_err(RunError::Unstable)
}

/// A simulation of a scene with its own law, driven step by step through a trait object.
///
/// For a caller that steps, reorders or inspects a run itself without naming the law's type.
/// A [`LawVisitor`] would compile the whole engine again in the caller's crate, once for every
/// law the scene could select; this compiles it once, here. A test crate that did that took
/// 84–130 s to build in release (cargo's timings, 2026-12-24).
///
/// ```
/// use engine::contact::normal::LinearParams;
/// use engine::contact::{LawSpec, NormalModel};
/// use engine::simulation::Scene;
/// use engine::state::{ParticleInit, ParticleState};
/// use engine::Vec3;
/// let mut particles = ParticleState::default();
/// particles.push_sphere(ParticleInit {
///     position: Vec3::zeros(),
///     velocity: Vec3::new(0.1, 0.0, 0.0),
///     angular_velocity: Vec3::zeros(),
///     radius: 1.0e-3,
///     density: 2500.0,
///     material: 0,
/// });
/// let law = LawSpec {
///     normal: NormalModel::Linear(LinearParams {
///         stiffness: 1000.0,
///         damping: Some(0.0),
///         restitution: None,
///         limit_force: false,
///         restitution_rule: Default::default(),
///     }),
///     tangential: None,
///     rolling: None,
///     torsion: None,
///     friction_load: Default::default(),
/// };
/// let scene = Scene::new(particles, law, 1.0e-5, 10);
/// let mut sim = scene.stepper().unwrap();
/// for _ in 0..scene.steps {
///     sim.step().unwrap();
/// }
/// // A free sphere drifts at its speed: 10 steps of 1e-5 s at 0.1 m/s.
/// assert!((sim.state().position[0].x - 1.0e-5).abs() < 1e-18);
/// ```
pub trait Stepper {
    /// See [`Simulation::start`].
    fn start(&mut self) -> Result<(), Instability>;
    /// See [`Simulation::step`].
    fn step(&mut self) -> Result<(), Instability>;
    /// See [`Simulation::reorder`].
    fn reorder(&mut self, order: &[usize]);
    /// See [`Simulation::state`].
    fn state(&self) -> &ParticleState;
    /// See [`Simulation::walls`].
    fn walls(&self) -> &[Wall];
}

impl<L: Law> Stepper for Simulation<'_, L> {
    fn start(&mut self) -> Result<(), Instability> {
        Simulation::start(self)
    }
    fn step(&mut self) -> Result<(), Instability> {
        Simulation::step(self)
    }
    fn reorder(&mut self, order: &[usize]) {
        Simulation::reorder(self, order)
    }
    fn state(&self) -> &ParticleState {
        Simulation::state(self)
    }
    fn walls(&self) -> &[Wall] {
        Simulation::walls(self)
    }
}

impl Scene {
    /// A simulation of this scene with its own law, as a [`Stepper`].
    pub fn stepper(&self) -> Result<Box<dyn Stepper + '_>, RunError> {
        struct Make<'a>(&'a Scene);
        impl<'a> LawVisitor for Make<'a> {
            type Output = Result<Box<dyn Stepper + 'a>, RunError>;
            fn visit<L: Law + 'static>(self, law: L) -> Self::Output {
                Ok(Box::new(Simulation::new(self.0, law)?))
            }
        }
        self.with_law(Make(self))?
    }
}
