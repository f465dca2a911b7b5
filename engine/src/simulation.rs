//! The scene description and the time loop.
//!
//! A [`Scene`] is law-agnostic data. [`run`] picks the concrete contact law once, from the
//! scene's [`LawSpec`], and runs a loop that is monomorphised for that law: no per-contact branch
//! on the choice of model or option.
//!
//! One step (see [`crate::integrate::verlet`]): half kick and drift → neighbour-list rebuild when
//! needed (carrying contact history) → pair forces in parallel over pairs → per-particle sums of
//! pair, wall and gravity forces in parallel over particles → half kick → stability checks →
//! observer.

use crate::contact::geometry::{sphere_sphere, sphere_wall, BodyState};
use crate::contact::normal::{Hertz, LinearSpringDashpot, LudingHysteretic, NormalForce};
use crate::contact::tangential::{
    FrictionPart, Off, RollingResistance, SlidingFriction, TorsionResistance,
};
use crate::contact::tangential_spring::CoulombSpring;
use crate::contact::{ContactLaw, Law, PairProperties};
use crate::dimension::Dimension;
use crate::integrate::gear::GearState;
use crate::integrate::{symplectic_euler, verlet, IntegratorKind};
use crate::material::ModulusTable;
use crate::neighbor::NeighborList;
use crate::observe::{energy, Observer, PairResult, StepView};
use crate::real::{Precision, Real};
use crate::stability::{Instability, Partner};
use crate::state::ParticleState;
use crate::wall::PlaneWall;
use crate::wall_control::{WallControl, WallDrive};
use crate::Vec3;
use rayon::prelude::*;
use std::fmt;
use std::time::Instant;

/// Damping of the linear spring-dashpot law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearDamping {
    /// No dashpot.
    None,
    /// γ [kg/s] for every pair.
    Absolute(f64),
    /// γ calibrated per pair to this restitution.
    Restitution(f64),
}

/// The normal part of the contact law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalSpec {
    Linear {
        stiffness: f64,
        damping: LinearDamping,
    },
    Hertz {
        /// A target restitution; `None` for the elastic law.
        restitution: Option<f64>,
    },
    /// Luding's adhesive elasto-plastic law.
    Luding {
        k1: f64,
        k2_max: f64,
        kc: f64,
        phi_f: f64,
        damping: f64,
        constant_k2: bool,
    },
}

/// The contact law of a scene: a normal part, optional friction parts, and the clamp option.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawSpec {
    pub normal: NormalSpec,
    /// Sliding, rolling and torsion springs; `None` where the part is off.
    pub sliding: Option<CoulombSpring>,
    pub rolling: Option<CoulombSpring>,
    pub torsion: Option<CoulombSpring>,
    /// Clamp the normal force at zero (no attractive forces).
    pub non_negative: bool,
}

impl LawSpec {
    /// A law with only a normal part.
    pub fn normal(normal: NormalSpec, non_negative: bool) -> Self {
        LawSpec {
            normal,
            sliding: None,
            rolling: None,
            torsion: None,
            non_negative,
        }
    }
}

/// Everything the engine needs to run a scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub particles: ParticleState,
    pub walls: Vec<PlaneWall>,
    /// How each wall moves, index by index; missing entries are fixed walls.
    pub wall_controls: Vec<WallControl>,
    /// 2D (discs in the x–z plane) or 3D.
    pub dimension: Dimension,
    /// Elastic compliance (1 − ν²)/E per contact partner: the materials, then the walls (0 for a
    /// rigid wall). `None` where a material has no elastic constants.
    pub compliances: Vec<Option<f64>>,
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
}

/// Counters of a finished run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunStats {
    pub steps: u64,
    pub wall_seconds: f64,
    pub neighbor_rebuilds: u64,
    /// The most sphere–sphere contacts at any step.
    pub max_contacts: usize,
    /// Σ over steps of the number of active contacts (sphere–sphere and sphere–wall).
    pub contact_steps: u64,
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

