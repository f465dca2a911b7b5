//! The case-file schema.
//!
//! ```toml
//! [case]            name, description, kind = "collision" | "bulk"
//! [time]            dt [s], duration [s], integrator, precision = "f64" | "f32", unstable_dt
//! [run]             ranks: MPI ranks (LIGGGHTS, LAMMPS) or threads (YADE); `--ranks` overrides
//! [scene]           dimension = 3 | 2 (discs in the x–z plane), gravity [m/s²], skin [m],
//!                   max_overlap_fraction, initial_overlap_tolerance
//!   [scene.periodic]  x, y, z = [lo, hi] [m]: the axes along which the box repeats
//! [[material]]      name, density [kg/m³], youngs_modulus [Pa], poisson_ratio
//! [contact]         the engine's `LawSpec`: each table is the parameter struct of its part
//!   [contact.normal]     model = "linear" | "hertz" | "luding", and that law's parameters
//!                        (engine::contact::normal::{LinearParams, HertzParams, LudingParams})
//!   [contact.tangential] model = "sliding", and a Coulomb spring (CoulombParams)
//!   [contact.rolling], [contact.torsion]: Coulomb springs
//! [loop]            path = [[t, δ], ...]: a prescribed overlap path (kind = "loop")
//! [motion]          expect = "sliding_to_rolling" | "incline" | "rolling_resistance" |
//!                   "torsion_resistance" (kind = "motion")
//! [[particle]]      material, radius [m], position [m], velocity [m/s], angular_velocity [rad/s]
//! [[lattice]]       material, radius, origin, spacing, count, velocity_jitter, seed
//! [gas]             material, radius, count, temperature [m²/s²], spin_temperature, seed: a
//!                   random gas filling the periodic box (kind = "cooling" or "agglomeration")
//! [cooling]         fit_until: the T/T₀ down to which Haff's law is fitted
//! [[wall]]          name, point [m] (or from the packing), normal, material (optional; rigid
//!                   without), control = { mode = "fixed" | "strain" | "stress", ... };
//!                   shape = "plane" (default) | "rectangle" (edge, size [m]) | "cylinder"
//!                   (axis, radius [m], span [m]: point is on the axis)
//! [[mesh]]          name, file (STL), scale, translate, material, velocity, frictionless
//! [packing]         file (a packing written by `dembench prepare`), material (kind = "biaxial")
//! [preparation]     count, radius = [min, max], solid_fraction, aspect, pressure, wall_mass,
//!                   wall_damping, duration, seed, friction, file: how `dembench prepare` makes it
//! [[stage]]         name, duration [s], walls = { <wall> = control, ... } (walls not named
//!                   are fixed), temperature [K] (reached at the stage's end), adhesion (kc
//!                   factor from the stage's start) (kind = "staged")
//! [output]          every (steps between series rows)
//! [verify]          per-quantity relative tolerances, e.g. restitution = 1e-3
//! ```

pub use super::schema_gas::{CoolingSpec, GasSpec, PeriodicSpec};
pub use super::schema_mesh::MeshSpec;
pub use super::schema_pile::{PileSpec, Tip};
pub use super::schema_run::{Integrator, PrecisionSpec, RunSpec, TimeSpec, UnstableDt};
pub use super::schema_silo::{FillSpec, SiloSpec};
pub use super::schema_sweep::{macroscopic, Macroscopic, Parameter, SweepSpec};
use engine::contact::LawSpec;
use serde::Deserialize;
use std::collections::BTreeMap;

