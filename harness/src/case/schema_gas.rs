//! The case-file tables of periodic boxes and gases: `[scene.periodic]`, `[gas]`, `[cooling]`.

use serde::Deserialize;

/// `[scene.periodic]`: [lo, hi] [m] of each axis along which the box repeats.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeriodicSpec {
    pub x: Option<[f64; 2]>,
    pub y: Option<[f64; 2]>,
    pub z: Option<[f64; 2]>,
}

impl PeriodicSpec {
    /// The [lo, hi] of each axis, `None` where the axis is not periodic.
    pub fn axes(&self) -> [Option<[f64; 2]>; 3] {
        [self.x, self.y, self.z]
    }
}

/// `[gas]`: equal spheres (or discs) placed at random without overlap in the periodic box
/// (random sequential addition), with Maxwellian velocities of zero mean scaled to the
/// temperature exactly.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasSpec {
    pub material: String,
    /// r [m].
    pub radius: f64,
    pub count: usize,
    /// T₀ = ⟨c²⟩/D [m²/s²]: the granular temperature per translational degree of freedom,
    /// mass-free (c = v − ⟨v⟩).
    pub temperature: f64,
    /// T_rot,0 = I⟨ω²⟩/(D_rot·m) [m²/s²] (D_rot = 3 in 3D, 1 in 2D); 0 when absent.
    #[serde(default)]
    pub spin_temperature: f64,
    #[serde(default = "super::schema::default_seed")]
    pub seed: u64,
}

/// `[cooling]`
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CoolingSpec {
    /// Haff's law is fitted while T/T₀ is at least this (default 0.1).
    #[serde(default = "default_fit_until")]
    pub fit_until: f64,
}

fn default_fit_until() -> f64 {
    0.1
}

impl Default for CoolingSpec {
    fn default() -> Self {
        CoolingSpec {
            fit_until: default_fit_until(),
        }
    }
}

impl super::schema::CaseKind {
    /// A gas in a periodic box, without walls or gravity: cooling or agglomerating.
    pub fn is_gas(&self) -> bool {
        matches!(self, Self::Cooling | Self::Agglomeration)
    }
}
