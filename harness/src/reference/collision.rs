//! The references of a two-body collision case, chosen from its normal law.
//!
//! | law | restitution, durations, δ_max, F_max |
//! |---|---|
//! | linear, free | closed form, contact ends at δ = 0 (§4.1) |
//! | linear, `limit_force` | closed form, contact ends at f_n = 0 (Schwager & Pöschel) |
//! | Hertz, elastic | Johnson's closed form (§1) |
//! | Hertz, damped | fine RK4 solution of the same law ([`super::ode`]) |
//! | Luding, undamped | the four-phase closed form of [`super::luding`] |
//!
//! The kinetic-energy ratio after/before is e² for these central impacts without rotation.
//! Masses, radii and moduli are recomputed here from the case file, not taken from the engine.

use super::hertz::HertzImpact;
use super::linear_dashpot::{damping_for_restitution, LinearImpact};
use super::luding;
use super::ode;
use super::Reference;
use crate::case::schema::CaseFile;
use engine::contact::normal::{HertzParams, LinearParams};
use engine::contact::NormalModel;
use engine::Vec3;

/// The two bodies' reduced quantities and approach speed, from the case file.
#[derive(Clone, Copy, Debug)]
pub struct Pair {
    pub reduced_mass: f64,
    pub reduced_radius: f64,
    /// E* [Pa] when both bodies have elastic constants (or the wall is rigid).
    pub effective_modulus: Option<f64>,
    /// Normal approach speed V [m/s].
    pub speed: f64,
}

/// Resolves the pair of a collision case.
pub fn pair(file: &CaseFile) -> Result<Pair, String> {
    let material = |name: &str| {
        file.materials
            .iter()
            .find(|m| m.name == name)
            .ok_or_else(|| format!("unknown material `{name}`"))
    };
    let compliance = |name: &str| -> Result<Option<f64>, String> {
        let m = material(name)?;
        Ok(match (m.youngs_modulus, m.poisson_ratio) {
            (Some(e), Some(nu)) => Some((1.0 - nu * nu) / e),
            _ => None,
        })
    };
    let mass = |p: &crate::case::schema::ParticleSpec| -> Result<f64, String> {
        Ok(material(&p.material)?.density * 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3))
    };
    match (file.particles.as_slice(), file.walls.as_slice()) {
        ([a, b], []) => {
            let (ma, mb) = (mass(a)?, mass(b)?);
            let n = (Vec3::from(b.position) - Vec3::from(a.position)).normalize();
            let speed = (Vec3::from(a.velocity) - Vec3::from(b.velocity)).dot(&n);
            let modulus = match (compliance(&a.material)?, compliance(&b.material)?) {
                (Some(ca), Some(cb)) => Some(1.0 / (ca + cb)),
                _ => None,
            };
            Ok(Pair {
                reduced_mass: ma * mb / (ma + mb),
                reduced_radius: a.radius * b.radius / (a.radius + b.radius),
                effective_modulus: modulus,
                speed,
            })
        }
        ([a], [w]) => {
            let n = Vec3::from(w.normal).normalize();
            let wall_compliance = match &w.material {
                None => Some(0.0),
                Some(name) => compliance(name)?,
            };
            let modulus = match (compliance(&a.material)?, wall_compliance) {
                (Some(ca), Some(cw)) => Some(1.0 / (ca + cw)),
                _ => None,
            };
            Ok(Pair {
                reduced_mass: mass(a)?,
                reduced_radius: a.radius,
                effective_modulus: modulus,
                speed: -Vec3::from(a.velocity).dot(&n),
            })
        }
        _ => Err("a collision needs two particles, or one particle and one wall".into()),
    }
}

fn reference(quantity: &str, value: f64, source: &str) -> Reference {
    Reference {
        quantity: quantity.into(),
        value,
        source: source.into(),
    }
}

/// Whether the impact is central: no relative velocity across the normal, no spin. Only then
/// is the kinetic-energy ratio e².
fn central(file: &CaseFile) -> bool {
    let spin = file
        .particles
        .iter()
        .any(|p| Vec3::from(p.angular_velocity).norm() > 0.0);
    let normal = match (file.particles.as_slice(), file.walls.as_slice()) {
        ([a, b], []) => (Vec3::from(b.position) - Vec3::from(a.position)).normalize(),
        (_, [w]) => Vec3::from(w.normal).normalize(),
        _ => return false,
    };
    let v = match file.particles.as_slice() {
        [a, b] => Vec3::from(a.velocity) - Vec3::from(b.velocity),
        [a] => Vec3::from(a.velocity),
        _ => return false,
    };
    let across = (v - v.dot(&normal) * normal).norm();
    !spin && across <= 1e-12 * v.norm()
}

/// The references of a collision case.
pub fn references(file: &CaseFile) -> Result<Vec<Reference>, String> {
    let p = pair(file)?;
    if !(p.speed > 0.0) {
        return Err("the bodies do not approach each other".into());
    }
    let mut refs = references_of_law(file, &p)?;
    if !central(file) {
        refs.retain(|r| r.quantity != "kinetic_energy_ratio");
    }
    Ok(refs)
}

