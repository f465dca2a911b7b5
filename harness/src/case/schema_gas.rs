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
    /// A bidisperse gas: every second particle (odd index) has the radius r/size_ratio, the
    /// others r. 1 (equal particles) when absent. The positions are drawn for the large
    /// radius, so the small particles start apart too; every particle has the same velocity
    /// distribution (the temperature is mass-free), and the small ones spin at size_ratio
    /// times the large ones' angular speeds, so that both have the spin temperature.
    #[serde(default)]
    pub size_ratio: Option<f64>,
    /// The material of the small particles (the gas's when absent): one material per size,
    /// so that a code whose restitution maps to one damping per type pair (LIGGGHTS, LAMMPS)
    /// can take a bidisperse gas.
    #[serde(default)]
    pub small_material: Option<String>,
}

impl GasSpec {
    /// The size ratio r_large/r_small, 1 when absent.
    pub fn ratio(&self) -> f64 {
        self.size_ratio.unwrap_or(1.0)
    }

    /// The radius of particle `n`.
    pub fn radius_of(&self, n: usize) -> f64 {
        match n % 2 {
            1 => self.radius / self.ratio(),
            _ => self.radius,
        }
    }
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