/// Calls `f` with the concrete law of a scene. This is the one place where the model choice is
/// matched, part by part; everything `f` does is monomorphised for the composed law.
pub fn with_law<R>(scene: &Scene, f: impl LawVisitor<Output = R>) -> Result<R, RunError> {
    if scene.walls.len() > MAX_WALLS {
        return Err(RunError::InvalidScene(format!(
            "a scene has at most {MAX_WALLS} walls, got {}",
            scene.walls.len()
        )));
    }
    if scene.wall_controls.len() > scene.walls.len() {
        return Err(RunError::InvalidScene(format!(
            "{} wall controls for {} walls",
            scene.wall_controls.len(),
            scene.walls.len()
        )));
    }
    match scene.precision {
        Precision::F64 => with_normal::<f64, R>(scene, f),
        Precision::F32 => with_normal::<f32, R>(scene, f),
    }
}

/// The normal part, in the laws' type S.
fn with_normal<S: Real, R>(scene: &Scene, f: impl LawVisitor<Output = R>) -> Result<R, RunError> {
    let spec = &scene.law;
    match spec.normal {
        NormalSpec::Linear { stiffness, damping } => {
            let normal = match damping {
                LinearDamping::None => LinearSpringDashpot::<S>::with_damping(stiffness, 0.0),
                LinearDamping::Absolute(g) => LinearSpringDashpot::<S>::with_damping(stiffness, g),
                LinearDamping::Restitution(e) => {
                    LinearSpringDashpot::<S>::with_restitution(stiffness, e)
                }
            };
            Ok(with_sliding(scene, normal, f))
        }
        NormalSpec::Hertz { restitution } => {
            let compliances = scene
                .compliances
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    c.ok_or_else(|| {
                        RunError::InvalidScene(format!(
                            "the Hertz law needs Young's modulus and Poisson ratio for contact \
                             partner {k}"
                        ))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            let moduli = ModulusTable::from_compliances(&compliances);
            let normal = match restitution {
                Some(e) => Hertz::<S>::with_restitution(moduli, e),
                None => Hertz::<S>::elastic(moduli),
            };
            Ok(with_sliding(scene, normal, f))
        }
        NormalSpec::Luding {
            k1,
            k2_max,
            kc,
            phi_f,
            damping,
            constant_k2,
        } => {
            if !(k1 < k2_max) {
                return Err(RunError::InvalidScene(format!(
                    "Luding's law needs k1 < k2_max, got k1 = {k1}, k2_max = {k2_max}"
                )));
            }
            let normal = LudingHysteretic::<S>::new(k1, k2_max, kc, phi_f, damping, constant_k2);
            Ok(with_sliding(scene, normal, f))
        }
    }
}

fn with_sliding<N: NormalForce + 'static, R>(
    scene: &Scene,
    normal: N,
    f: impl LawVisitor<Output = R>,
) -> R {
    let dt = N::Real::of(scene.dt);
    match scene.law.sliding {
        None => with_rolling(scene, normal, Off, f),
        Some(spring) => {
            let spring = spring.cast::<N::Real>();
            with_rolling(scene, normal, SlidingFriction { spring, dt }, f)
        }
    }
}

fn with_rolling<N: NormalForce + 'static, T: FrictionPart<N::Real> + 'static, R>(
    scene: &Scene,
    normal: N,
    sliding: T,
    f: impl LawVisitor<Output = R>,
) -> R {
    let dt = N::Real::of(scene.dt);
    match scene.law.rolling {
        None => with_torsion(scene, normal, sliding, Off, f),
        Some(spring) => {
            let spring = spring.cast::<N::Real>();
            with_torsion(scene, normal, sliding, RollingResistance { spring, dt }, f)
        }
    }
}

fn with_torsion<N, T, Ro, R>(
    scene: &Scene,
    normal: N,
    sliding: T,
    rolling: Ro,
    f: impl LawVisitor<Output = R>,
) -> R
where
    N: NormalForce + 'static,
    T: FrictionPart<N::Real> + 'static,
    Ro: FrictionPart<N::Real> + 'static,
{
    let dt = N::Real::of(scene.dt);
    match scene.law.torsion {
        None => with_clamp(scene, normal, sliding, rolling, Off, f),
        Some(spring) => with_clamp(
            scene,
            normal,
            sliding,
            rolling,
            TorsionResistance {
                spring: spring.cast::<N::Real>(),
                dt,
            },
            f,
        ),
    }
}

fn with_clamp<N, T, Ro, O, R>(
    scene: &Scene,
    normal: N,
    sliding: T,
    rolling: Ro,
    torsion: O,
    f: impl LawVisitor<Output = R>,
) -> R
where
    N: NormalForce + 'static,
    T: FrictionPart<N::Real> + 'static,
    Ro: FrictionPart<N::Real> + 'static,
    O: FrictionPart<N::Real> + 'static,
{
    if scene.law.non_negative {
        f.visit(ContactLaw::<N, T, Ro, O, true> {
            normal,
            sliding,
            rolling,
            torsion,
        })
    } else {
        f.visit(ContactLaw::<N, T, Ro, O, false> {
            normal,
            sliding,
            rolling,
            torsion,
        })
    }
}

/// Something to do with a concrete law (a generic closure).
pub trait LawVisitor {
    type Output;
    fn visit<L: Law + 'static>(self, law: L) -> Self::Output;
}

/// Runs a scene to the end, calling the observer after step 0 and after every step.
pub fn run(scene: &Scene, observer: &mut dyn Observer) -> Result<RunStats, RunError> {
    struct Runner<'a, 'o> {
        scene: &'a Scene,
        observer: &'o mut dyn Observer,
    }
    impl LawVisitor for Runner<'_, '_> {
        type Output = Result<RunStats, RunError>;
        fn visit<L: Law + 'static>(self, law: L) -> Self::Output {
            let mut sim = Simulation::new(self.scene, law);
            sim.run(self.observer).map_err(RunError::Unstable)
        }
    }
    with_law(scene, Runner { scene, observer })?
}

