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
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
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
        if cols.join(" ") != DUMP_COLUMNS {
            return Err(bad(n4, &format!("expected columns `{DUMP_COLUMNS}`")));
        }
        let mut atoms = Vec::with_capacity(count);
        for _ in 0..count {
            let (na, row) = lines.next().ok_or_else(|| bad(n4, "truncated atoms"))?;
            let v: Vec<f64> = row
                .split_whitespace()
                .map(|t| t.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad(na, "bad number"))?;
            if v.len() != 13 {
                return Err(bad(na, "expected 13 columns"));
            }
            atoms.push(Atom {
                id: v[0] as usize,
                x: Vec3::new(v[1], v[2], v[3]),
                v: Vec3::new(v[4], v[5], v[6]),
                f: Vec3::new(v[7], v[8], v[9]),
                w: Vec3::new(v[10], v[11], v[12]),
            });
        }
        atoms.sort_by_key(|a| a.id);
        frames.push(Frame { step, atoms });
    }
    frames.sort_by_key(|f| f.step);
    frames.dedup_by_key(|f| f.step);
    if frames.is_empty() {
        return Err(format!("{}: no dumped steps", path.display()));
    }
    Ok(frames)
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
        let (overlap, normal_force) = match scene.walls.first() {
            Some(w) => {
                let d = s.radius[0] - w.distance(&a[0].x);
                (
                    d,
                    if d > 0.0 {
                        contact_force.dot(&w.normal)
                    } else {
                        0.0
                    },
                )
            }
            None => {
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
        let mut row = vec![frame.step as f64 * scene.dt, overlap, normal_force];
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
}
