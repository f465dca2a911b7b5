//! The engine's rows of a bulk case and of a silo case, from the step's view.

use engine::observe::StepView;

/// t, the two kinetic energies, the elastic energy, the contacts, the largest overlap, the
/// walls' force along z and the centre of mass's z ([`super::engine::BULK_COLUMNS`]). Reads the
/// particles only through their sums (the recorder says so, `reads_sums`), so that the engine
/// may drift ahead at a row's step.
pub fn bulk(view: &StepView<'_>) -> Vec<f64> {
    let max_overlap = view.contacts().map(|c| c.overlap).fold(0.0f64, f64::max);
    let mass: f64 = view.state.mass.iter().sum();
    let sums = view.particle_sums();
    vec![
        view.time,
        sums.translational_energy,
        sums.rotational_energy,
        (view.elastic_energy)(),
        view.contacts as f64,
        max_overlap,
        view.wall_force.z,
        sums.mass_moment.z / mass,
    ]
}

/// t, the mass of the particles below the floor (z < 0), ½Σmv²
/// ([`crate::measure::silo::COLUMNS`]).
pub fn silo(view: &StepView<'_>) -> Vec<f64> {
    let s = view.state;
    // Summed in the scene's order, so the row does not depend on where the engine keeps them.
    let discharged: f64 = (0..s.len())
        .map(|k| view.index(k))
        .filter(|&i| s.position[i].z < 0.0)
        .map(|i| s.mass[i])
        .sum();
    vec![view.time, discharged, s.translational_energy()]
}

/// t, the particles' force on the pile (the last mesh) along z, ½Σmv²
/// ([`crate::measure::pile::COLUMNS`]).
pub fn pile(view: &StepView<'_>) -> Vec<f64> {
    let force = view.mesh_forces.last().map_or(0.0, |f| f.z);
    vec![view.time, force, view.state.translational_energy()]
}
