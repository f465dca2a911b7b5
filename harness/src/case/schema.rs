//! The case-file schema.
//!
//! ```toml
//! [case]            name, description, kind = "collision" | "bulk"
//! [time]            dt [s], duration [s]
//! [scene]           gravity [m/s²], skin [m], max_overlap_fraction, initial_overlap_tolerance
//! [[material]]      name, density [kg/m³], youngs_modulus [Pa], poisson_ratio
//! [contact.normal]  model = "linear": stiffness [N/m], damping [kg/s] | restitution
//!                   model = "hertz":  restitution (optional)
//!                   limit_force = false (true clamps attractive normal forces to zero)
//! [[particle]]      material, radius [m], position [m], velocity [m/s], angular_velocity [rad/s]
//! [[lattice]]       material, radius, origin, spacing, count, velocity_jitter, seed
//! [[wall]]          name, point [m], normal, material (optional; rigid without)
//! [output]          every (steps between series rows)
//! [verify]          per-quantity relative tolerances, e.g. restitution = 1e-3
//! ```

use serde::Deserialize;
use std::collections::BTreeMap;

/// A whole case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub case: CaseHeader,
    pub time: TimeSpec,
    #[serde(default)]
    pub scene: SceneSpec,
    #[serde(rename = "material")]
    pub materials: Vec<MaterialSpec>,
    pub contact: ContactSpec,
    #[serde(rename = "particle", default)]
    pub particles: Vec<ParticleSpec>,
    #[serde(rename = "lattice", default)]
    pub lattices: Vec<LatticeSpec>,
    #[serde(rename = "wall", default)]
    pub walls: Vec<WallSpec>,
    #[serde(default)]
    pub output: OutputSpec,
    /// `[verify]`: relative tolerances by quantity name, overriding the defaults, e.g.
    /// `restitution = 1e-3`.
    #[serde(default)]
    pub verify: BTreeMap<String, f64>,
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
}

impl CaseKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            CaseKind::Collision => "collision",
            CaseKind::Bulk => "bulk",
        }
    }
}

/// `[time]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Δt [s].
    pub dt: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// What to do when Δt exceeds the stability limit 2/ω: "error" (default) or "allow", for
    /// cases that probe instability on purpose.
    #[serde(default)]
    pub unstable_dt: UnstableDt,
}

/// The policy for a Δt above the stability limit.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum UnstableDt {
    #[default]
    Error,
    Allow,
}

/// `[scene]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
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
            gravity: [0.0; 3],
            skin: None,
            max_overlap_fraction: default_max_overlap_fraction(),
            initial_overlap_tolerance: default_initial_overlap_tolerance(),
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

/// `[contact]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    pub normal: NormalSpec,
}

/// `[contact.normal]`
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "model", rename_all = "lowercase", deny_unknown_fields)]
pub enum NormalSpec {
    /// f_n = k·δ + γ·δ̇.
    Linear {
        /// k [N/m].
        stiffness: f64,
        /// γ [kg/s]; give this or `restitution`, not both.
        damping: Option<f64>,
        /// A target restitution e ∈ (0, 1]; γ is calibrated per pair.
        restitution: Option<f64>,
        #[serde(default)]
        limit_force: bool,
    },
    /// f_n = (4/3)·E*·√(R*δ)·δ + γ·δ̇, γ calibrated to `restitution` when given.
    Hertz {
        restitution: Option<f64>,
        #[serde(default)]
        limit_force: bool,
    },
}

impl NormalSpec {
    pub fn model(&self) -> &'static str {
        match self {
            NormalSpec::Linear { .. } => "linear",
            NormalSpec::Hertz { .. } => "hertz",
        }
    }

    pub fn limit_force(&self) -> bool {
        match self {
            NormalSpec::Linear { limit_force, .. } | NormalSpec::Hertz { limit_force, .. } => {
                *limit_force
            }
        }
    }

    pub fn restitution(&self) -> Option<f64> {
        match self {
            NormalSpec::Linear { restitution, .. } | NormalSpec::Hertz { restitution, .. } => {
                *restitution
            }
        }
    }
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

fn default_seed() -> u64 {
    12345
}

/// `[[wall]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub name: String,
    /// A point on the plane [m].
    pub point: [f64; 3],
    /// The normal, pointing towards the particles (normalised on load).
    pub normal: [f64; 3],
    /// The wall's material; a wall without one is rigid.
    pub material: Option<String>,
}

/// `[output]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Steps between series rows; every step for collisions, 1/200 of the run for bulk cases.
    pub every: Option<u64>,
}
