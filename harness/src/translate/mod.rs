//! Case parameters → each code's own parametrisation: one small, tested function per mapping.
//!
//! | case | LIGGGHTS 3.8.0 | LAMMPS (29 Sep 2021) | YADE 2023.02a |
//! |---|---|---|---|
//! | linear k, e | `hooke/stiffness`: `kn` = k, `gamman` = γ/m* ([`gamma_per_mass`]) | `hooke k γ/m* damping mass_velocity` | `ViscElMat kn = 2k, cn = 2γ` ([`yade_viscel`]) |
//! | linear k, γ [kg/s] | `absolute_damping on`, `gamman_abs` = γ | `hooke k γ damping velocity` | `ViscElMat kn = 2k, cn = 2γ` |
//! | Hertz E, ν | `model hertz`, `youngsModulus`, `poissonsRatio`, `coefficientRestitution` = e (1 elastic) | `hertz (4/3)E* e' damping tsuji`, e' from [`lammps_tsuji_restitution`]; elastic `hertz (4/3)E* 0 damping viscoelastic` | `FrictMat` + `MindlinPhys`, `en` = e |
//! | `limit_force` | `limitForce on` | `limit_damping` | always on (ViscEl, Mindlin clip f_n ≥ 0) |
//! | sliding k_t, μ | `tangential history`, `kt`, `coefficientFriction` | `tangential linear_history k_t 0 μ` | `ks`, `frictionAngle` = atan μ |
//! | Luding k1, k̂2, kc, φ_f, γ0 | – | – | `LudingMat k1, kp = k̂2, kc, PhiF, G0 = 2γ0` |
//!
//! m* is the reduced mass of the contact type (the pair of atom types, or a type and a wall), so
//! a per-pair restitution maps exactly only when each type has one size.

/// c(e) = −2·ln e/√(π² + ln² e): γ = c·√(m*·k) gives restitution e for a linear spring-dashpot.
pub fn restitution_factor(e: f64) -> f64 {
    let l = e.ln();
    -2.0 * l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// LIGGGHTS `gamman` and LAMMPS `mass_velocity` damping, γ/m* [1/s], for restitution e.
pub fn gamma_per_mass(stiffness: f64, reduced_mass: f64, e: f64) -> f64 {
    restitution_factor(e) * (stiffness / reduced_mass).sqrt()
}

/// LAMMPS's Tsuji polynomial α(e) (pair_granular.cpp, `damping tsuji`).
pub fn tsuji_alpha(e: f64) -> f64 {
    1.2728 - 4.2783 * e + 11.087 * e.powi(2) - 22.348 * e.powi(3) + 27.467 * e.powi(4)
        - 18.022 * e.powi(5)
        + 4.8218 * e.powi(6)
}

/// The e' to give LAMMPS `damping tsuji` so that it applies LIGGGHTS's Hertz damping for e:
/// α(e') = √5·|β(e)|, β = ln e/√(ln² e + π²) (liggghts-lammps.md §4.2). α decreases on [0, 1].
pub fn lammps_tsuji_restitution(e: f64) -> f64 {
    let l = e.ln();
    let target = 5f64.sqrt() * (l / (l * l + std::f64::consts::PI.powi(2)).sqrt()).abs();
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if tsuji_alpha(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// YADE `ViscElMat` material values (kn, cn) for a contact of stiffness k and damping γ between
/// two bodies of the same material: YADE combines them in series, 1/(1/a + 1/b), so each
/// material carries twice the contact value.
pub fn yade_viscel(stiffness: f64, damping: f64) -> (f64, f64) {
    (2.0 * stiffness, 2.0 * damping)
}

/// The `cn` of a partner material (a mesh's facets) that, in series with a sphere material's
/// `cn`, gives their contact the damping γ: γ = cn·c/(cn + c), so c = γ·cn/(cn − γ). It exists
/// for γ < cn: a sphere–wall contact's calibrated γ (m* = m) is √2 times a sphere pair's
/// (m* = m/2), and cn = 2γ_pair.
pub fn yade_viscel_partner(cn: f64, gamma: f64) -> Option<f64> {
    (gamma < cn).then(|| gamma * cn / (cn - gamma))
}

/// YADE `frictionAngle` [rad] for a friction coefficient μ.
pub fn yade_friction_angle(mu: f64) -> f64 {
    mu.atan()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// liggghts-lammps.md §4.1: k = 1000 N/m, m* = m/2 of a 1 mm bead, e = 0.5 →
    /// γ/m* = 18831.4936 s⁻¹; e = 0.9 → 2929.6423 s⁻¹; wall (m* = m), e = 0.5 → 13315.8768.
    #[test]
    fn linear_damping_matches_the_reference_decks() {
        let m = 1.0471975511965976e-6;
        assert!((gamma_per_mass(1000.0, m / 2.0, 0.5) - 18831.493560110586).abs() < 1e-6);
        assert!((gamma_per_mass(1000.0, m / 2.0, 0.9) - 2929.6423).abs() < 1e-3);
        assert!((gamma_per_mass(1000.0, m, 0.5) - 13315.876796224995).abs() < 1e-6);
        assert_eq!(gamma_per_mass(1000.0, m, 1.0), 0.0);
    }

    /// In series with the spheres' cn = 2γ_p, the facets' cn gives the wall's γ_w = √2·γ_p.
    #[test]
    fn a_partner_material_gives_the_wall_damping() {
        let (gamma_pair, cn) = (7.79e-3, 2.0 * 7.79e-3);
        let gamma_wall = 2f64.sqrt() * gamma_pair;
        let c = yade_viscel_partner(cn, gamma_wall).unwrap();
        assert!((cn * c / (cn + c) - gamma_wall).abs() < 1e-15);
        assert_eq!(yade_viscel_partner(cn, cn), None);
    }

    /// liggghts-lammps.md §4.2: for e = 0.5, e' = 0.3666513615687179.
    #[test]
    fn tsuji_restitution_matching_liggghts_hertz() {
        assert!((lammps_tsuji_restitution(0.5) - 0.3666513615687179).abs() < 1e-9);
    }

    /// yade.md §1: k = 1e5 N/m, c = 9.86015 kg/s → ViscElMat kn = 2e5, cn = 19.7203.
    #[test]
    fn yade_materials_carry_twice_the_contact_values() {
        let (kn, cn) = yade_viscel(1.0e5, 9.86015);
        assert_eq!(kn, 2.0e5);
        assert!((cn - 19.7203).abs() < 1e-9);
        assert!((yade_friction_angle(0.5) - 0.5f64.atan()).abs() < 1e-15);
    }
}