/// A whole case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub case: CaseHeader,
    pub time: TimeSpec,
    /// `[run]`: how the external codes run (their ranks).
    #[serde(default)]
    pub run: RunSpec,
    #[serde(default)]
    pub scene: SceneSpec,
    #[serde(rename = "material")]
    pub materials: Vec<MaterialSpec>,
    /// `[contact]`: the engine's own law specification; each part's table is its law's
    /// parameter struct (`engine::contact::normal::LinearParams`, …).
    pub contact: LawSpec,
    #[serde(rename = "particle", default)]
    pub particles: Vec<ParticleSpec>,
    #[serde(rename = "lattice", default)]
    pub lattices: Vec<LatticeSpec>,
    /// `[gas]`: a random gas filling the periodic box.
    pub gas: Option<GasSpec>,
    /// `[cooling]`: how a cooling case is measured.
    #[serde(default)]
    pub cooling: CoolingSpec,
    #[serde(rename = "wall", default)]
    pub walls: Vec<WallSpec>,
    /// `[[mesh]]`: triangle-mesh walls from STL files.
    #[serde(rename = "mesh", default)]
    pub meshes: Vec<MeshSpec>,
    /// `[silo]`: a flat-bottomed silo with an orifice, as one generated mesh.
    pub silo: Option<SiloSpec>,
    /// `[pile]`: a pile pushed into a bed in a closed box, as two generated meshes.
    pub pile: Option<PileSpec>,
    #[serde(default)]
    pub output: OutputSpec,
    #[serde(rename = "loop")]
    pub overlap_loop: Option<LoopSpec>,
    pub motion: Option<MotionSpec>,
    /// `[packing]`: the saved packing a biaxial case starts from.
    pub packing: Option<PackingSpec>,
    /// `[preparation]`: how `dembench prepare` makes that packing.
    pub preparation: Option<PreparationSpec>,
    /// `[[stage]]`: the stages of a staged case, run one after the other.
    #[serde(rename = "stage", default)]
    pub stages: Vec<StageSpec>,
    /// `[sweep]`: a fixed sweep that `verify` runs as a regression case.
    pub sweep: Option<SweepSpec>,
    /// `[verify]`: relative tolerances by quantity name, overriding the defaults, e.g.
    /// `restitution = 1e-3`.
    #[serde(default)]
    pub verify: BTreeMap<String, f64>,
    /// `[compare]`: cross-code tolerances, relative to the engine. `tolerance` sets the default;
    /// `[compare.<code>]` tables set a code's default (`tolerance`) and per-quantity values, and
    /// name known convention differences in comments beside them.
    #[serde(default)]
    pub compare: BTreeMap<String, toml::Value>,
}

/// `[case]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseHeader {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub kind: CaseKind,
}

/// What a case measures.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CaseKind {
    /// Two bodies (two particles, or one particle and one wall) collide once.
    Collision,
    /// Many particles; measured by energies, contacts and throughput.
    Bulk,
    /// Two bodies whose overlap follows a prescribed path; measures the force along it.
    Loop,
    /// One sphere moving on a wall under gravity and friction; measures its accelerations.
    Motion,
    /// A box of particles between walls: one strain-controlled, one stress-controlled; measures
    /// the macroscopic stress–strain response.
    Biaxial,
    /// The box of a biaxial case with its axial wall cycled (`profile = "cyclic"`) and its
    /// lateral walls stress-controlled: a cyclic triaxial test; measures each cycle's moduli,
    /// Poisson ratio, loop area and accumulated strain.
    Cyclic,
    /// A box of particles taken through `[[stage]]`s (pressure, sintering, relaxation,
    /// compression, tension, healing); measures each stage's end state and response.
    Staged,
    /// A granular gas cooling freely in a periodic box; measures its temperature's decay
    /// against Haff's law.
    Cooling,
    /// The same gas with an adhesive law: it cools, particles stick and clusters grow; measures
    /// the cluster sizes, the coordination and the temperature against time.
    Agglomeration,
    /// A silo discharging through its orifice; measures the mass flow rate against Beverloo's
    /// law.
    Silo,
    /// A pile pushed at constant speed into a settled bed; measures the force against depth.
    Pile,
}

