//! Energies of a bulk series: the largest gain (instability) and the total at each row (drift).

use crate::series::Series;

/// The largest gain of kinetic plus gravitational energy over the run, relative to the initial
/// kinetic energy plus M·|g|·r_max (kinetic only where the series has no centre of mass). A stable run stays near zero (losing energy, or storing a
/// little in the springs); an integration that creates energy grows without bound.
pub fn energy_gain(series: &Series, scene: &engine::simulation::Scene) -> Option<f64> {
    let (ke, rot) = (
        series.column("kinetic_energy")?,
        series.column("rotational_energy")?,
    );
    // A code that writes no centre of mass (the external ones) is measured on its kinetic
    // energy alone: still a gain of orders of magnitude when the integration goes unstable.
    let com = series
        .column("center_of_mass_z")
        .unwrap_or_else(|| vec![0.0; ke.len()]);
    let mass: f64 = scene.particles.mass.iter().sum();
    let g = scene.gravity;
    let r_max = scene.particles.radius.iter().copied().fold(0.0, f64::max);
    // E = KE − M·g_z·z (the series keeps the z of the centre of mass only).
    let e: Vec<f64> = (0..ke.len())
        .map(|k| ke[k] + rot[k] - mass * g.z * com[k])
        .collect();
    let scale = ke[0] + rot[0] + mass * g.norm() * r_max;
    let gain = e.iter().fold(f64::NEG_INFINITY, |m, x| m.max(x - e[0]));
    Some(gain / scale.max(1e-300))
}

/// Kinetic + elastic + gravitational energy at each row: KE + U − M·g_z·z_com (the series keeps
/// the z of the centre of mass only). Where a code wrote no elastic energy, U = 0.
pub fn total_energy(series: &Series, scene: &engine::simulation::Scene) -> Option<Vec<f64>> {
    let (ke, rot, com) = (
        series.column("kinetic_energy")?,
        series.column("rotational_energy")?,
        series.column("center_of_mass_z")?,
    );
    let elastic = series
        .column("elastic_energy")
        .unwrap_or_else(|| vec![0.0; ke.len()]);
    let mass: f64 = scene.particles.mass.iter().sum();
    let g = scene.gravity.z;
    (!ke.is_empty()).then(|| {
        (0..ke.len())
            .map(|k| ke[k] + rot[k] + elastic[k] - mass * g * com[k])
            .collect()
    })
}

/// A soak's heap growth: the heap in use at the end less that at a tenth of the run, over the
/// run's own heap at the tenth (less `start`, the process's heap before the run began: in a full
/// verify that holds every loaded case, which would hide a run's growth). `None` without a
/// heap, or without the allocator's figures.
///
/// ```
/// use harness::measure::bulk::heap_growth;
/// assert_eq!(heap_growth(Some(1100), Some(1150), 100), Some(0.05));
/// assert_eq!(heap_growth(Some(100), Some(150), 100), None);
/// ```
pub fn heap_growth(tenth: Option<usize>, end: Option<usize>, start: usize) -> Option<f64> {
    match (tenth, end) {
        (Some(a), Some(b)) if a > start => Some((b as f64 - a as f64) / (a - start) as f64),
        _ => None,
    }
}
