//! Verdicts: measured quantities against their references, and each code against the engine.
//!
//! - here: a summary's quantities against the case's references ([`against_references`]), with
//!   the tolerance of the case's `[verify]` table or the default by kind and law
//!   ([`default_tolerance`]);
//! - [`cross`]: an external code's summary and curves against the engine's.

pub mod cross;

use crate::case::{Case, CaseKind};
use crate::outcome::Check;
use crate::reference::Reference;

/// The default relative tolerance of a quantity, by kind and normal law. A case may override it
/// in its `[verify]` table.
pub fn default_tolerance(kind: CaseKind, model: &str, quantity: &str) -> f64 {
    match (kind, model, quantity) {
        (CaseKind::Collision, _, "restitution") => 1e-3,
        (CaseKind::Collision, "linear", "contact_duration") => 1e-3,
        (CaseKind::Collision, "linear", "force_duration") => 2e-3,
        (CaseKind::Collision, _, "kinetic_energy_ratio") => 2e-3,
        (CaseKind::Collision, _, _) => 5e-3,
        (CaseKind::Bulk, _, "momentum_balance") => 1e-9,
        (CaseKind::Bulk, _, _) => 1e-3,
        (CaseKind::Loop, _, _) => 1e-12,
        (CaseKind::Motion, _, _) => 5e-3,
        (CaseKind::Biaxial, _, _) => 1e-2,
        (CaseKind::Cyclic, _, _) => 1e-2,
        (CaseKind::Staged, _, _) => 1e-2,
        // Haff's law from the Enskog rate holds to 1–2 % in a dilute gas of short contacts
        // (applications.md §1.3); a gas of 1000 spheres adds its own noise.
        (CaseKind::Cooling, _, "cooling_time") => 3e-2,
        (CaseKind::Cooling, _, "momentum_balance") => 1e-12,
        // A yes-or-no: 1 for a gas that leaves Haff's law, 0 for one that does not.
        (CaseKind::Cooling, _, "leaves_haff") => 0.0,
        (CaseKind::Cooling, _, _) => 1e-2,
        (CaseKind::Agglomeration, _, "momentum_balance") => 1e-12,
        (CaseKind::Agglomeration, _, _) => 1e-2,
        // Beverloo's C and k spread over 0.55–0.65 and 1–2: a case sets its band at its D/d.
        (CaseKind::Silo, _, _) => 0.3,
        // 1 − R² of the force's straight line: 0.02 is R² ≥ 0.98 (applications.md §4.1).
        (CaseKind::Pile, _, _) => 0.02,
    }
}

/// Checks the measured values against the references they have.
pub fn against_references(
    case: &Case,
    refs: &[Reference],
    measured: impl Fn(&str) -> Option<f64>,
) -> Vec<Check> {
    let f = &case.file;
    refs.iter()
        .filter_map(|r| {
            let m = measured(&r.quantity)?;
            let tolerance = f.verify.get(&r.quantity).copied().unwrap_or_else(|| {
                default_tolerance(f.case.kind, f.contact.normal.name(), &r.quantity)
            });
            Some(Check::new(&r.quantity, r.value, m, tolerance, &r.source))
        })
        .collect()
}