/// max that lets a NaN win, so that a NaN overlap is reported.
#[inline(always)]
fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The most walls a scene can have (the per-wall force sums live in a fixed-size array, so the
/// parallel reduction allocates nothing).
pub const MAX_WALLS: usize = 16;

/// Sums over the particle–wall contacts of one force evaluation.
#[derive(Clone, Copy, Debug)]
struct WallTotals {
    /// The force of each wall on the particles.
    forces: [Vec3; MAX_WALLS],
    contacts: usize,
    max_fraction: f64,
}

impl Default for WallTotals {
    fn default() -> Self {
        WallTotals {
            forces: [Vec3::zeros(); MAX_WALLS],
            contacts: 0,
            max_fraction: 0.0,
        }
    }
}

impl WallTotals {
    fn merge(mut a: Self, b: Self) -> Self {
        for (x, y) in a.forces.iter_mut().zip(&b.forces) {
            *x += y;
        }
        a.contacts += b.contacts;
        a.max_fraction = max_nan(a.max_fraction, b.max_fraction);
        a
    }
}

/// Particles per chunk of the particle pass.
const PARTICLE_CHUNK: usize = 256;

/// Energy checks run every this many steps.
const ENERGY_CHECK_EVERY: u64 = 64;

/// A running simulation, monomorphised for its law.
pub struct Simulation<'a, L: Law> {
    scene: &'a Scene,
    law: L,
    state: ParticleState,
    /// The walls at their current positions and velocities.
    walls: Vec<PlaneWall>,
    controls: Vec<WallControl>,
    drive: WallDrive,
    /// The force the particles exert on each wall at the last evaluation [N].
    wall_forces: Vec<Vec3>,
    /// The work the walls have done on the particles, ∫ F·v_w dt [J].
    wall_work: f64,
    /// Per-chunk sums of the particle pass.
    partials: Vec<WallTotals>,
    neighbors: NeighborList,
    pair_history: Vec<L::History>,
    pair_results: Vec<PairResult>,
    wall_history: Vec<L::History>,
    wall_results: Vec<PairResult>,
    wall_stride: usize,
    step: u64,
    energy0: f64,
    energy_budget: f64,
    stats: RunStats,
    gear: GearState,
    /// Per-step reductions, computed inside the force and kick passes.
    momentum: Vec3,
    wall_force: Vec3,
    contacts: usize,
    /// The largest δ / min(r) of any contact at the last force evaluation.
    max_overlap_fraction: f64,
}

