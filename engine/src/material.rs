//! Materials and the mixing rules for a pair of bodies in contact.
//!
//! For two bodies 1 and 2 in contact (physics.md, notation):
//! - effective modulus: 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2; a rigid wall adds nothing;
//! - reduced radius: R* = R1·R2/(R1 + R2); against a wall R* = R;
//! - reduced mass: m* = m1·m2/(m1 + m2); against a wall m* = m;
//! - effective shear modulus (Hertz–Mindlin): 1/G* = (2 − ν1)/G1 + (2 − ν2)/G2 with
//!   G = E/(2(1 + ν)), i.e. 1/G* = 2(2 − ν1)(1 + ν1)/E1 + 2(2 − ν2)(1 + ν2)/E2 (LIGGGHTS
//!   `global_properties.cpp`, YADE `HertzMindlin.cpp`); a rigid wall adds nothing.

/// A material: its density and, for laws that need them, its elastic constants.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Density ρ [kg/m³].
    pub density: f64,
    /// Young's modulus E [Pa], when an elastic law needs it.
    pub youngs_modulus: Option<f64>,
    /// Poisson ratio ν [-], when an elastic law needs it.
    pub poisson_ratio: Option<f64>,
}

impl Material {
    /// The elastic constants, or `None` when E or ν is missing.
    pub fn elastic(&self) -> Option<Elastic> {
        Some(Elastic {
            youngs_modulus: self.youngs_modulus?,
            poisson_ratio: self.poisson_ratio?,
        })
    }

    /// The elastic compliance (1 − ν²)/E [1/Pa], or `None` when E or ν is missing.
    pub fn compliance(&self) -> Option<f64> {
        self.elastic().map(|e| e.compliance())
    }
}

/// One value per contact partner from its elastic constants, or the error naming the first
/// partner without them: `who` is what needs them ("the Hertz law", …).
pub fn per_partner(
    elastic: &[Option<Elastic>],
    who: &str,
    value: impl Fn(&Elastic) -> f64,
) -> Result<Vec<f64>, String> {
    elastic
        .iter()
        .enumerate()
        .map(|(k, e)| {
            e.as_ref().map(&value).ok_or_else(|| {
                format!("{who} needs Young's modulus and Poisson ratio for contact partner {k}")
            })
        })
        .collect()
}

/// The elastic constants of a contact partner: a material, or a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elastic {
    /// E [Pa]; infinite for a rigid body.
    pub youngs_modulus: f64,
    /// ν [-].
    pub poisson_ratio: f64,
}

impl Elastic {
    /// A rigid body: both compliances are zero.
    pub const RIGID: Elastic = Elastic {
        youngs_modulus: f64::INFINITY,
        poisson_ratio: 0.0,
    };

    /// Whether the body is rigid (E infinite).
    pub fn is_rigid(&self) -> bool {
        self.youngs_modulus == f64::INFINITY
    }

    /// The normal compliance (1 − ν²)/E [1/Pa]; 0 for a rigid body.
    pub fn compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }

    /// The shear compliance (2 − ν)/G = 2(2 − ν)(1 + ν)/E [1/Pa]; 0 for a rigid body.
    pub fn shear_compliance(&self) -> f64 {
        2.0 * (2.0 - self.poisson_ratio) * (1.0 + self.poisson_ratio) / self.youngs_modulus
    }
}

/// Reduced mass m* = m1·m2/(m1 + m2) [kg].
#[inline(always)]
pub fn reduced_mass(m1: f64, m2: f64) -> f64 {
    m1 * m2 / (m1 + m2)
}

/// Reduced radius R* = R1·R2/(R1 + R2) [m].
#[inline(always)]
pub fn reduced_radius(r1: f64, r2: f64) -> f64 {
    r1 * r2 / (r1 + r2)
}

/// Effective modulus E* from two compliances (1 − ν²)/E; a rigid body has compliance 0.
pub fn effective_modulus(compliance1: f64, compliance2: f64) -> f64 {
    1.0 / (compliance1 + compliance2)
}

/// The table of E* for every pair of contact partners.
///
/// Partners are the scene's materials followed by one entry per wall, so that a wall made of a
/// material and a rigid wall are looked up the same way in the hot loop.
#[derive(Clone, Debug)]
pub struct ModulusTable {
    partners: usize,
    modulus: Vec<f64>,
}

impl ModulusTable {
    /// Builds the table from one compliance per partner (0 for a rigid wall).
    pub fn from_compliances(compliances: &[f64]) -> Self {
        let n = compliances.len();
        let mut modulus = vec![0.0; n * n];
        for (a, ca) in compliances.iter().enumerate() {
            for (b, cb) in compliances.iter().enumerate() {
                modulus[a * n + b] = effective_modulus(*ca, *cb);
            }
        }
        ModulusTable {
            partners: n,
            modulus,
        }
    }

    /// E* [Pa] between partners `a` and `b`.
    #[inline(always)]
    pub fn get(&self, a: usize, b: usize) -> f64 {
        self.modulus[a * self.partners + b]
    }

    /// The largest E* in the table.
    pub fn max(&self) -> f64 {
        self.modulus.iter().copied().fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_spheres_have_half_the_plane_strain_modulus() {
        let glass = Material {
            name: "glass".into(),
            density: 2000.0,
            youngs_modulus: Some(5.0e7),
            poisson_ratio: Some(0.3),
        };
        let c = glass.compliance().unwrap();
        // E* = E / (2 (1 − ν²)) = 2.74725e7 Pa for E = 5e7, ν = 0.3 (liggghts-lammps.md §6.2).
        let e = effective_modulus(c, c);
        assert!((e - 5.0e7 / (2.0 * 0.91)).abs() < 1e-6);
        // Against a rigid wall E* = E / (1 − ν²).
        let t = ModulusTable::from_compliances(&[c, 0.0]);
        assert!((t.get(0, 1) - 5.0e7 / 0.91).abs() < 1e-6);
        assert_eq!(t.get(1, 0), t.get(0, 1));
    }

    /// G* = E/(4(2 − ν)(1 + ν)) for identical bodies; against a rigid wall twice that.
    #[test]
    fn shear_modulus_of_identical_bodies_and_of_a_wall() {
        let glass = Elastic {
            youngs_modulus: 5.0e7,
            poisson_ratio: 0.3,
        };
        let s = glass.shear_compliance();
        let g = 5.0e7 / (2.0 * 1.3);
        let t = ModulusTable::from_compliances(&[s, Elastic::RIGID.shear_compliance()]);
        assert!((t.get(0, 0) - g / (2.0 * 1.7)).abs() < 1e-6 * g);
        assert!((t.get(0, 1) - g / 1.7).abs() < 1e-6 * g);
        assert_eq!(Elastic::RIGID.compliance(), 0.0);
        assert!(Elastic::RIGID.is_rigid() && !glass.is_rigid());
    }

    #[test]
    fn reduced_quantities_of_equal_bodies_are_halves() {
        assert_eq!(reduced_mass(2.0, 2.0), 1.0);
        assert_eq!(reduced_radius(1e-3, 1e-3), 5e-4);
    }
}
