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
//!
//! **Gross sliding** ([`gross_sliding`]): a sphere that hits a rigid wall obliquely, without
//! spin, with a tangential speed large enough that its contact point slides throughout, gets
//! the tangential impulse μ·J_n, J_n = m(1 + e)·V (rigid-body impulse relations; Maw, Barber &
//! Fawcett 1976; Chung & Ooi 2011, test 6). The spin comes from the torque arm r − δ/2:
//! I·ω = μ·(r·J_n − ½∫δ·f_n dt), and for the elastic Hertz law ∫δ·f_n dt = m∫δ̇² dt =
//! 2m·V·δ_max·(2/5)·B(2/5, 3/2) (energy: δ̇² = V²(1 − (δ/δ_max)^{5/2})).
//! Masses, radii and moduli are recomputed here from the case file, not taken from the engine.

use super::hertz::HertzImpact;
use super::linear_dashpot::{
    clamped_damping_for_restitution, damping_for_restitution, LinearImpact,
};
use super::luding;
use super::ode;
use super::Reference;
use crate::case::schema::CaseFile;
use engine::contact::normal::calibrate::RestitutionRule;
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
            let n = separation(file, a, b).normalize();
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
            let n = super::wall_normal(w, Vec3::from(a.position))?;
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
                // R* = r, or r/2 where the case takes YADE's wall convention.
                reduced_radius: a.radius * file.scene.wall_reduced_radius.factor(),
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
        ([a, b], []) => separation(file, a, b).normalize(),
        ([a], [w]) => match super::wall_normal(w, Vec3::from(a.position)) {
            Ok(n) => n,
            Err(_) => return false,
        },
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
    if file.walls.is_empty() && !central(file) {
        // Two spheres that meet off-centre slide past each other: the line of centres turns
        // during the contact, so the central-impact closed forms do not hold (measured for
        // mindlin/oblique-spheres-60-force: e 1.3 % below 1 in all four codes alike). What
        // holds is the balance of angular momentum; the rest is checked against other codes.
        return Ok(vec![reference(
            "angular_momentum_balance",
            0.0,
            "conservation of angular momentum: a contact's torques balance the moment of its force",
        )]);
    }
    let mut refs = references_of_law(file, &p)?;
    if !central(file) {
        refs.retain(|r| r.quantity != "kinetic_energy_ratio");
    }
    refs.extend(gross_sliding(file, &p));
    Ok(refs)
}

/// The tangential speed and spin after a gross-sliding impact of an elastic Hertz sphere on a
/// rigid wall (see the module docs); nothing for any other case, or when the contact point
/// would stop sliding: that needs v_t > (1 + 1/β)·μ·(1 + e)·V with β = I/(m·r²) = 2/5.
pub fn gross_sliding(file: &CaseFile, p: &Pair) -> Vec<Reference> {
    let ([a], [w]) = (file.particles.as_slice(), file.walls.as_slice()) else {
        return Vec::new();
    };
    let elastic = matches!(
        file.contact.normal,
        NormalModel::Hertz(HertzParams {
            restitution: None | Some(1.0),
            ..
        })
    );
    let mu = match (file.contact.sliding(), file.contact.mindlin()) {
        (Some(t), _) if t.mu_dynamic() == t.mu_static => t.mu_static,
        (_, Some(m)) if m.mu_dynamic() == m.mu_static => m.mu_static,
        _ => return Vec::new(),
    };
    let (Some(e_star), true) = (p.effective_modulus, elastic) else {
        return Vec::new();
    };
    if w.material.is_some() || Vec3::from(a.angular_velocity) != Vec3::zeros() {
        return Vec::new();
    }
    let Ok(n) = super::wall_normal(w, Vec3::from(a.position)) else {
        return Vec::new();
    };
    let v = Vec3::from(a.velocity);
    let v_t = (v - v.dot(&n) * n).norm();
    let speed = p.speed;
    let impulse_speed = mu * 2.0 * speed;
    if v_t <= 3.5 * impulse_speed {
        return Vec::new();
    }
    let h = HertzImpact {
        effective_modulus: e_star,
        reduced_radius: p.reduced_radius,
        reduced_mass: p.reduced_mass,
        speed,
    };
    let r = a.radius;
    let b = super::gamma::beta(0.4, 1.5);
    let spin = mu * speed * (5.0 * r - b * h.max_overlap()) / (r * r);
    let src = "gross sliding: tangential impulse μ·J_n, torque arm r − δ/2 (Hertz δ(t) by energy)";
    vec![
        reference("tangential_speed_after", v_t - impulse_speed, src),
        reference("spin_after", spin, src),
    ]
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
            restitution_rule,
        }) => {
            let realised = *restitution_rule == RestitutionRule::Realised;
            let gamma = match (damping, restitution) {
                (Some(g), _) => *g,
                (None, Some(e)) if *limit_force && realised => {
                    clamped_damping_for_restitution(*stiffness, p.reduced_mass, *e)
                }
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
            restitution_rule,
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
                    let k = h.stiffness();
                    let m = p.reduced_mass;
                    let r = p.reduced_radius;
                    let solve = |c: f64, steps: usize| {
                        let law = |d: f64, u: f64| {
                            let sn = 2.0 * e_star * (r * d).sqrt();
                            k * d.powf(1.5) + c * (sn * m).sqrt() * u
                        };
                        ode::solve(m, p.speed, law, *limit_force, h.contact_duration(), steps)
                    };
                    // LIGGGHTS's factor, exact without the clamp; with it, the factor whose
                    // solution rebounds at e, by bisection on coarser solutions.
                    let mut c = super::hertz::liggghts_damping_factor(*e);
                    if *limit_force && *restitution_rule == RestitutionRule::Realised {
                        let (mut lo, mut hi) = (c, 4.0 * c);
                        for _ in 0..40 {
                            let mid = 0.5 * (lo + hi);
                            if solve(mid, 40_000).restitution > *e {
                                lo = mid;
                            } else {
                                hi = mid;
                            }
                        }
                        c = 0.5 * (lo + hi);
                    }
                    let s = solve(c, 400_000);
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
/// x_b − x_a of two particles of the file, through the nearest image along the axes of
/// `[scene.periodic]` (written here again, apart from the engine's).
fn separation(
    file: &CaseFile,
    a: &crate::case::schema::ParticleSpec,
    b: &crate::case::schema::ParticleSpec,
) -> Vec3 {
    let mut d = Vec3::from(b.position) - Vec3::from(a.position);
    if let Some(p) = file.scene.periodic {
        for (k, axis) in p.axes().into_iter().enumerate() {
            if let Some([lo, hi]) = axis {
                let l = hi - lo;
                d[k] -= l * (d[k] / l).round();
            }
        }
    }
    d
}