impl<'a, L: Law> Simulation<'a, L> {
    /// Prepares a simulation at t = 0; forces are evaluated by [`Simulation::run`].
    pub fn new(scene: &'a Scene, law: L) -> Self {
        let state = scene.particles.clone();
        let r_max = state.radius.iter().copied().fold(0.0, f64::max);
        let skin = scene.skin.unwrap_or(0.4 * r_max);
        let wall_stride = scene.walls.len().max(1);
        let n = state.len();
        let walls = scene.walls.clone();
        let mut controls = scene.wall_controls.clone();
        controls.resize(walls.len(), WallControl::Fixed);
        let drive = WallDrive::new(&walls, &controls);
        Simulation {
            scene,
            law,
            state,
            wall_forces: vec![Vec3::zeros(); walls.len()],
            walls,
            controls,
            drive,
            wall_work: 0.0,
            partials: Vec::new(),
            neighbors: NeighborList::new(skin),
            pair_history: Vec::new(),
            pair_results: Vec::new(),
            wall_history: vec![L::History::default(); n * wall_stride],
            wall_results: vec![PairResult::default(); n * wall_stride],
            wall_stride,
            step: 0,
            energy0: 0.0,
            energy_budget: 0.0,
            stats: RunStats::default(),
            gear: GearState::default(),
            momentum: Vec3::zeros(),
            wall_force: Vec3::zeros(),
            contacts: 0,
            max_overlap_fraction: 0.0,
        }
    }

