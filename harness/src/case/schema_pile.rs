//! `[pile]`: a rigid cylinder with a flat or conical tip, pushed at constant speed into a
//! settled bed in a closed square box, and the fill that `dembench prepare` pours into the box.
//!
//! ```toml
//! [pile]
//! width = 0.016       # the box's inner side [m]; it spans [0, width]² in x and y, its floor z = 0
//! height = 0.04       # the box's side walls [m]
//! diameter = 0.004    # the pile's diameter [m]; its axis is the box's centre line
//! tip = "cone"        # "flat" or "cone"
//! tip_angle = 60.0    # the cone's full apex angle [degrees] (tip = "cone")
//! length = 0.02       # the cylinder's length above the tip [m]
//! segments = 24       # the sides of the pile's polygon, at least 8
//! speed = 0.05        # the pile's constant downward speed [m/s]
//! start = 5e-4        # the tip's height above the bed's surface at t = 0 [m]
//! fit_from = 0.004    # the force is fitted against depth from this depth on [m]
//! material = "steel"  # optional: rigid without (the box and the pile)
//!
//! [pile.fill]         # dembench prepare: a lattice poured into the box
//! duration = 0.3
//! lattice = { ... }
//! ```

use super::schema_silo::FillSpec;
use serde::Deserialize;

/// `[pile]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PileSpec {
    /// The box's inner side [m].
    pub width: f64,
    /// The box's side walls [m].
    pub height: f64,
    /// The pile's diameter [m].
    pub diameter: f64,
    /// The tip's shape.
    pub tip: Tip,
    /// The cone's full apex angle [degrees].
    #[serde(default = "default_tip_angle")]
    pub tip_angle: f64,
    /// The cylinder's length above the tip [m].
    pub length: f64,
    /// The sides of the pile's polygon (its corners lie on the circle of `diameter`).
    #[serde(default = "default_segments")]
    pub segments: usize,
    /// The pile's downward speed [m/s].
    pub speed: f64,
    /// The tip's height above the bed's surface at t = 0 [m].
    #[serde(default)]
    pub start: f64,
    /// The depth from which the force is fitted [m]; the pile's diameter when absent.
    pub fit_from: Option<f64>,
    /// The box's and the pile's material; rigid without one.
    pub material: Option<String>,
    /// Only the normal part of the law acts on the box's and the pile's contacts.
    #[serde(default)]
    pub frictionless: bool,
    /// How `dembench prepare` fills the box.
    pub fill: Option<FillSpec>,
}

/// A pile's tip.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Tip {
    /// A flat end: a disc.
    Flat,
    /// A cone of apex angle `tip_angle`.
    Cone,
}

impl PileSpec {
    /// The depth from which the force is fitted [m].
    pub fn fit_from(&self) -> f64 {
        self.fit_from.unwrap_or(self.diameter)
    }
}

fn default_tip_angle() -> f64 {
    60.0
}

fn default_segments() -> usize {
    24
}
