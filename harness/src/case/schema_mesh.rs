//! `[[mesh]]`: a triangle-mesh wall read from an STL file.
//!
//! ```toml
//! [[mesh]]
//! name = "floor"
//! file = "meshes/floor.stl"      # ASCII or binary STL, relative to the case file
//! scale = 1e-3                   # optional: the file's unit in m (an STL in mm)
//! translate = [0.0, 0.0, 0.0]    # optional, after scaling [m]
//! material = "steel"             # optional: rigid without
//! velocity = [0.0, 0.0, -0.1]    # optional: a constant translation [m/s]
//! frictionless = false
//! ```

use serde::Deserialize;

/// `[[mesh]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    pub name: String,
    /// The STL file, relative to the case file.
    pub file: String,
    /// Metres per unit of the file (1 when absent).
    pub scale: Option<f64>,
    /// A shift applied after scaling [m].
    pub translate: Option<[f64; 3]>,
    /// The mesh's material; a mesh without one is rigid.
    pub material: Option<String>,
    /// A constant velocity of the whole mesh [m/s]; fixed when absent.
    pub velocity: Option<[f64; 3]>,
    /// Only the normal part of the contact law acts on the mesh's contacts.
    #[serde(default)]
    pub frictionless: bool,
}