fn references_of_law(file: &CaseFile, p: &Pair) -> Result<Vec<Reference>, String> {
    let p = *p;
    let mut refs = Vec::new();
    match &file.contact.normal {
        NormalModel::Linear(LinearParams {
            stiffness,
            damping,
            restitution,
            limit_force,
        }) => {
            let gamma = match (damping, restitution) {
                (Some(g), _) => *g,
                (None, Some(e)) => damping_for_restitution(*stiffness, p.reduced_mass, *e),
                (None, None) => 0.0,
            };
            let c = LinearImpact {
                stiffness: *stiffness,
                damping: gamma,
                reduced_mass: p.reduced_mass,
                speed: p.speed,
            };
            if !c.underdamped() {
                return Err("overdamped linear contact: no closed-form reference".into());
            }
            let (e, tc, src) = if *limit_force {
                (
                    c.force_zero_restitution(),
                    c.clamped_contact_duration(),
                    "closed form, contact ends at f_n = 0 (Schwager & Pöschel 2007)",
                )
            } else {
                (
                    c.restitution(),
                    c.contact_duration(),
                    "closed form e = exp(−β·π/ω), t_c = π/ω",
                )
            };
            refs.push(reference("restitution", e, src));
            refs.push(reference("contact_duration", tc, src));
            refs.push(reference(
                "force_duration",
                c.force_zero_time(),
                "closed form, first zero of f_n (Schwager & Pöschel 2007)",
            ));
            refs.push(reference(
                "max_overlap",
                c.max_overlap(),
                "closed form δ(t) = (V/ω)·e^{−βt}·sin ωt",
            ));
            refs.push(reference(
                "max_normal_force",
                c.max_force(),
                "closed form f_n(t) = k·δ + γ·δ̇",
            ));
            refs.push(reference(
                "kinetic_energy_ratio",
                e * e,
                "e² (central impact)",
            ));
        }
        NormalModel::Luding(law) => {
            if law.damping != 0.0 {
                return Err("no closed form for a damped Luding collision".into());
            }
            let i = luding::impact(law, p.reduced_mass, p.reduced_radius, p.speed);
            let src = "closed form, Luding's law without viscosity (loading, unloading, tension)";
            refs.push(reference("restitution", i.restitution, src));
            refs.push(reference("max_overlap", i.max_overlap, src));
            refs.push(reference("max_normal_force", i.max_force, src));
            if !i.sticks {
                refs.push(reference("force_duration", i.force_duration, src));
                refs.push(reference(
                    "kinetic_energy_ratio",
                    i.restitution.powi(2),
                    src,
                ));
            }
            if let Some(tc) = i.contact_duration {
                refs.push(reference("contact_duration", tc, src));
            }
        }
        NormalModel::Hertz(HertzParams {
            restitution,
            limit_force,
        }) => {
            let e_star = p
                .effective_modulus
                .ok_or("the Hertz law needs Young's modulus and Poisson ratio")?;
            let h = HertzImpact {
                effective_modulus: e_star,
                reduced_radius: p.reduced_radius,
                reduced_mass: p.reduced_mass,
                speed: p.speed,
            };
            match restitution {
                None | Some(1.0) => {
                    let src = "Hertz elastic impact, closed form (Johnson 1985)";
                    refs.push(reference("restitution", 1.0, src));
                    refs.push(reference("contact_duration", h.contact_duration(), src));
                    refs.push(reference("force_duration", h.contact_duration(), src));
                    refs.push(reference("max_overlap", h.max_overlap(), src));
                    refs.push(reference("max_normal_force", h.max_force(), src));
                    refs.push(reference("kinetic_energy_ratio", 1.0, src));
                }
                Some(e) => {
                    let l = e.ln();
                    let beta = l / (l * l + std::f64::consts::PI.powi(2)).sqrt();
                    let c = -2.0 * (5.0f64 / 6.0).sqrt() * beta;
                    let k = h.stiffness();
                    let m = p.reduced_mass;
                    let r = p.reduced_radius;
                    let law = |d: f64, u: f64| {
                        let sn = 2.0 * e_star * (r * d).sqrt();
                        k * d.powf(1.5) + c * (sn * m).sqrt() * u
                    };
                    let s =
                        ode::solve(m, p.speed, law, *limit_force, h.contact_duration(), 400_000);
                    let src = "RK4 solution of the damped Hertz law, 4e5 steps per t_c";
                    refs.push(reference("restitution", s.restitution, src));
                    refs.push(reference("contact_duration", s.contact_duration, src));
                    refs.push(reference("force_duration", s.force_duration, src));
                    refs.push(reference("max_overlap", s.max_overlap, src));
                    refs.push(reference("max_normal_force", s.max_force, src));
                    refs.push(reference(
                        "kinetic_energy_ratio",
                        s.restitution * s.restitution,
                        src,
                    ));
                }
            }
        }
        other => return Err(format!("no closed form for the {} law", other.name())),
    }
    Ok(refs)
}