impl CaseKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            CaseKind::Collision => "collision",
            CaseKind::Bulk => "bulk",
            CaseKind::Loop => "loop",
            CaseKind::Motion => "motion",
            CaseKind::Biaxial => "biaxial",
            CaseKind::Cyclic => "cyclic",
            CaseKind::Staged => "staged",
            CaseKind::Cooling => "cooling",
            CaseKind::Agglomeration => "agglomeration",
            CaseKind::Silo => "silo",
            CaseKind::Pile => "pile",
        }
    }
}

/// `[loop]`: the prescribed overlap δ(t), piecewise linear through the points.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSpec {
    /// [[t (s), δ (m)], ...], t strictly increasing.
    pub path: Vec<[f64; 2]>,
}

/// `[motion]`: which closed form the motion of the sphere is measured against.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    pub expect: MotionKind,
}

/// The closed-form motions of a sphere on a wall.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// Thrown without spin: slides at deceleration μ_d·g until it rolls at 5/7 of v0.
    SlidingToRolling,
    /// Released on a plane tilted against gravity: rolls at (5/7)·g·sinθ if tanθ ≤ 3.5·μ_s,
    /// else slides at g·(sinθ − μ_d·cosθ).
    Incline,
    /// Rolling without slip, slowed by rolling resistance at (5/7)·μ_r·g.
    RollingResistance,
    /// Spinning about the wall normal, slowed by torsion resistance at (5/2)·μ_o·g/r.
    TorsionResistance,
}

/// `[scene]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// 3 (spheres, the default) or 2 (discs of unit thickness in the x–z plane).
    #[serde(default = "default_dimension")]
    pub dimension: u8,
    /// Gravitational acceleration [m/s²].
    #[serde(default)]
    pub gravity: [f64; 3],
    /// Verlet-list skin [m]; 0.4 × the largest radius when absent.
    pub skin: Option<f64>,
    /// A run stops when an overlap exceeds this fraction of the smaller radius.
    #[serde(default = "default_max_overlap_fraction")]
    pub max_overlap_fraction: f64,
    /// Initial overlaps above this fraction of the smaller radius are rejected.
    #[serde(default = "default_initial_overlap_tolerance")]
    pub initial_overlap_tolerance: f64,
    /// R* of a particle–wall contact: the particle's radius (default) or half of it (YADE's
    /// walls).
    #[serde(default)]
    pub wall_reduced_radius: WallReducedRadius,
    /// Limits a case is checked against before anything runs (raise them to mean it): the
    /// particles, the time steps and the rows of the series.
    #[serde(default = "default_max_particles")]
    pub max_particles: u64,
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    #[serde(default = "default_max_rows")]
    pub max_rows: u64,
    /// `[scene.periodic]`: the box repeats along the axes given.
    pub periodic: Option<PeriodicSpec>,
}

fn default_max_particles() -> u64 {
    10_000_000
}

fn default_max_steps() -> u64 {
    1_000_000_000
}

fn default_max_rows() -> u64 {
    10_000_000
}

/// `[scene] wall_reduced_radius`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallReducedRadius {
    /// R* = r: the limit of R1·R2/(R1 + R2) for a wall of infinite radius (LIGGGHTS, LAMMPS).
    #[default]
    Radius,
    /// R* = r/2: YADE's walls give the sphere's radius to both bodies.
    HalfRadius,
}

impl WallReducedRadius {
    pub fn factor(self) -> f64 {
        match self {
            WallReducedRadius::Radius => 1.0,
            WallReducedRadius::HalfRadius => 0.5,
        }
    }
}

fn default_dimension() -> u8 {
    3
}

fn default_max_overlap_fraction() -> f64 {
    0.5
}

fn default_initial_overlap_tolerance() -> f64 {
    0.01
}

impl Default for SceneSpec {
    fn default() -> Self {
        SceneSpec {
            dimension: default_dimension(),
            gravity: [0.0; 3],
            skin: None,
            max_overlap_fraction: default_max_overlap_fraction(),
            initial_overlap_tolerance: default_initial_overlap_tolerance(),
            wall_reduced_radius: WallReducedRadius::default(),
            max_particles: default_max_particles(),
            max_steps: default_max_steps(),
            max_rows: default_max_rows(),
            periodic: None,
        }
    }
}

