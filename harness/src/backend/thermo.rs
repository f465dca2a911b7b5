//! The thermo tables of LIGGGHTS and LAMMPS logs, read back as series: bulk energies and a
//! cooling gas's temperatures, a silo's discharged mass.

use crate::series::Series;
use engine::simulation::Scene;
use engine::Vec3;
use std::path::Path;

/// A cooling case's series from the thermo table (`step atoms c_tke c_rke v_vcmx v_vcmy
/// v_vcmz`): T = 2(E − ½M|v_cm|²)/(3M), T_rot = 2E_rot/(3M) (the codes run 3D only).
pub fn cooling_series(log: &Path, scene: &Scene) -> Result<Series, String> {
    let rows = thermo_rows(log, 7)?;
    let mass: f64 = scene.particles.mass.iter().sum();
    let mut series = Series::new(&crate::measure::cooling::COLUMNS);
    for v in rows {
        let v_cm = Vec3::new(v[4], v[5], v[6]);
        let peculiar = v[2] - 0.5 * mass * v_cm.norm_squared();
        series.rows.push(vec![
            v[0] * scene.dt,
            2.0 * peculiar / (3.0 * mass),
            2.0 * v[3] / (3.0 * mass),
            v[2],
            v[3],
        ]);
    }
    Ok(series)
}

/// The thermo commands of a silo case: the mass below the floor z = 0 (`mass(group,region)`)
/// and ½Σmv², every `every` steps.
pub fn silo_tail(every: u64) -> String {
    format!(
        "region          below block INF INF INF INF INF 0.0 units box\n\
         variable        md equal mass(all,below)\n\
         compute         tke all ke\n\
         thermo_style    custom step atoms v_md c_tke\n\
         thermo          {every}\n\
         thermo_modify   norm no format float %.15g\n"
    )
}

/// A silo case's series from the thermo table (`step atoms v_md c_tke`).
pub fn silo_series(log: &Path, dt: f64) -> Result<Series, String> {
    let mut series = Series::new(&crate::measure::silo::COLUMNS);
    for v in thermo_rows(log, 4)? {
        series.rows.push(vec![v[0] * dt, v[2], v[3]]);
    }
    Ok(series)
}

/// The thermo commands of a pile case: the force of the particles on the pile (the last mesh,
/// `fix mesh/surface/stress`, whose global vector holds the mesh's force and torque) and ½Σmv²,
/// every `every` steps.
pub fn pile_tail(every: u64, scene: &Scene) -> String {
    let pile = scene.meshes.len().saturating_sub(1);
    format!(
        "compute         tke all ke\n\
         thermo_style    custom step atoms f_m{pile}[3] c_tke\n\
         thermo          {every}\n\
         thermo_modify   norm no format float %.15g\n"
    )
}

/// A pile case's series from the thermo table (`step atoms f_m<k>[3] c_tke`).
pub fn pile_series(log: &Path, dt: f64) -> Result<Series, String> {
    let mut series = Series::new(&crate::measure::pile::COLUMNS);
    for v in thermo_rows(log, 4)? {
        series.rows.push(vec![v[0] * dt, v[2], v[3]]);
    }
    Ok(series)
}

/// The thermo table (`step atoms c_tke c_rke`) of a log as a bulk series.
pub fn thermo_series(log: &Path, dt: f64) -> Result<Series, String> {
    let mut series = Series::new(&["t", "kinetic_energy", "rotational_energy"]);
    for v in thermo_rows(log, 4)? {
        series.rows.push(vec![v[0] * dt, v[2], v[3]]);
    }
    Ok(series)
}

/// The rows of a log's thermo tables with at least `columns` numbers each.
fn thermo_rows(log: &Path, columns: usize) -> Result<Vec<Vec<f64>>, String> {
    let text = std::fs::read_to_string(log).map_err(|e| format!("{}: {e}", log.display()))?;
    let mut rows = Vec::new();
    let mut in_table = false;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            in_table = true;
            continue;
        }
        if in_table {
            match words
                .iter()
                .map(|w| w.parse::<f64>())
                .collect::<Result<Vec<_>, _>>()
            {
                Ok(v) if v.len() >= columns => rows.push(v),
                _ => in_table = false,
            }
        }
    }
    if rows.is_empty() {
        return Err(format!("{}: no thermo table", log.display()));
    }
    Ok(rows)
}
