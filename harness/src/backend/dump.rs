//! Reading LAMMPS/LIGGGHTS `dump custom` files back into the common series schema.
//!
//! The dumps hold, every output step, `id x y z vx vy vz fx fy fz omegax omegay omegaz` at full
//! precision: positions, velocities and forces after the step, like the engine's rows. For a
//! two-body case the overlap comes from the positions and the normal force from the force on
//! body 1 less gravity, projected on the contact normal; both are zero when the bodies do not
//! touch.

use crate::backend::engine::two_body_columns;
use crate::series::Series;
use engine::simulation::Scene;
use engine::Vec3;
use std::path::Path;

/// One atom at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Atom {
    pub id: usize,
    pub x: Vec3,
    pub v: Vec3,
    pub f: Vec3,
    pub w: Vec3,
}

/// One dumped step.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub step: u64,
    pub atoms: Vec<Atom>,
}

/// The columns the decks dump, in order.
pub const DUMP_COLUMNS: &str = "id x y z vx vy vz fx fy fz omegax omegay omegaz";

/// Parses a dump file.
pub fn read(path: &Path) -> Result<Vec<Frame>, String> {
    let frames = read_columns(path, DUMP_COLUMNS, |v| Atom {
        id: v[0] as usize,
        x: Vec3::new(v[1], v[2], v[3]),
        v: Vec3::new(v[4], v[5], v[6]),
        f: Vec3::new(v[7], v[8], v[9]),
        w: Vec3::new(v[10], v[11], v[12]),
    })?;
    Ok(frames
        .into_iter()
        .map(|(step, mut atoms)| {
            atoms.sort_by_key(|a| a.id);
            Frame { step, atoms }
        })
        .collect())
}

/// The deck lines of a `dump custom` named `name` of `columns` (the first `id`) to `file`
/// every `every` steps, sorted by id, every value at full precision (`%.17g`; LIGGGHTS takes a
/// format per column).
pub fn command(name: &str, every: u64, file: &str, columns: &str, liggghts: bool) -> String {
    let mut d = format!("dump            {name} all custom {every} {file} {columns}\n");
    if liggghts {
        let formats = std::iter::once("%d")
            .chain(std::iter::repeat_n(
                "%.17g",
                columns.split_whitespace().count() - 1,
            ))
            .collect::<Vec<_>>()
            .join(" ");
        d += &format!("dump_modify     {name} sort id format \"{formats}\"\n");
    } else {
        d += &format!("dump_modify     {name} sort id format float %.17g\n");
    }
    d
}

/// A dumped step of rows of any columns: (step, rows).
pub type Table = (u64, Vec<Vec<f64>>);

/// Parses a dump of any `columns` (the first `id`): each frame's rows in id order.
pub fn read_table(path: &Path, columns: &str) -> Result<Vec<Table>, String> {
    let mut frames = read_columns(path, columns, |v| v.to_vec())?;
    for (_, rows) in &mut frames {
        rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    }
    Ok(frames)
}

/// The columns of a positions-only dump (agglomeration frames).
pub const POSITION_COLUMNS: &str = "id x y z";

/// A dumped step of positions, in id order (index k is the scene's particle k).
pub type Positions = (u64, Vec<Vec3>);

/// Parses a positions-only dump of `count` atoms with ids 1..=count.
pub fn read_positions(path: &Path, count: usize) -> Result<Vec<Positions>, String> {
    let frames = read_columns(path, POSITION_COLUMNS, |v| {
        (v[0] as usize, Vec3::new(v[1], v[2], v[3]))
    })?;
    frames
        .into_iter()
        .map(|(step, mut atoms)| {
            atoms.sort_by_key(|a| a.0);
            if atoms.len() != count || atoms.iter().enumerate().any(|(k, a)| a.0 != k + 1) {
                return Err(format!(
                    "{}: step {step}: expected the atoms 1 to {count}, found {}",
                    path.display(),
                    atoms.len()
                ));
            }
            Ok((step, atoms.into_iter().map(|a| a.1).collect()))
        })
        .collect()
}

