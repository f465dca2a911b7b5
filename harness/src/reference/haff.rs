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

use super::Reference;
use crate::case::CaseFile;
use engine::contact::normal::calibrate::RestitutionRule;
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
        let solid_fraction = if dimension == 2 {
            g.count as f64 * pi * g.radius.powi(2) / (length(p.x) * length(p.z))
        } else {
            g.count as f64 * 4.0 / 3.0 * pi * g.radius.powi(3)
                / (length(p.x) * length(p.y) * length(p.z))
        };
        let NormalModel::Linear(law) = file.contact.normal else {
            return Err(format!(
                "Haff's law is referenced with the linear law's constant e, not `{}`",
                file.contact.normal.name()
            ));
        };
        let density = file
            .materials
            .iter()
            .find(|m| m.name == g.material)
            .ok_or("the gas's material is unknown")?
            .density;
        let mass = if dimension == 2 {
            density * pi * g.radius.powi(2)
        } else {
            density * 4.0 / 3.0 * pi * g.radius.powi(3)
        };
        let impact = super::linear_dashpot::LinearImpact {
            stiffness: law.stiffness,
            damping: 0.0,
            reduced_mass: 0.5 * mass,
            speed: 1.0,
        };
        let (restitution, damping) = match (law.restitution, law.damping) {
            (Some(e), _)
                if law.restitution_rule == RestitutionRule::Realised || !law.limit_force =>
            {
                let gamma = if law.limit_force {
                    super::linear_dashpot::clamped_damping_for_restitution(
                        law.stiffness,
                        0.5 * mass,
                        e,
                    )
                } else {
                    super::linear_dashpot::damping_for_restitution(law.stiffness, 0.5 * mass, e)
                };
                (e, gamma)
            }
            (Some(e), _) => {
                // The free contact's dashpot, clamped: it rebounds as Schwager & Pöschel say.
                let gamma =
                    super::linear_dashpot::damping_for_restitution(law.stiffness, 0.5 * mass, e);
                let i = super::linear_dashpot::LinearImpact {
                    damping: gamma,
                    ..impact
                };
                (i.force_zero_restitution(), gamma)
            }
            (None, gamma) => {
                let i = super::linear_dashpot::LinearImpact {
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
        let contact = super::linear_dashpot::LinearImpact { damping, ..impact };
        let contact_duration = if law.limit_force {
            contact.clamped_contact_duration()
        } else {
            contact.contact_duration()
        };
        Ok(Gas {
            solid_fraction,
            diameter: 2.0 * g.radius,
            temperature: g.temperature,
            restitution,
            contact_duration,
            dimension,
        })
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

/// The references of a cooling case.
pub fn references(file: &CaseFile) -> Result<Vec<Reference>, String> {
    let gas = Gas::of(file)?;
    Ok(vec![
        Reference {
            quantity: "cooling_time".into(),
            value: gas.cooling_time(),
            source: format!(
                "Haff's law with the Enskog rate (Carnahan–Starling/Henderson g): ν = {:.4}, \
                 e = {:.4}, T₀ = {} m²/s², t_c·ω_E = {:.3}",
                gas.solid_fraction,
                gas.restitution,
                gas.temperature,
                gas.contact_fraction()
            ),
        },
        Reference {
            quantity: "momentum_balance".into(),
            value: 0.0,
            source: "Σ m·v conserved: pair forces cancel (Newton's third law), no walls".into(),
        },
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

    /// τ = 2D/((1 − e²)ω_E): the per-collision loss (1 − e²)/D of T, twice over for the pair.
    #[test]
    fn the_cooling_time_is_the_collision_count_form() {
        let (nu, d, e, t0) = (0.07, 2e-3, 0.85, 0.3);
        let w = collision_frequency(nu, d, t0, 3);
        let rate = (1.0 - e * e) / 3.0 * w; // d ln T/dt at T₀
                                            // T = T₀/(1 + t/τ)² gives d ln T/dt = −2/τ at t = 0.
        assert!((cooling_time(nu, d, e, t0, 3) - 2.0 / rate).abs() < 1e-12);
    }
}