/// `[[material]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub name: String,
    /// ρ [kg/m³].
    pub density: f64,
    /// E [Pa].
    pub youngs_modulus: Option<f64>,
    /// ν [-].
    pub poisson_ratio: Option<f64>,
}

/// `[[particle]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    pub material: String,
    /// r [m].
    pub radius: f64,
    /// x [m].
    pub position: [f64; 3],
    /// v [m/s].
    #[serde(default)]
    pub velocity: [f64; 3],
    /// ω [rad/s].
    #[serde(default)]
    pub angular_velocity: [f64; 3],
}

/// `[[lattice]]`: a simple-cubic block of equal spheres with seeded random velocities.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    pub material: String,
    /// r [m].
    pub radius: f64,
    /// Centre of the first sphere [m].
    pub origin: [f64; 3],
    /// Centre-to-centre spacing [m].
    pub spacing: f64,
    /// Spheres along x, y and z.
    pub count: [usize; 3],
    /// Each velocity component is uniform in [−jitter, jitter] [m/s].
    #[serde(default)]
    pub velocity_jitter: f64,
    /// Seed of the velocity generator.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

pub(super) fn default_seed() -> u64 {
    12345
}

/// `[[wall]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub name: String,
    /// A point on the plane, the rectangle's centre or a point on the cylinder's axis [m];
    /// taken from the packing (by name) when absent.
    pub point: Option<[f64; 3]>,
    /// A plane's or a rectangle's normal, towards the particles (normalised on load).
    pub normal: Option<[f64; 3]>,
    /// The wall's shape (`[[wall]] shape`); an infinite plane when absent.
    #[serde(default)]
    pub shape: WallShapeKind,
    /// A rectangle's edge direction (its part in the plane counts).
    pub edge: Option<[f64; 3]>,
    /// A rectangle's side lengths along the edge and along normal × edge [m].
    pub size: Option<[f64; 2]>,
    /// A cylinder's axis direction.
    pub axis: Option<[f64; 3]>,
    /// A cylinder's radius [m].
    pub radius: Option<f64>,
    /// A cylinder's axial extent from the point, [from, to] [m]; infinite when absent.
    pub span: Option<[f64; 2]>,
    /// The wall's material; a wall without one is rigid.
    pub material: Option<String>,
    /// How the wall moves; fixed when absent.
    #[serde(default)]
    pub control: WallControlSpec,
    /// Only the normal part of the contact law acts on the wall's contacts.
    #[serde(default)]
    pub frictionless: bool,
}

/// `[[wall]] shape`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum WallShapeKind {
    /// The infinite plane through `point` with `normal`.
    #[default]
    Plane,
    /// A finite rectangle centred on `point`: `normal`, `edge` and `size`.
    Rectangle,
    /// A cylinder about the axis through `point`: `axis`, `radius` and `span`.
    Cylinder,
}

/// `control = { mode = ... }` of a wall.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(tag = "mode", rename_all = "lowercase", deny_unknown_fields)]
pub enum WallControlSpec {
    #[default]
    Fixed,
    /// A prescribed displacement along the normal: `strain` (of the distance to the opposite
    /// wall) or `displacement` [m], reached after `duration` [s] (the run's duration when
    /// absent) along the `profile`.
    ///
    /// `profile = "cyclic"`: `strain` (or `displacement`) is the mean of the cycles; the wall
    /// goes by a cosine ramp over `duration` to the mean less the `amplitude` (of the same
    /// unit), then swings `cycles` times between mean − amplitude and mean + amplitude, each
    /// cycle `period` [s] long, along the `wave` (cosine or triangle).
    Strain {
        #[serde(default)]
        profile: StrainProfile,
        strain: Option<f64>,
        displacement: Option<f64>,
        duration: Option<f64>,
        amplitude: Option<f64>,
        period: Option<f64>,
        cycles: Option<u32>,
        wave: Option<WaveSpec>,
    },
    /// A wall of `mass` [kg] and `damping` [kg/s] pushed with `pressure` [Pa] over the current
    /// area of its box face; with `pressure_end` the pressure goes linearly to it over `ramp` [s].
    ///
    /// With `amplitude` [Pa], `period` [s] and `cycles` the pressure cycles (the load-controlled
    /// cyclic triaxial test, `kind = "cyclic"`): from `pressure` by a cosine ramp over `ramp` to
    /// `pressure_end` less the amplitude, then `cycles` cycles between `pressure_end` ∓
    /// `amplitude`, along the `wave`.
    Stress {
        pressure: f64,
        pressure_end: Option<f64>,
        ramp: Option<f64>,
        mass: f64,
        #[serde(default)]
        damping: f64,
        amplitude: Option<f64>,
        period: Option<f64>,
        cycles: Option<u32>,
        wave: Option<WaveSpec>,
    },
}

