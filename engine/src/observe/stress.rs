//! The stress tensor of a packing from its contacts, and its coordination number.
//!
//! σ = −(1/V) Σ_c f_c ⊗ l_c, compression positive (Luding, "Micro–macro transition for
//! anisotropic, frictional granular packings", IJSS 41 (2004) 5821, eq. 5, with the sign of soil
//! mechanics). For a particle pair, f is the force on the first particle a and l = x_b − x_a the
//! branch vector (through the nearest image in a periodic box); for a wall contact, f is the
//! force on the particle and l = (r − δ)·n the vector from its centre to the wall plane, so that
//! in static equilibrium the sum over all contacts equals the boundary average: a box side of
//! area A carrying the force F gives σ = F/A.
//! The kinetic (Reynolds) part Σ m v ⊗ v is left out: it vanishes in the quasi-static limit.

use super::{Body, StepView};
use nalgebra::Matrix3;

/// σ [Pa] of the contacts in a volume V [m³] (an area times the unit thickness in 2D).
pub fn contact_stress(view: &StepView<'_>, volume: f64) -> Matrix3<f64> {
    let r = &view.state.radius;
    let mut sum = Matrix3::zeros();
    for c in view.contacts() {
        let branch = match c.b {
            Body::Particle(b) => view.separation(c.a, b),
            Body::Wall(w) => -view.walls[w].normal * (r[c.a] - c.overlap),
        };
        sum += c.force_on_a * branch.transpose();
    }
    -sum / volume
}

/// The coordination number Z = 2·C/N of the particle–particle contacts.
pub fn coordination(view: &StepView<'_>) -> f64 {
    let n = view.state.len();
    if n == 0 {
        return 0.0;
    }
    let pairs = view.pair_results.iter().filter(|p| p.overlap > 0.0).count();
    2.0 * pairs as f64 / n as f64
}
