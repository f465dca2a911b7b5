//! Haff's law for a homogeneous cooling gas of equal smooth spheres or discs at constant
//! restitution e.
//!
//! T(t) = T₀/(1 + t/τ)² (Haff, J. Fluid Mech. 134 (1983) 401), T mass-free per translational
//! degree of freedom (T = ⟨c²⟩/D). From the Enskog collision rate of a Maxwellian gas
//! (Brilliantov & Pöschel, *Kinetic Theory of Granular Gases*, OUP 2004; the same form as the
//! zeroth-order cooling rate of the MFIX-Exa HCS benchmark's `hcs_analyze.py`):
//!
//! - 3D, solid fraction ν = nπd³/6: 1/τ = (4ν/(√π·d))·g(ν)·(1 − e²)·√T₀, with the
//!   Carnahan–Starling contact value g(ν) = (1 − ν/2)/(1 − ν)³;
//! - 2D, area fraction ν = nπd²/4: 1/τ = (2ν/(√π·d))·g(ν)·(1 − e²)·√T₀, with Henderson's
//!   g(ν) = (1 − 7ν/16)/(1 − ν)².
//!
//! Equivalently 1/τ = (1 − e²)·ω_E(T₀)/(2D), ω_E the Enskog collision frequency per particle:
//! each collision takes (1 − e²)/D of T away, on average. The Sonine correction a₂ changes τ by
//! less than 0.3 % (3D) or 0.5 % (2D) for e ≥ 0.7 (van Noije & Ernst, Granular Matter 1 (1998)
//! 57) and is left out.
//!
//! A soft-sphere gas follows this while its contacts are short against the free flight,
//! t_c·ω_E ≪ 1: [`contact_fraction`] is that product, the case's own measure of how far it is
//! from the hard-sphere limit.
//!
//! And while it stays homogeneous: the homogeneous cooling state is unstable to shear modes
//! longer than L_c = 2π/k⊥, to leading order (Navier–Stokes shear mode with the dilute
//! viscosity; applications.md §1.5, after Goldhirsch & Zanetti, PRL 70 (1993) 1619):
//! L_c = 10.8·ℓ/√(1 − e²), ℓ = 1/(√2·π·n·d²) in 3D; L_c = 2.78·d/(ν·√(1 − e²)) in 2D
//! ([`critical_length`]). A box shorter than L_c is checked against Haff's τ; in a longer one
//! vortices and clusters grow and the gas must leave the law (`leaves_haff`).

use super::linear_dashpot::{self, LinearImpact};
use super::Reference;
use crate::case::schema::MaterialSpec;
use crate::case::CaseFile;
use engine::contact::normal::calibrate::RestitutionRule;
use engine::contact::normal::{HertzParams, LinearParams};
use engine::contact::NormalModel;

/// The contact value of the pair correlation: Carnahan–Starling (3D) or Henderson (2D).
pub fn contact_value(nu: f64, dimension: u8) -> f64 {
    if dimension == 2 {
        (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2)
    } else {
        (1.0 - 0.5 * nu) / (1.0 - nu).powi(3)
    }
}

/// The Enskog collision frequency per particle [1/s] at temperature T [m²/s²].
pub fn collision_frequency(nu: f64, diameter: f64, temperature: f64, dimension: u8) -> f64 {
    let g = contact_value(nu, dimension);
    let pi = std::f64::consts::PI;
    let c = if dimension == 2 { 8.0 } else { 24.0 };
    c / pi.sqrt() * nu / diameter * g * temperature.sqrt()
}

/// Haff's τ [s].
pub fn cooling_time(nu: f64, diameter: f64, e: f64, t0: f64, dimension: u8) -> f64 {
    let d = f64::from(dimension);
    2.0 * d / ((1.0 - e * e) * collision_frequency(nu, diameter, t0, dimension))
}

/// L_c [m], the shortest periodic box in which the homogeneous cooling state is unstable.
pub fn critical_length(nu: f64, diameter: f64, e: f64, dimension: u8) -> f64 {
    let pi = std::f64::consts::PI;
    let dissipation = (1.0 - e * e).sqrt();
    if dimension == 2 {
        2.0 * pi * pi.sqrt() / 4.0 * diameter / (nu * dissipation)
    } else {
        let n = 6.0 * nu / (pi * diameter.powi(3));
        let mean_free_path = 1.0 / (2f64.sqrt() * pi * n * diameter * diameter);
        2.0 * pi * mean_free_path * (15.0 * pi / 16.0).sqrt() / dissipation
    }
}

