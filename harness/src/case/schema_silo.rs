//! `[silo]`: a flat-bottomed square silo with a central circular orifice, built as one
//! triangle mesh, and the fill that `dembench prepare` pours into it.
//!
//! ```toml
//! [silo]
//! width = 0.016       # the inner side of the square box [m]; it spans [0, width]² in x and y
//! height = 0.04       # the side walls' height above the floor z = 0 [m]
//! orifice = 0.006     # the diameter of the orifice, centred in the floor [m]
//! segments = 48       # the orifice's polygon: a multiple of 8, at least 8
//! material = "steel"  # optional: rigid without
//! steady_from = 0.25  # the flow rate is fitted from this fraction of the run to its end
//! catch = 0.03        # a receiving bin this deep under the floor [m] (0: none)
//!
//! [silo.fill]         # dembench prepare: a lattice poured into the closed silo
//! duration = 0.3      # [s]
//! lattice = { material = "glass", radius = 5e-4, origin = [...], spacing = 1.1e-3, count = [14, 14, 30] }
//! ```

use super::schema::LatticeSpec;
use serde::Deserialize;

/// `[silo]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiloSpec {
    /// The inner side of the square box [m].
    pub width: f64,
    /// The side walls' height [m].
    pub height: f64,
    /// The orifice's diameter [m]; 0 closes the floor (the fill).
    pub orifice: f64,
    /// Sides of the orifice's polygon (its corners lie on the circle of diameter `orifice`).
    #[serde(default = "default_segments")]
    pub segments: usize,
    /// The silo's material; rigid without one.
    pub material: Option<String>,
    /// Only the normal part of the law acts on the silo's contacts.
    #[serde(default)]
    pub frictionless: bool,
    /// The depth of the receiving bin under the floor [m] (its walls continue the silo's down
    /// to a closed floor at z = −catch); 0 for none, the particles then fall freely.
    #[serde(default)]
    pub catch: f64,
    /// The flow rate's fit starts at this fraction of the run.
    #[serde(default = "default_steady_from")]
    pub steady_from: f64,
    /// How `dembench prepare` fills the silo.
    pub fill: Option<FillSpec>,
}

/// `[silo.fill]`: a lattice of spheres dropped into the closed silo and left to settle.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillSpec {
    /// [s]
    pub duration: f64,
    pub lattice: LatticeSpec,
}

fn default_segments() -> usize {
    48
}

fn default_steady_from() -> f64 {
    0.25
}