    /// Runs every step of the scene.
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<RunStats, Instability> {
        let start = Instant::now();
        self.rebuild_neighbors();
        self.compute_forces();
        self.momentum = self.state.momentum();
        if self.max_overlap_fraction > self.scene.max_overlap_fraction {
            return Err(self.excessive_overlap());
        }
        self.init_energy_budget();
        observer.observe(&self.view(&|| self.elastic_energy()));
        let dt = self.scene.dt;
        for _ in 0..self.scene.steps {
            self.step += 1;
            let t = (self.step - 1) as f64 * dt;
            self.drive
                .kick_drift(&mut self.walls, &self.controls, &self.wall_forces, t, dt);
            // One match per step on the integrator, never per contact.
            let reference = self.neighbors.reference();
            let moved = match self.scene.integrator {
                IntegratorKind::VelocityVerlet => {
                    verlet::kick_drift(&mut self.state, dt, reference)
                }
                IntegratorKind::SymplecticEuler => {
                    symplectic_euler::kick_drift(&mut self.state, dt, reference)
                }
                IntegratorKind::Gear => self.gear.predict(&mut self.state, dt, reference),
            };
            if self.neighbors.moved_too_far(moved) {
                self.rebuild_neighbors();
            }
            self.compute_forces();
            self.drive.kick(
                &mut self.walls,
                &self.controls,
                &self.wall_forces,
                t + dt,
                dt,
            );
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
            let kick = match self.scene.integrator {
                IntegratorKind::VelocityVerlet => verlet::kick(&mut self.state, dt),
                IntegratorKind::SymplecticEuler => symplectic_euler::report(&self.state),
                IntegratorKind::Gear => {
                    self.gear.correct(&mut self.state, dt);
                    symplectic_euler::report(&self.state)
                }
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
            observer.observe(&self.view(&|| self.elastic_energy()));
        }
        self.stats.steps = self.step;
        self.stats.wall_seconds = start.elapsed().as_secs_f64();
        self.stats.neighbor_rebuilds = self.neighbors.rebuilds;
        Ok(self.stats.clone())
    }

    /// The elastic energy of every active contact's normal spring [J].
    fn elastic_energy(&self) -> f64 {
        let s = &self.state;
        let pairs: f64 = self
            .pair_results
            .iter()
            .zip(&self.neighbors.pairs)
            .filter(|(r, _)| r.overlap > 0.0)
            .map(|(r, [a, b])| {
                let (a, b) = (*a as usize, *b as usize);
                let pair = PairProperties::of_particles(s, a, b);
                self.law.elastic_energy(&pair, r.overlap)
            })
            .sum();
        let stride = self.wall_stride;
        let walls: f64 = self
            .wall_results
            .iter()
            .enumerate()
            .filter(|(k, r)| r.overlap > 0.0 && k % stride < self.walls.len())
            .map(|(k, r)| {
                let i = k / stride;
                let pair = PairProperties::of_wall(s, i, &self.walls[k % stride]);
                self.law.elastic_energy(&pair, r.overlap)
            })
            .sum();
        pairs + walls
    }

    fn view<'s>(&'s self, elastic: &'s dyn Fn() -> f64) -> StepView<'s> {
        StepView {
            step: self.step,
            total_steps: self.scene.steps,
            time: self.step as f64 * self.scene.dt,
            dt: self.scene.dt,
            gravity: self.scene.gravity,
            state: &self.state,
            walls: &self.walls,
            wall_forces: &self.wall_forces,
            pairs: &self.neighbors.pairs,
            pair_results: &self.pair_results,
            wall_results: &self.wall_results,
            wall_stride: self.wall_stride,
            momentum: self.momentum,
            wall_force: self.wall_force,
            contacts: self.contacts,
            elastic_energy: elastic,
        }
    }

    /// Rebuilds the Verlet list. The history of every pair that touches is carried to the new
    /// list, keyed by the pair's particle ids, so it survives any change of the list's order or
    /// of the particles' order.
    fn rebuild_neighbors(&mut self) {
        let ids = &self.state.id;
        let key = |[a, b]: [u32; 2]| {
            let (p, q) = (ids[a as usize], ids[b as usize]);
            (p.min(q), p.max(q))
        };
        let mut carried: Vec<((u32, u32), L::History)> = Vec::new();
        if std::mem::size_of::<L::History>() > 0 {
            carried.extend(
                self.neighbors
                    .pairs
                    .iter()
                    .zip(&self.pair_results)
                    .zip(&self.pair_history)
                    .filter(|((_, r), _)| r.overlap > 0.0)
                    .map(|((p, _), h)| (key(*p), *h)),
            );
            carried.sort_unstable_by_key(|(k, _)| *k);
        }
        self.neighbors
            .build(&self.state.position, &self.state.radius);
        let n_pairs = self.neighbors.pairs.len();
        self.pair_history.clear();
        self.pair_history.resize(n_pairs, L::History::default());
        if !carried.is_empty() {
            for (p, pair) in self.neighbors.pairs.iter().enumerate() {
                if let Ok(k) = carried.binary_search_by_key(&key(*pair), |(k, _)| *k) {
                    self.pair_history[p] = carried[k].1;
                }
            }
        }
        self.pair_results.clear();
        self.pair_results.resize(n_pairs, PairResult::default());
    }

    /// Evaluates all contact forces and the total force and torque on every particle.
    fn compute_forces(&mut self) {
        let law = &self.law;
        let s = &self.state;
        let (x, v, w, r) = (&s.position, &s.velocity, &s.angular_velocity, &s.radius);
        let body = |i: usize| BodyState {
            position: &x[i],
            velocity: &v[i],
            spin: &w[i],
            radius: r[i],
        };
        let (pair_fraction, pair_contacts) = self
            .pair_results
            .par_iter_mut()
            .zip(self.pair_history.par_iter_mut())
            .zip(self.neighbors.pairs.par_iter())
            .with_min_len(256)
            .map(|((res, hist), [a, b])| {
                let (a, b) = (*a as usize, *b as usize);
                match sphere_sphere(body(a), body(b)) {
                    Some(kin) => {
                        let pair = PairProperties::of_particles(s, a, b);
                        let f = law.evaluate(&kin, &pair, hist);
                        *res = PairResult {
                            force_on_a: f.force_on_a,
                            torque_on_a: f.torque_on_a,
                            torque_on_b: f.torque_on_b,
                            normal_force: f.normal_force,
                            overlap: kin.overlap,
                        };
                        (kin.overlap / r[a].min(r[b]), 1)
                    }
                    None => {
                        *hist = L::History::default();
                        *res = PairResult::default();
                        (0.0, 0)
                    }
                }
            })
            .reduce(|| (0.0, 0), |p, q| (max_nan(p.0, q.0), p.1 + q.1));

        let walls = &self.walls;
        let gravity = self.scene.gravity;
        let dimension = self.scene.dimension;
        let pair_results = &self.pair_results;
        let neighbors = &self.neighbors;
        let stride = self.wall_stride;
        let s = &mut self.state;
        let (x, v, w, r, m, mat) = (
            &s.position,
            &s.velocity,
            &s.angular_velocity,
            &s.radius,
            &s.mass,
            &s.material,
        );
        // Fixed chunks of particles, each summing its wall forces in particle order, and the
        // chunks summed in chunk order: the wall forces (which move stress-controlled walls) do
        // not depend on the number of threads.
        let n = s.len();
        self.partials
            .resize(n.div_ceil(PARTICLE_CHUNK).max(1), WallTotals::default());
        s.force
            .par_chunks_mut(PARTICLE_CHUNK)
            .zip(s.torque.par_chunks_mut(PARTICLE_CHUNK))
            .zip(self.wall_results.par_chunks_mut(PARTICLE_CHUNK * stride))
            .zip(self.wall_history.par_chunks_mut(PARTICLE_CHUNK * stride))
            .zip(self.partials.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((((fs, ts), wress), whists), total))| {
                *total = WallTotals::default();
                for j in 0..fs.len() {
                    let i = c * PARTICLE_CHUNK + j;
                    let (f, t) = (&mut fs[j], &mut ts[j]);
                    let wres = &mut wress[j * stride..(j + 1) * stride];
                    let whist = &mut whists[j * stride..(j + 1) * stride];
                    let mut fi = m[i] * gravity;
                    let mut ti = Vec3::zeros();
                    for &e in neighbors.incident(i) {
                        let res = &pair_results[(e / 2) as usize];
                        if e % 2 == 0 {
                            fi += res.force_on_a;
                            ti += res.torque_on_a;
                        } else {
                            fi -= res.force_on_a;
                            ti += res.torque_on_b;
                        }
                    }
                    let me = BodyState {
                        position: &x[i],
                        velocity: &v[i],
                        spin: &w[i],
                        radius: r[i],
                    };
                    for (k, wall) in walls.iter().enumerate() {
                        match sphere_wall(me, wall) {
                            Some(kin) => {
                                let pair = PairProperties {
                                    reduced_mass: m[i],
                                    reduced_radius: r[i],
                                    partner_a: mat[i],
                                    partner_b: wall.partner,
                                    frictionless: wall.frictionless,
                                };
                                let c = law.evaluate(&kin, &pair, &mut whist[k]);
                                fi += c.force_on_a;
                                ti += c.torque_on_a;
                                total.forces[k] += c.force_on_a;
                                total.contacts += 1;
                                total.max_fraction =
                                    max_nan(total.max_fraction, kin.overlap / r[i]);
                                wres[k] = PairResult {
                                    force_on_a: c.force_on_a,
                                    torque_on_a: c.torque_on_a,
                                    torque_on_b: Vec3::zeros(),
                                    normal_force: c.normal_force,
                                    overlap: kin.overlap,
                                };
                            }
                            None => {
                                whist[k] = L::History::default();
                                wres[k] = PairResult::default();
                            }
                        }
                    }
                    *f = dimension.project_force(fi);
                    *t = dimension.project_torque(ti);
                }
            });
        let walls_total = self
            .partials
            .iter()
            .fold(WallTotals::default(), |a, b| WallTotals::merge(a, *b));
        self.wall_force = walls_total.forces.iter().sum();
        for (out, f) in self.wall_forces.iter_mut().zip(&walls_total.forces) {
            *out = -f;
        }
        self.contacts = pair_contacts + walls_total.contacts;
        self.max_overlap_fraction = max_nan(pair_fraction, walls_total.max_fraction);
        self.stats.max_contacts = self.stats.max_contacts.max(pair_contacts);
        self.stats.contact_steps += self.contacts as u64;
    }

