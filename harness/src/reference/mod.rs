//! Closed-form and high-accuracy references for the measured quantities.
//!
//! These are written independently of the engine: they share no law code with it (only the
//! parameter structs a case file gives), so a mistake in a law shows up as a disagreement.
//!
//! - [`linear_dashpot`]: the damped linear oscillator, with the contact ending at δ = 0 or at
//!   f_n = 0 (Schwager & Pöschel 2007).
//! - [`hertz`]: Hertz's elastic impact (Johnson 1985).
//! - [`ode`]: a fine RK4 solution of a two-body normal-force ODE, for laws without a closed form
//!   (damped Hertz).
//! - [`luding`]: Luding's piecewise law and its plastic and adhesive collisions.
//! - [`loops`]: a loop case's law along its overlap path.
//! - [`sintering`]: the sintering law's stiffness in time (closed form, RK4 on its ODE).
//! - [`motion`]: a sphere sliding, rolling and spinning on a wall.
//! - [`haff`]: Haff's law for a cooling gas, with the Enskog collision rate.
//! - [`collision`]: the references of a collision case, chosen from its law.
//!
//! [`of_case`] gives the references of any case, by its kind.

pub mod beverloo;
pub mod collision;
pub mod gamma;
pub mod haff;
pub mod hertz;
pub mod linear_dashpot;
pub mod loops;
pub mod luding;
pub mod motion;
pub mod ode;
pub mod sintering;
pub mod sticking;

/// The unit normal of a `[[wall]]` pointing at a sphere centred at `x`, from the case's own
/// fields (not the engine's shapes): a plane's normal; for a rectangle and a cylinder, the
/// direction from the surface point nearest to x (the rectangle's in-plane coordinates clamped
/// to its half-sides; the cylinder's axial coordinate clamped to its span, at its radius).
pub(crate) fn wall_normal(
    w: &crate::case::schema::WallSpec,
    x: engine::Vec3,
) -> Result<engine::Vec3, String> {
    use crate::case::schema::WallShapeKind;
    use engine::Vec3;
    let missing = |what: &str| format!("wall `{}` has no {what}", w.name);
    let unit = |v: Option<[f64; 3]>, what: &str| {
        v.map(|v| Vec3::from(v).normalize())
            .ok_or_else(|| missing(what))
    };
    let towards = |q: Vec3| {
        let d = x - q;
        if d.norm() > 0.0 {
            Ok(d.normalize())
        } else {
            Err(format!("the sphere's centre is on wall `{}`", w.name))
        }
    };
    if w.shape == WallShapeKind::Plane {
        return unit(w.normal, "normal");
    }
    let p = Vec3::from(w.point.ok_or_else(|| missing("point"))?);
    let r = x - p;
    match w.shape {
        WallShapeKind::Rectangle => {
            let n = unit(w.normal, "normal")?;
            let e = unit(w.edge, "edge")?;
            let u = (e - n * e.dot(&n)).normalize();
            let v = n.cross(&u);
            let size = w.size.ok_or_else(|| missing("size"))?;
            let su = r.dot(&u).clamp(-size[0] / 2.0, size[0] / 2.0);
            let sv = r.dot(&v).clamp(-size[1] / 2.0, size[1] / 2.0);
            towards(p + u * su + v * sv)
        }
        _ => {
            let a = unit(w.axis, "axis")?;
            let radius = w.radius.ok_or_else(|| missing("radius"))?;
            let s = r.dot(&a);
            let radial = r - a * s;
            if radial.norm() == 0.0 {
                return Err(format!("the sphere is on the axis of wall `{}`", w.name));
            }
            let span = w.span.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
            towards(p + a * s.clamp(span[0], span[1]) + radial.normalize() * radius)
        }
    }
}

/// A reference value and where it comes from.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Reference {
    pub quantity: String,
    pub value: f64,
    pub source: String,
}

/// The references of a case, by kind.
pub fn of_case(case: &crate::case::Case) -> Result<Vec<Reference>, String> {
    use crate::case::CaseKind;
    let reference = |quantity: &str, source: &str| Reference {
        quantity: quantity.into(),
        value: 0.0,
        source: source.into(),
    };
    match case.file.case.kind {
        CaseKind::Collision => collision::references(&case.file),
        CaseKind::Bulk => {
            let mut refs = vec![reference(
                "momentum_balance",
                "ΔP = ∫(M·g + F_walls) dt: pair forces cancel (Newton's third law)",
            )];
            // Only a conservative case asks for energy conservation, by naming its tolerance.
            if case.file.verify.contains_key("energy_drift_per_step") {
                refs.push(reference(
                    "energy_drift_per_step",
                    "energy conservation of an elastic, frictionless scene",
                ));
            }
            // A soak asks that the heap stop growing.
            if case.file.verify.contains_key("heap_growth") {
                refs.push(reference(
                    "heap_growth",
                    "no allocation per step: the heap at the end against the heap at a tenth of \
                     the run",
                ));
            }
            Ok(refs)
        }
        CaseKind::Loop => Ok(vec![reference(
            "loop_force_error",
            "the case's law evaluated independently along the same path (Luding's in clamp form)",
        )]),
        CaseKind::Motion => motion::references(case),
        CaseKind::Cooling => haff::references(&case.file),
        CaseKind::Silo => beverloo::references(case),
        CaseKind::Pile => Ok(vec![reference(
            "force_linearity",
            "a linear rise of the resistance with depth past the transient (Kang et al. 2018, \
             Brzinski, Mayor & Durian 2013): 1 − R² of F = F₀ + K·z over z ≥ fit_from",
        )]),
        CaseKind::Agglomeration => sticking::references(&case.file),
        CaseKind::Biaxial | CaseKind::Cyclic => Ok(vec![
            reference(
                "lateral_pressure",
                "the stress-controlled wall's mean force balance: ⟨σ_l⟩ = p, as |⟨σ_l⟩/p − 1|",
            ),
            reference(
                "wall_stress_balance",
                "quasi-static equilibrium: the contact stress (1/V)Σf⊗l equals the wall \
                 stresses F/A, as max |σ_c − σ_wall|/p",
            ),
        ]),
        CaseKind::Staged => Ok(vec![
            reference(
                "pressure_held",
                "each stress-controlled wall's force balance where its pressure holds: \
                 σ_wall = p, as the largest |⟨σ_wall⟩/p − 1| over a stage's rows after its ramp",
            ),
            reference(
                "wall_stress_balance",
                "quasi-static equilibrium, stage by stage: the contact stress \
                 (1/V)Σf⊗l equals the wall stresses F/A, as the largest |⟨σ_c − σ_wall⟩| over \
                 a stage's rows, relative to the stage's largest wall stress",
            ),
        ]),
    }
}
