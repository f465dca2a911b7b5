//! The bodies and tables each kind of case needs: two bodies for a collision, one sphere on a
//! plane or a mesh for a motion case, a `[loop]` path only in a loop case, and so on.

use crate::case::load::{Case, CaseError};
use crate::case::schema::CaseKind;
use engine::state::ParticleState;
use engine::wall::Wall;

/// The bodies and tables each kind of case needs.
pub(super) fn check_kind(
    case: &Case,
    particles: &ParticleState,
    walls: &[Wall],
    meshes: usize,
) -> Result<(), CaseError> {
    let f = &case.file;
    let path = &case.path;
    let bodies = (particles.len(), walls.len());
    // A motion case runs on a plane or on a mesh; the other one-particle kinds on planes.
    if meshes > 0 && matches!(f.case.kind, CaseKind::Collision | CaseKind::Loop) {
        return Err(CaseError::new(
            path,
            "mesh",
            format!(
                "a {} case measures against one plane wall; meshes run in motion and bulk cases",
                f.case.kind.as_str()
            ),
        ));
    }
    let bodies = match f.case.kind {
        CaseKind::Motion => (bodies.0, bodies.1 + meshes),
        _ => bodies,
    };
    let bodies_ok = match f.case.kind {
        CaseKind::Collision => bodies == (2, 0) || bodies == (1, 1),
        CaseKind::Loop => bodies == (2, 0),
        CaseKind::Motion => bodies == (1, 1),
        CaseKind::Bulk | CaseKind::Biaxial | CaseKind::Cyclic | CaseKind::Staged => true,
        CaseKind::Cooling | CaseKind::Agglomeration => bodies.1 == 0,
        CaseKind::Silo | CaseKind::Pile => true,
    };
    if !bodies_ok {
        let expected = match f.case.kind {
            CaseKind::Collision => "two particles, or one particle and one wall",
            CaseKind::Loop => "two particles and no wall",
            CaseKind::Cooling | CaseKind::Agglomeration => {
                "particles and no wall (a gas in a periodic box)"
            }
            _ => "one particle and one wall (a plane or a mesh)",
        };
        return Err(CaseError::new(
            path,
            "case.kind",
            format!(
                "a {} case needs {expected}; got {} particles and {} walls",
                f.case.kind.as_str(),
                bodies.0,
                bodies.1
            ),
        ));
    }
    match (f.case.kind, &f.overlap_loop, &f.motion) {
        (CaseKind::Loop, None, _) => {
            return Err(CaseError::new(
                path,
                "loop",
                "a loop case needs a [loop] path",
            ))
        }
        (CaseKind::Motion, _, None) => {
            return Err(CaseError::new(
                path,
                "motion",
                "a motion case needs [motion] expect",
            ))
        }
        (k, Some(_), _) if k != CaseKind::Loop => {
            return Err(CaseError::new(
                path,
                "loop",
                "only a loop case takes a [loop] path",
            ))
        }
        (k, _, Some(_)) if k != CaseKind::Motion => {
            return Err(CaseError::new(
                path,
                "motion",
                "only a motion case takes [motion]",
            ))
        }
        _ => {}
    }
    match (f.case.kind, &f.pile) {
        (CaseKind::Pile, None) => {
            return Err(CaseError::new(
                path,
                "pile",
                "a pile case needs a [pile] table (width, height, diameter, tip, length, speed)",
            ))
        }
        (k, Some(_)) if k != CaseKind::Pile => {
            return Err(CaseError::new(
                path,
                "pile",
                "only a pile case takes [pile]",
            ))
        }
        _ => {}
    }
    match (f.case.kind, &f.silo) {
        (CaseKind::Silo, None) => {
            return Err(CaseError::new(
                path,
                "silo",
                "a silo case needs a [silo] table (width, height, orifice)",
            ))
        }
        (k, Some(_)) if k != CaseKind::Silo => {
            return Err(CaseError::new(
                path,
                "silo",
                "only a silo case takes [silo]",
            ))
        }
        (_, Some(s)) => {
            // An orifice no wider than a particle lets nothing through: refused, not run.
            let widest = particles.radius.iter().fold(0.0f64, |a, r| a.max(2.0 * r));
            if s.orifice > 0.0 && s.orifice <= widest {
                return Err(CaseError::new(
                    path,
                    "silo.orifice",
                    format!(
                        "an orifice of {:?} m is no wider than the largest particle (diameter {widest:?} m): nothing can flow; expected a diameter above it (Beverloo's law needs D > k·d, k ≈ 1.5)",
                        s.orifice
                    ),
                ));
            }
        }
        _ => {}
    }
    if let Some(l) = &f.overlap_loop {
        if l.path.len() < 2 {
            return Err(CaseError::new(
                path,
                "loop.path",
                "expected at least two [t, δ] points",
            ));
        }
        for (k, w) in l.path.windows(2).enumerate() {
            if !(w[1][0] > w[0][0]) || w.iter().any(|p| !p[1].is_finite()) {
                return Err(CaseError::new(
                    path,
                    format!("loop.path[{}]", k + 1),
                    "expected finite points with strictly increasing times",
                ));
            }
        }
    }

    Ok(())
}