/// `[[stage]]`: one stage of a staged case. It runs from the state the stage before it left.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    pub name: String,
    /// Simulated time of the stage [s] (required; optional here so that its absence gets an
    /// error naming the stage).
    pub duration: Option<f64>,
    /// The walls that move in this stage, by name, with their controls; the others are fixed.
    /// A `strain` is of the wall's span at t = 0, reached over the stage (or `duration`).
    #[serde(default)]
    pub walls: BTreeMap<String, WallControlSpec>,
    /// The temperature [K] at the stage's end, reached linearly from the one before (the
    /// sintering law); held when absent.
    pub temperature: Option<f64>,
    /// The factor on every contact's kc target from the stage's start (the sintering law's
    /// `adhesion`); kept when absent.
    pub adhesion: Option<f64>,
    /// A vibration test: the top wall is stress-controlled and its load differs from the stage
    /// before; its free oscillation (frequency and damping ratio) is measured.
    #[serde(default)]
    pub vibration: bool,
}

/// The time profile of a strain-controlled wall.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StrainProfile {
    /// z(t) = z_f + (z₀ − z_f)/2·(1 + cos ωt): smooth start and stop (Luding).
    #[default]
    Cosine,
    /// Constant speed.
    Ramp,
    /// Cycles about a mean (cyclic loading).
    Cyclic,
}

/// The wave of a cyclic strain profile.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WaveSpec {
    #[default]
    Cosine,
    Triangle,
}

/// `[packing]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PackingSpec {
    /// The packing file, relative to the case file.
    pub file: String,
    /// The material of every particle.
    pub material: String,
}

/// `[preparation]`: a seeded random packing at low density in a box, compressed isotropically
/// by the box's stress-controlled walls to `pressure`, written to `[packing] file`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreparationSpec {
    /// Number of particles.
    pub count: usize,
    /// Radii uniform in [min, max] [m].
    pub radius: [f64; 2],
    /// The solid fraction of the initial loose packing.
    pub solid_fraction: f64,
    /// Box side ratios x : y : z (y ignored in 2D).
    #[serde(default = "default_aspect")]
    pub aspect: [f64; 3],
    /// Target isotropic pressure p₀ [Pa].
    pub pressure: f64,
    /// Mass [kg] and damping [kg/s] of the compressing walls.
    pub wall_mass: f64,
    #[serde(default)]
    pub wall_damping: f64,
    /// Simulated time of the compression [s].
    pub duration: f64,
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Keep friction on while compressing (off gives a denser packing).
    #[serde(default)]
    pub friction: bool,
}

fn default_aspect() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

/// `[output]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Steps between series rows; every step for collisions, 1/200 of the run for bulk cases.
    pub every: Option<u64>,
    /// Biaxial cases: the axial strains at which the engine saves packing snapshots (drawn in
    /// the report for 2D cases).
    #[serde(default)]
    pub snapshots: Vec<f64>,
    /// The number of VTK frames `--vtk` writes over the run (default 20).
    pub vtk_frames: Option<u64>,
}