/// Parses the frames of a dump whose atoms have the columns `columns`, each atom's numbers
/// made into a `T` by `atom`; frames sorted by step, a step dumped twice kept once.
fn read_columns<T>(
    path: &Path,
    columns: &str,
    atom: impl Fn(&[f64]) -> T,
) -> Result<Vec<(u64, Vec<T>)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let width = columns.split_whitespace().count();
    let mut frames = Vec::new();
    let mut lines = text.lines().enumerate();
    let bad = |n: usize, what: &str| format!("{}:{}: {what}", path.display(), n + 1);
    while let Some((n, line)) = lines.next() {
        if !line.starts_with("ITEM: TIMESTEP") {
            continue;
        }
        let (n1, step) = lines
            .next()
            .ok_or_else(|| bad(n, "truncated after TIMESTEP"))?;
        let step: u64 = step.trim().parse().map_err(|_| bad(n1, "bad timestep"))?;
        let (n2, item) = lines.next().ok_or_else(|| bad(n1, "truncated"))?;
        if !item.starts_with("ITEM: NUMBER OF ATOMS") {
            return Err(bad(n2, "expected ITEM: NUMBER OF ATOMS"));
        }
        let (n3, count) = lines.next().ok_or_else(|| bad(n2, "truncated"))?;
        let count: usize = count
            .trim()
            .parse()
            .map_err(|_| bad(n3, "bad atom count"))?;
        // BOX BOUNDS and its three lines, then ITEM: ATOMS.
        for _ in 0..4 {
            lines.next().ok_or_else(|| bad(n3, "truncated box"))?;
        }
        let (n4, header) = lines.next().ok_or_else(|| bad(n3, "truncated"))?;
        let cols: Vec<&str> = header
            .trim_start_matches("ITEM: ATOMS")
            .split_whitespace()
            .collect();
        if cols.join(" ") != columns {
            return Err(bad(n4, &format!("expected columns `{columns}`")));
        }
        let mut atoms = Vec::with_capacity(count);
        for _ in 0..count {
            let (na, row) = lines.next().ok_or_else(|| bad(n4, "truncated atoms"))?;
            let v: Vec<f64> = row
                .split_whitespace()
                .map(|t| t.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad(na, "bad number"))?;
            if v.len() != width {
                return Err(bad(na, &format!("expected {width} columns")));
            }
            atoms.push(atom(&v));
        }
        frames.push((step, atoms));
    }
    frames.sort_by_key(|f| f.0);
    frames.dedup_by_key(|f| f.0);
    if frames.is_empty() {
        return Err(format!("{}: no dumped steps", path.display()));
    }
    Ok(frames)
}

/// A cooling series with the clusters of each row's frame appended. A row without a frame
/// (thermo prints the last step, a dump only multiples of its interval) is left out.
pub fn with_clusters(
    series: Series,
    frames: &[Positions],
    scene: &Scene,
) -> Result<Series, String> {
    let radii = &scene.particles.radius;
    clusters_of_rows(series, frames, scene.dt, radii, scene.periodic.as_ref())
}

/// [`with_clusters`] for particles of `radii` in `periodic`, rows at steps t/Δt.
fn clusters_of_rows(
    series: Series,
    frames: &[Positions],
    dt: f64,
    radii: &[f64],
    periodic: Option<&engine::boundary::PeriodicBox>,
) -> Result<Series, String> {
    let t = series.column("t").ok_or("no column `t`")?;
    let mut out = Series {
        columns: series.columns.clone(),
        rows: Vec::with_capacity(series.rows.len()),
    };
    out.columns.extend(
        crate::measure::clusters::COLUMNS
            .iter()
            .map(|c| c.to_string()),
    );
    for (row, t) in series.rows.iter().zip(t) {
        let step = (t / dt).round() as u64;
        let Ok(k) = frames.binary_search_by_key(&step, |f| f.0) else {
            continue;
        };
        let stats = crate::measure::clusters::stats(&frames[k].1, radii, periodic);
        let mut row = row.clone();
        row.extend(stats.row());
        out.rows.push(row);
    }
    if out.rows.len() < 2 {
        return Err(format!(
            "{} of {} rows have dumped positions: too few to follow the clusters",
            out.rows.len(),
            series.rows.len()
        ));
    }
    Ok(out)
}

/// A biaxial-family series with `coordination` and the fabric columns
/// ([`crate::measure::fabric::COLUMNS`]) appended: from the frame at a row's step, NaN at a row
/// without one (the frames are sparser than the rows).
pub fn with_fabric(
    mut series: Series,
    frames: &[Positions],
    scene: &Scene,
    geometry: &crate::measure::biaxial::BiaxialBox,
) -> Result<Series, String> {
    use crate::measure::fabric;
    let t = series.column("t").ok_or("no column `t`")?;
    series.columns.push("coordination".into());
    series
        .columns
        .extend(fabric::COLUMNS.iter().map(|c| c.to_string()));
    let mut found = 0;
    for (row, t) in series.rows.iter_mut().zip(t) {
        let step = (t / scene.dt).round() as u64;
        match frames.binary_search_by_key(&step, |f| f.0) {
            Ok(k) => {
                let f = fabric::of_positions(&frames[k].1, &scene.particles.radius, None);
                row.push(f.coordination());
                row.extend(fabric::row(&f.tensor, geometry.axial_axis, geometry.two_d));
                found += 1;
            }
            Err(_) => row.extend([f64::NAN; 5]),
        }
    }
    if found == 0 && !frames.is_empty() {
        return Err(format!(
            "none of the {} frames of positions falls on a row",
            frames.len()
        ));
    }
    Ok(series)
}