    /// The diagnostic for a non-finite state: the first such particle.
    fn non_finite(&self) -> Instability {
        let s = &self.state;
        let particle = (0..s.len())
            .find(|&i| {
                let all = s.position[i]
                    .iter()
                    .chain(s.velocity[i].iter())
                    .chain(s.angular_velocity[i].iter());
                !all.into_iter().all(|c| c.is_finite())
            })
            .unwrap_or(0);
        Instability::NonFinite {
            step: self.step,
            particle,
        }
    }

    /// The diagnostic for an excessive overlap: the worst contact.
    fn excessive_overlap(&self) -> Instability {
        let limit = self.scene.max_overlap_fraction;
        let r = &self.state.radius;
        let mut worst = (f64::NEG_INFINITY, 0, Partner::Particle(0));
        for (res, [a, b]) in self.pair_results.iter().zip(&self.neighbors.pairs) {
            let (a, b) = (*a as usize, *b as usize);
            let fraction = res.overlap / r[a].min(r[b]);
            if fraction > worst.0 || fraction.is_nan() {
                worst = (fraction, a, Partner::Particle(b));
            }
        }
        let stride = self.wall_stride;
        for (k, res) in self.wall_results.iter().enumerate() {
            let fraction = res.overlap / r[k / stride];
            if fraction > worst.0 && k % stride < self.walls.len() {
                let wall = self.walls[k % stride].name.clone();
                worst = (fraction, k / stride, Partner::Wall(wall));
            }
        }
        Instability::ExcessiveOverlap {
            step: self.step,
            particle: worst.1,
            partner: worst.2,
            fraction: worst.0,
            limit,
        }
    }