/// t_c·ω_E(T₀): the fraction of its time a particle spends in contact at the start.
pub fn contact_fraction(contact_duration: f64, nu: f64, diameter: f64, t0: f64, dim: u8) -> f64 {
    contact_duration * collision_frequency(nu, diameter, t0, dim)
}

/// The gas of a cooling case as the reference sees it: ν, d, T₀, the realised e, and the
/// linear contact's duration.
#[derive(Clone, Copy, Debug)]
pub struct Gas {
    pub solid_fraction: f64,
    pub diameter: f64,
    pub temperature: f64,
    pub restitution: f64,
    pub contact_duration: f64,
    pub dimension: u8,
    /// The shortest periodic length of the box [m].
    pub box_length: f64,
}

impl Gas {
    /// From the case file: a `[gas]` in a fully periodic box, the linear law.
    pub fn of(file: &CaseFile) -> Result<Gas, String> {
        let g = file
            .gas
            .as_ref()
            .ok_or("Haff's law is referenced for a [gas] only")?;
        let p = file.scene.periodic.ok_or("a gas needs [scene.periodic]")?;
        let dimension = file.scene.dimension;
        let length = |a: Option<[f64; 2]>| a.map_or(f64::NAN, |[lo, hi]| hi - lo);
        let pi = std::f64::consts::PI;
        let box_length = if dimension == 2 {
            length(p.x).min(length(p.z))
        } else {
            length(p.x).min(length(p.y)).min(length(p.z))
        };
        let solid_fraction = if dimension == 2 {
            g.count as f64 * pi * g.radius.powi(2) / (length(p.x) * length(p.z))
        } else {
            g.count as f64 * 4.0 / 3.0 * pi * g.radius.powi(3)
                / (length(p.x) * length(p.y) * length(p.z))
        };
        let material = file
            .materials
            .iter()
            .find(|m| m.name == g.material)
            .ok_or("the gas's material is unknown")?;
        let mass = if dimension == 2 {
            material.density * pi * g.radius.powi(2)
        } else {
            material.density * 4.0 / 3.0 * pi * g.radius.powi(3)
        };
        let (restitution, contact_duration) = match file.contact.normal {
            NormalModel::Linear(law) => linear_contact(&law, 0.5 * mass),
            NormalModel::Hertz(law) if dimension == 3 => {
                // A typical impact: V = √(2T₀), the rms relative speed along one axis.
                let speed = (2.0 * g.temperature).sqrt();
                hertz_contact(&law, material, g.radius, 0.5 * mass, speed)?
            }
            other => {
                return Err(format!(
                    "Haff's law is referenced with a constant e: the linear law, or Hertz's \
                     calibrated to a restitution in 3D; not `{}` here",
                    other.name()
                ))
            }
        };
        Ok(Gas {
            solid_fraction,
            diameter: 2.0 * g.radius,
            temperature: g.temperature,
            restitution,
            contact_duration,
            dimension,
            box_length,
        })
    }

    pub fn critical_length(&self) -> f64 {
        critical_length(
            self.solid_fraction,
            self.diameter,
            self.restitution,
            self.dimension,
        )
    }

    pub fn cooling_time(&self) -> f64 {
        cooling_time(
            self.solid_fraction,
            self.diameter,
            self.restitution,
            self.temperature,
            self.dimension,
        )
    }

    pub fn contact_fraction(&self) -> f64 {
        contact_fraction(
            self.contact_duration,
            self.solid_fraction,
            self.diameter,
            self.temperature,
            self.dimension,
        )
    }
}

/// The realised e and the contact duration of the linear law between two particles of reduced
/// mass m*: the calibrated e itself (clamped or not), or the e of its dashpot.
fn linear_contact(law: &LinearParams, reduced_mass: f64) -> (f64, f64) {
    let impact = LinearImpact {
        stiffness: law.stiffness,
        damping: 0.0,
        reduced_mass,
        speed: 1.0,
    };
    let (restitution, damping) = match (law.restitution, law.damping) {
        (Some(e), _) if law.restitution_rule == RestitutionRule::Realised || !law.limit_force => {
            let gamma = if law.limit_force {
                linear_dashpot::clamped_damping_for_restitution(law.stiffness, reduced_mass, e)
            } else {
                linear_dashpot::damping_for_restitution(law.stiffness, reduced_mass, e)
            };
            (e, gamma)
        }
        (Some(e), _) => {
            // The free contact's dashpot, clamped: it rebounds as Schwager & Pöschel say.
            let gamma = linear_dashpot::damping_for_restitution(law.stiffness, reduced_mass, e);
            let i = LinearImpact {
                damping: gamma,
                ..impact
            };
            (i.force_zero_restitution(), gamma)
        }
        (None, gamma) => {
            let i = LinearImpact {
                damping: gamma.unwrap_or(0.0),
                ..impact
            };
            let e = if law.limit_force {
                i.force_zero_restitution()
            } else {
                i.restitution()
            };
            (e, gamma.unwrap_or(0.0))
        }
    };
    let contact = LinearImpact { damping, ..impact };
    let duration = if law.limit_force {
        contact.clamped_contact_duration()
    } else {
        contact.contact_duration()
    };
    (restitution, duration)
}