/// The two-body series of dumped frames.
pub fn two_body_series(frames: &[Frame], scene: &Scene) -> Result<Series, String> {
    let bodies = scene.particles.len();
    let columns = two_body_columns(bodies);
    let mut series = Series {
        columns,
        rows: Vec::with_capacity(frames.len()),
    };
    let s = &scene.particles;
    for frame in frames {
        if frame.atoms.len() != bodies {
            return Err(format!(
                "step {}: {} atoms in the dump, expected {bodies} (an atom was lost?)",
                frame.step,
                frame.atoms.len()
            ));
        }
        let a = &frame.atoms;
        let contact_force = a[0].f - s.mass[0] * scene.gravity;
        let time = frame.step as f64 * scene.dt;
        let (overlap, normal_force) = match (scene.walls.first(), scene.meshes.first()) {
            (None, Some(m)) => {
                let (q, n) = m.nearest_at(&a[0].x, time);
                let d = s.radius[0] - (a[0].x - q).dot(&n);
                (d, if d > 0.0 { contact_force.dot(&n) } else { 0.0 })
            }
            (Some(w), _) => {
                let nearest = w.nearest(&a[0].x);
                let d = s.radius[0] - nearest.distance;
                (
                    d,
                    if d > 0.0 {
                        -contact_force.dot(&nearest.normal)
                    } else {
                        0.0
                    },
                )
            }
            (None, None) => {
                // Through the nearest image in a periodic box (the codes dump wrapped positions).
                let d = scene
                    .periodic
                    .map_or(a[1].x - a[0].x, |p| p.separation(&a[0].x, &a[1].x));
                let overlap = s.radius[0] + s.radius[1] - d.norm();
                let n = d.normalize();
                (
                    overlap,
                    if overlap > 0.0 {
                        -contact_force.dot(&n)
                    } else {
                        0.0
                    },
                )
            }
        };
        let mut row = vec![time, overlap, normal_force];
        for field in [|a: &Atom| a.x, |a: &Atom| a.v, |a: &Atom| a.w] {
            for atom in a {
                row.extend(field(atom).iter());
            }
        }
        series.rows.push(row);
    }
    Ok(series)
}

/// `Loop time of T on P procs for S steps with N atoms` from a LIGGGHTS/LAMMPS log.
pub fn loop_time(log: &str) -> Option<f64> {
    log.lines()
        .rev()
        .filter_map(|l| l.strip_prefix("Loop time of "))
        .find_map(|rest| rest.split_whitespace().next()?.parse().ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_dump_and_a_loop_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("dump.txt");
        let frame = |step: u64, x: f64| {
            format!(
                "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n\
                 ITEM: ATOMS {DUMP_COLUMNS}\n1 {x} 0 0 1 0 0 0 0 -1e-5 0 0 0 \n"
            )
        };
        std::fs::write(&path, frame(1, 0.25) + &frame(0, 0.0) + &frame(1, 0.25)).unwrap();
        let frames = read(&path).unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[1].atoms[0].x.x, 0.25);
        assert_eq!(frames[0].atoms[0].f.z, -1e-5);
        let log = "x\nLoop time of 25.3214 on 1 procs for 20000 steps with 10000 atoms, finish time Mon\n";
        assert_eq!(loop_time(log), Some(25.3214));
    }

    #[test]
    fn position_frames_give_each_row_its_clusters() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frames.txt");
        // Three spheres of radius 0.1 in a unit box; at step 10, 1 and 3 touch through x = 0.
        let frame = |step: u64, x3: f64| {
            format!(
                "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n\
                 ITEM: ATOMS {POSITION_COLUMNS}\n3 {x3} 0.5 0.5\n1 0.05 0.5 0.5\n2 0.5 0.5 0.5\n"
            )
        };
        std::fs::write(&path, frame(0, 0.75) + &frame(10, 0.9)).unwrap();
        let frames = read_positions(&path, 3).unwrap();
        assert_eq!(frames[1].1[2].x, 0.9, "sorted by id");
        assert!(read_positions(&path, 4)
            .unwrap_err()
            .contains("expected the atoms 1 to 4"));
        let unit = engine::boundary::PeriodicBox::new(Vec3::zeros(), Vec3::repeat(1.0), [true; 3]);
        let mut cooling = Series::new(&["t", "temperature"]);
        // Rows at steps 0, 10 and 11 (a thermo row with no frame, left out).
        cooling.rows = vec![vec![0.0, 1.0], vec![1.0, 0.5], vec![1.1, 0.4]];
        let s = clusters_of_rows(cooling, &frames, 0.1, &[0.1; 3], Some(&unit)).unwrap();
        assert_eq!(s.rows.len(), 2);
        assert_eq!(s.column("clusters").unwrap(), vec![3.0, 2.0]);
        assert_eq!(s.column("largest_cluster").unwrap(), vec![1.0, 2.0]);
    }
}
