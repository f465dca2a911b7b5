//! Which collisions of Luding's law stick: the window of impact speeds of an agglomerating gas.
//!
//! An undamped head-on collision at speed V ([`super::luding::impact`]) sticks when the energy
//! its hysteresis and adhesion take exceeds ½m*V². With k2 growing with δ_max the window is
//! bounded on both sides (v* = ω1·δ*_max, ω1 = √(k1/m*), δ*_max the plastic-flow limit):
//! - **below δ*_max** (V < v*) everything scales with V, so a collision sticks when
//!   k1²(k2 + kc) ≤ (k2 − k1)²·kc at its k2 = k1 + (k̂2 − k1)·V/v* (physics.md §2.2): slow
//!   collisions, whose k2 is near k1, rebound almost elastically; the window opens at the root
//!   x_c of that inequality, V = x_c·v*;
//! - **past δ*_max** the contact moves on the reversible limit line, and the energy it takes is
//!   fixed: Δ = ½k1δ*²(1 − k1/k̂2) + ½δ0²·k̂2·kc/(k̂2 + kc), δ0 = (1 − k1/k̂2)·δ*; the window
//!   closes at ½m*V² = Δ [derived here from the four phases of `luding::impact`].
//!
//! So a gas whose collisions are faster than the window cools without sticking (each collision
//! loses Δ and its viscous share), clusters grow while typical impacts fall inside it, and a gas
//! much colder than the window rebounds again: applications.md §2.5 and Singh, Magnanimo &
//! Luding, arXiv:1503.03720 (sticking at high speeds by plasticity and adhesion). Viscosity
//! (γ0 > 0) widens the window; the window here is the undamped one.

use super::luding::{impact, plastic_limit};
use super::Reference;
use crate::case::CaseFile;
use engine::contact::normal::LudingParams;
use engine::contact::NormalModel;

/// The impact speeds [m/s] between which an undamped collision of reduced mass m* and reduced
/// radius R* sticks, if any: found on a geometric scan from 1e-3·v* to 1e3·v* and refined by
/// bisection. With a constant k2 the law is scale-free and sticks at every speed or none.
pub fn window(law: &LudingParams, reduced_mass: f64, reduced_radius: f64) -> Option<(f64, f64)> {
    let star = plastic_limit(law, 2.0 * reduced_radius);
    let w1 = (law.k1 / reduced_mass).sqrt();
    let v_star = if star.is_finite() { w1 * star } else { 1.0 };
    let sticks = |v: f64| impact(law, reduced_mass, reduced_radius, v).sticks;
    let speeds: Vec<f64> = (0..=1200)
        .map(|k| v_star * 10f64.powf(-3.0 + 6.0 * k as f64 / 1200.0))
        .collect();
    let first = speeds.iter().position(|&v| sticks(v))?;
    let last = first + speeds[first..].iter().take_while(|&&v| sticks(v)).count() - 1;
    // Bisect each edge between a speed that sticks and one that does not.
    let edge = |mut stuck: f64, mut free: f64| {
        for _ in 0..80 {
            let mid = 0.5 * (stuck + free);
            if sticks(mid) {
                stuck = mid;
            } else {
                free = mid;
            }
        }
        0.5 * (stuck + free)
    };
    let lo = if first == 0 {
        0.0
    } else {
        edge(speeds[first], speeds[first - 1])
    };
    let hi = match speeds.get(last + 1) {
        Some(&free) => edge(speeds[last], free),
        None => f64::INFINITY,
    };
    Some((lo, hi))
}

/// The references of an agglomeration case: momentum, with the sticking window and where the
/// gas starts against it in the note.
pub fn references(file: &CaseFile) -> Result<Vec<Reference>, String> {
    let mut source =
        "Σ m·v conserved: pair forces cancel (Newton's third law), no walls".to_string();
    if let (NormalModel::Luding(law), Some(gas)) = (&file.contact.normal, &file.gas) {
        let density = file
            .materials
            .iter()
            .find(|m| m.name == gas.material)
            .map(|m| m.density)
            .ok_or(format!("gas.material `{}` is not a material", gas.material))?;
        let pi = std::f64::consts::PI;
        // Spheres, or discs of unit thickness; the mean relative speed of a Maxwellian gas
        // at T₀ is √(16·T₀/π) in 3D and √(π·T₀) in 2D.
        let (mass, relative) = if file.scene.dimension == 2 {
            (
                density * pi * gas.radius.powi(2),
                (pi * gas.temperature).sqrt(),
            )
        } else {
            (
                density * 4.0 / 3.0 * pi * gas.radius.powi(3),
                (16.0 * gas.temperature / pi).sqrt(),
            )
        };
        if let Some((lo, hi)) = window(law, 0.5 * mass, 0.5 * gas.radius) {
            source += &format!(
                "; undamped pair collisions stick between {lo:.3} and {hi:.3} m/s, the gas \
                 starts at a mean relative speed of {relative:.3} m/s"
            );
        }
    }
    Ok(vec![Reference {
        quantity: "momentum_balance".into(),
        value: 0.0,
        source,
    }])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(k2_over_k1: f64, kc_over_k1: f64) -> LudingParams {
        LudingParams {
            k1: 1e4,
            k2_max: k2_over_k1 * 1e4,
            kc: kc_over_k1 * 1e4,
            phi_f: 0.005,
            damping: 0.0,
            constant_k2: false,
            limit_force: false,
            wall_contacts: Default::default(),
        }
    }

    #[test]
    fn the_window_is_bounded_by_the_scaling_root_and_the_fixed_loss() {
        let (m, r) = (5.24e-7, 2.5e-4);
        for (k2, kc) in [(5.0, 5.0), (5.0, 1.0), (3.0, 10.0)] {
            let l = law(k2, kc);
            let star = plastic_limit(&l, 2.0 * r);
            let v_star = (l.k1 / m).sqrt() * star;
            // Below δ*: the root of k1²(k2 + kc) = (k2 − k1)²·kc with k2 = k1(1 + (k̂ − 1)x),
            // in units of k1: (k̂ − 1)²·c·x² − (k̂ − 1)·x − (1 + c) = 0.
            let (a, c) = (k2 - 1.0, kc);
            let x_c = (a + (a * a + 4.0 * a * a * c * (1.0 + c)).sqrt()) / (2.0 * a * a * c);
            // Past δ*: ½m*V² = Δ.
            let d0 = (1.0 - 1.0 / k2) * star;
            let loss = 0.5 * l.k1 * star * star * (1.0 - 1.0 / k2)
                + 0.5 * d0 * d0 * l.k2_max * l.kc / (l.k2_max + l.kc);
            let v_hi = (2.0 * loss / m).sqrt();
            let (lo, hi) = window(&l, m, r).unwrap();
            assert!(
                (lo / (x_c * v_star) - 1.0).abs() < 1e-9,
                "{lo} vs {}",
                x_c * v_star
            );
            assert!((hi / v_hi - 1.0).abs() < 1e-9, "{hi} vs {v_hi}");
        }
        // For k̂2 = kc = 5 k1 the edges are 0.3 v* and √2.4 v*.
        let l = law(5.0, 5.0);
        let v_star = (l.k1 / m).sqrt() * plastic_limit(&l, 2.0 * r);
        let (lo, hi) = window(&l, m, r).unwrap();
        assert!((lo / v_star - 0.3).abs() < 1e-9 && (hi / v_star - 2.4f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn a_law_without_adhesion_never_sticks() {
        assert_eq!(window(&law(5.0, 0.0), 5.24e-7, 2.5e-4), None);
    }
}
