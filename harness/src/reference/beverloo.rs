//! Beverloo's law for the mass flow rate out of a flat-bottomed silo through a circular
//! orifice (applications.md §3.1):
//!
//! W = C·ρ_b·√g·(D − k·d)^{5/2}
//!
//! (Beverloo, Leniger & van de Velde, Chem. Eng. Sci. 15 (1961) 260; the form and ρ_b, the
//! bulk density in the silo, as in Mankoc et al., Granular Matter 9 (2007) 407, eq. 1), with
//! the usual C = 0.58 and k = 1.5 for spheres (Nedderman, *Statics and Kinematics of Granular
//! Materials*, 1992, as commonly quoted; unconfirmed against the book). Measured coefficients
//! spread over C ≈ 0.55–0.65 and k ≈ 1–2 (Mankoc et al. 2007), so the law is a band, not a
//! line: a case sets its `[verify] flow_rate` tolerance from that band at its own D/d.
//!
//! ρ_b = φ·ρ_p, with φ the solid fraction of the settled fill (the packing's, measured by
//! `dembench prepare` in the fill's core), d the mean particle diameter, D the orifice's
//! diameter. The polygonal orifice of n sides has the area of a circle of diameter
//! D·√((n/2π)·sin(2π/n)); that diameter is used.

use super::Reference;
use crate::case::packing::Packing;
use crate::case::Case;

/// C and k of the reference.
pub const C: f64 = 0.58;
pub const K: f64 = 1.5;

/// W = C·ρ_b·√g·(D − k·d)^{5/2} [kg/s]; 0 where D ≤ k·d.
pub fn flow_rate(c: f64, k: f64, bulk_density: f64, g: f64, orifice: f64, d: f64) -> f64 {
    c * bulk_density * g.sqrt() * (orifice - k * d).max(0.0).powf(2.5)
}

/// C and k fitted to measured rates W_i at orifices D_i: W^{2/5} = (C·ρ_b·√g)^{2/5}·(D − k·d)
/// is a straight line in D, fitted by least squares; its slope gives C and its root k·d.
/// `None` for fewer than two distinct D or a slope that is not positive.
pub fn fit(points: &[(f64, f64)], bulk_density: f64, g: f64, d: f64) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    let y: Vec<f64> = points.iter().map(|p| p.1.max(0.0).powf(0.4)).collect();
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points
        .iter()
        .zip(&y)
        .map(|(p, y)| (p.0 - mx) * (y - my))
        .sum();
    if points.len() < 2 || sxx <= 0.0 || sxy <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let root = mx - my / slope;
    Some((slope.powf(2.5) / (bulk_density * g.sqrt()), root / d))
}

/// The diameter of the circle with the area of the orifice's polygon.
pub fn equivalent_diameter(orifice: f64, segments: usize) -> f64 {
    let n = segments as f64;
    orifice * ((n / std::f64::consts::TAU) * (std::f64::consts::TAU / n).sin()).sqrt()
}

/// The bulk density and the mean diameter of a case's packing.
pub fn packing_figures(case: &Case) -> Result<(f64, f64), String> {
    let f = &case.file;
    let pack = f
        .packing
        .as_ref()
        .ok_or("a silo case starts from a [packing] (dembench prepare fills it)")?;
    let packing = Packing::read(&crate::case::build::packing_path(case, &pack.file))?;
    let density = f
        .materials
        .iter()
        .find(|m| m.name == pack.material)
        .map(|m| m.density)
        .ok_or(format!(
            "packing.material `{}` is not a [[material]]",
            pack.material
        ))?;
    let n = packing.particles.len().max(1) as f64;
    let d = 2.0 * packing.particles.iter().map(|p| p[3]).sum::<f64>() / n;
    Ok((packing.solid_fraction * density, d))
}

/// The reference flow rate of a silo case.
pub fn references(case: &Case) -> Result<Vec<Reference>, String> {
    let spec = case.file.silo.as_ref().ok_or("a silo case needs [silo]")?;
    let (rho_b, d) = packing_figures(case)?;
    let g = nalgebra::Vector3::from(case.file.scene.gravity).norm();
    let diameter = equivalent_diameter(spec.orifice, spec.segments);
    Ok(vec![Reference {
        quantity: "flow_rate".into(),
        value: flow_rate(C, K, rho_b, g, diameter, d),
        source: format!(
            "Beverloo's law W = C·ρ_b·√g·(D − k·d)^(5/2), C = {C}, k = {K}, ρ_b = {rho_b:.0} kg/m³ (the fill's), D/d = {:.2}",
            diameter / d
        ),
    }])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_law_and_the_polygon() {
        // 0.58·1500·√9.81·(4.5e-3)^2.5 by hand: 2725.0·1.35841e-6 = 3.70156e-3.
        let w = flow_rate(0.58, 1.5, 1500.0, 9.81, 6e-3, 1e-3);
        assert!((w / 3.70156e-3 - 1.0).abs() < 1e-4, "{w}");
        assert_eq!(flow_rate(0.58, 1.5, 1500.0, 9.81, 1.4e-3, 1e-3), 0.0);
        // A square's area is 2R² = π(D_eq/2)²: D_eq = D·√(2/π).
        let d = equivalent_diameter(1.0, 4);
        assert!((d - (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-15);
    }

    /// Rates made by the law at five orifices give back its C and k; two equal D give none.
    #[test]
    fn the_fit_recovers_c_and_k() {
        let (rho, g, d) = (1476.0, 9.81, 1e-3);
        let points: Vec<(f64, f64)> = [5.0, 6.0, 7.0, 8.0, 10.0]
            .iter()
            .map(|r| (r * d, flow_rate(0.61, 1.3, rho, g, r * d, d)))
            .collect();
        let (c, k) = fit(&points, rho, g, d).unwrap();
        assert!((c - 0.61).abs() < 1e-9 && (k - 1.3).abs() < 1e-9, "{c} {k}");
        assert_eq!(fit(&[(6e-3, 1e-3), (6e-3, 2e-3)], rho, g, d), None);
    }
}