    fn mechanical_energy(&self) -> f64 {
        energy::kinetic(&self.state) + energy::gravitational(&self.state, &self.scene.gravity)
    }

    /// The energy a run may release at most: the initial kinetic energy, the elastic energy of
    /// initial overlaps (bounded by Σ f_n·δ), and the work gravity can do across the scene's
    /// extent (particles and wall points).
    fn init_energy_budget(&mut self) {
        self.energy0 = self.mechanical_energy();
        let elastic: f64 = self
            .pair_results
            .iter()
            .chain(&self.wall_results)
            .map(|r| (r.normal_force * r.overlap).abs())
            .sum();
        let points = self
            .state
            .position
            .iter()
            .chain(self.walls.iter().map(|w| &w.point));
        let (lo, hi) = points.fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), x| (lo.inf(x), hi.sup(x)),
        );
        let extent = if self.state.is_empty() {
            0.0
        } else {
            (hi - lo).norm()
        };
        let total_mass: f64 = self.state.mass.iter().sum();
        self.energy_budget = energy::kinetic(&self.state)
            + elastic
            + total_mass * self.scene.gravity.norm() * extent;
    }

    fn check_energy(&self) -> Result<(), Instability> {
        let e = self.mechanical_energy();
        let bound = self.energy0
            + self.wall_work.max(0.0)
            + 2.0 * self.energy_budget
            + 1e-12 * self.energy0.abs();
        if e > bound {
            let particle = (0..self.state.len())
                .max_by(|&i, &j| {
                    let ki = self.state.mass[i] * self.state.velocity[i].norm_squared();
                    let kj = self.state.mass[j] * self.state.velocity[j].norm_squared();
                    ki.total_cmp(&kj)
                })
                .unwrap_or(0);
            return Err(Instability::EnergyGrowth {
                step: self.step,
                energy: e,
                bound,
                particle,
            });
        }
        Ok(())
    }
}