/// The realised e of Hertz's law calibrated to a restitution (the same at every impact speed:
/// the damping scales with √(m*·S_n), so the impact is self-similar), and the elastic contact's
/// duration at the speed V (the damped one differs by a factor near 1).
fn hertz_contact(
    law: &HertzParams,
    material: &MaterialSpec,
    radius: f64,
    reduced_mass: f64,
    speed: f64,
) -> Result<(f64, f64), String> {
    let e = match law.restitution {
        Some(e) if law.restitution_rule == RestitutionRule::Realised || !law.limit_force => e,
        Some(_) => {
            return Err(
                "Haff's law is referenced for Hertz's law with the realised restitution rule \
                 when the force is clamped"
                    .into(),
            )
        }
        None => 1.0,
    };
    let (Some(young), Some(poisson)) = (material.youngs_modulus, material.poisson_ratio) else {
        return Err("Hertz's law needs the gas material's E and ν".into());
    };
    let impact = super::hertz::HertzImpact {
        effective_modulus: young / (2.0 * (1.0 - poisson * poisson)),
        reduced_radius: 0.5 * radius,
        reduced_mass,
        speed,
    };
    Ok((e, impact.contact_duration()))
}

/// The references of a cooling case: Haff's τ for smooth particles, and the momentum.
/// Friction takes energy from the translation into the spins and dissipates more: Haff's law
/// for smooth spheres then does not apply, and the rough gas is checked across codes only.
pub fn references(file: &CaseFile) -> Result<Vec<Reference>, String> {
    let momentum = Reference {
        quantity: "momentum_balance".into(),
        value: 0.0,
        source: "Σ m·v conserved: pair forces cancel (Newton's third law), no walls".into(),
    };
    let c = &file.contact;
    if c.tangential.is_some() || c.rolling.is_some() || c.torsion.is_some() {
        return Ok(vec![momentum]);
    }
    // Luding's plastic, adhesive law has no constant e (it depends on the impact speed, and
    // particles stick): an agglomerating gas, checked across codes.
    if matches!(c.normal, NormalModel::Luding(_) | NormalModel::Sintering(_)) {
        return Ok(vec![momentum]);
    }
    // Haff's law here is of equal particles; a bidisperse gas has two temperatures (a
    // mixture's cooling is another closed form), checked across codes.
    if file.gas.as_ref().is_some_and(|g| g.ratio() != 1.0) {
        return Ok(vec![momentum]);
    }
    let gas = Gas::of(file)?;
    // An elastic gas keeps its temperature: no τ, no instability.
    if !(gas.restitution < 1.0) {
        return Ok(vec![momentum]);
    }
    let (l, l_c) = (gas.box_length, gas.critical_length());
    if l >= l_c {
        return Ok(vec![
            Reference {
                quantity: "leaves_haff".into(),
                value: 1.0,
                source: format!(
                    "the shear instability: in a box of L = {:.1} d ≥ L_c = {:.1} d vortices and \
                     clusters grow, and T must end more than 10 % above Haff's law (1 if it \
                     does, 0 if not)",
                    l / gas.diameter,
                    l_c / gas.diameter
                ),
            },
            momentum,
        ]);
    }
    Ok(vec![
        Reference {
            quantity: "cooling_time".into(),
            value: gas.cooling_time(),
            source: format!(
                "Haff's law with the Enskog rate (Carnahan–Starling/Henderson g): ν = {:.4}, \
                 e = {:.4}, T₀ = {} m²/s², t_c·ω_E = {:.3}, L = {:.2} L_c",
                gas.solid_fraction,
                gas.restitution,
                gas.temperature,
                gas.contact_fraction(),
                l / l_c
            ),
        },
        momentum,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of `applications.md` §1.2: τ√T₀/d for ν and e, 3D and 2D.
    #[test]
    fn cooling_times_match_the_tabulated_values() {
        for (nu, e, d3, d2) in [
            (0.05, 0.9, 41.0, 86.1),
            (0.05, 0.8, 21.6, 45.4),
            (0.10, 0.9, 17.9, 39.5),
            (0.20, 0.8, 3.50, 8.63),
        ] {
            let t3 = cooling_time(nu, 1.0, e, 1.0, 3);
            let t2 = cooling_time(nu, 1.0, e, 1.0, 2);
            assert!((t3 / d3 - 1.0).abs() < 3e-3, "3D ν = {nu}, e = {e}: {t3}");
            assert!((t2 / d2 - 1.0).abs() < 3e-3, "2D ν = {nu}, e = {e}: {t2}");
        }
        assert!((contact_value(0.1, 3) - 1.303).abs() < 1e-3);
        assert!((contact_value(0.1, 2) - 1.181).abs() < 1e-3);
    }

    /// The critical lengths of applications.md §1.5's table (L_c/d for ν and e).
    #[test]
    fn critical_lengths_match_the_tabulated_values() {
        for (nu, e, d3, d2) in [
            (0.05, 0.9, 58.0, 128.0),
            (0.10, 0.8, 21.0, 46.0),
            (0.02, 0.9, 146.0, 319.0),
        ] {
            let (l3, l2) = (
                critical_length(nu, 1.0, e, 3),
                critical_length(nu, 1.0, e, 2),
            );
            assert!((l3 / d3 - 1.0).abs() < 0.01, "3D ν = {nu}, e = {e}: {l3}");
            assert!((l2 / d2 - 1.0).abs() < 0.01, "2D ν = {nu}, e = {e}: {l2}");
        }
    }

    /// τ = 2D/((1 − e²)ω_E): the per-collision loss (1 − e²)/D of T, twice over for the pair.
    #[test]
    fn the_cooling_time_is_the_collision_count_form() {
        let (nu, d, e, t0) = (0.07, 2e-3, 0.85, 0.3);
        let w = collision_frequency(nu, d, t0, 3);
        let rate = (1.0 - e * e) / 3.0 * w; // d ln T/dt at T₀
                                            // T = T₀/(1 + t/τ)² gives d ln T/dt = −2/τ at t = 0.
        assert!((cooling_time(nu, d, e, t0, 3) - 2.0 / rate).abs() < 1e-12);
    }

    fn case(name: &str, edit: impl Fn(String) -> String) -> CaseFile {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../cases/cooling")
            .join(name);
        toml::from_str(&edit(std::fs::read_to_string(path).unwrap())).unwrap()
    }

    fn quantities(file: &CaseFile) -> Vec<String> {
        references(file)
            .unwrap()
            .into_iter()
            .map(|r| r.quantity)
            .collect()
    }

    /// Which check a gas gets: Haff's τ below L_c (the same for Hertz's law at the same e),
    /// leaving the law beyond it, and none for an elastic or a rough gas.
    #[test]
    fn each_gas_gets_the_check_that_applies_to_it() {
        let smooth = case("haff-3d.toml", |s| s);
        assert_eq!(quantities(&smooth), ["cooling_time", "momentum_balance"]);
        let tau = references(&smooth).unwrap()[0].value;
        let nu = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * 5e-4f64.powi(3) / 0.0276f64.powi(3);
        assert!((tau - cooling_time(nu, 1e-3, 0.9, 1.0, 3)).abs() < 1e-15);
        let hertz = case("haff-3d.toml", |s| {
            s.replace(
                "density = 2000.0",
                "density = 2000.0\nyoungs_modulus = 1e9\npoisson_ratio = 0.3",
            )
            .replace("model = \"linear\"\nstiffness = 3.0e4", "model = \"hertz\"")
        });
        assert_eq!(references(&hertz).unwrap()[0].value, tau);
        let elastic = case("haff-3d.toml", |s| {
            s.replace("restitution = 0.9", "restitution = 1.0")
        });
        assert_eq!(quantities(&elastic), ["momentum_balance"]);
        assert_eq!(
            quantities(&case("haff-rough-3d.toml", |s| s)),
            ["momentum_balance"]
        );
        assert_eq!(
            quantities(&case("clustering-2d.toml", |s| s)),
            ["leaves_haff", "momentum_balance"]
        );
    }
}
