//! Per-particle frames, and how far each code's particles are from the engine's.
//!
//! `dembench run CASE --particles N` has every code that can write them leave
//! `<code>/particles.csv`: one row per particle per frame, at steps 0, s, 2s, … (s = steps/N,
//! at least 1), in id order, with the columns `step, t, id, x, y, z, vx, vy, vz` (ids from 1, in
//! the case's particle order, as the data files number them; SI units, full precision). The
//! engine writes it as it runs; LIGGGHTS and LAMMPS dump `particles.txt` (`dump custom … id x y
//! z vx vy vz`, sorted by id) and the harness converts it. YADE writes none.
//!
//! `dembench particles DIR` joins each code's frames with the engine's by (step, id) and gives
//! per frame: the particles matched, the largest and the RMS distance |Δx| between a particle
//! and its engine twin, and the same for |Δv|. It writes `particles-vs-engine.csv` and a plot of
//! the largest |Δx| against time, each code in its colour. In a chaotic bulk case the distance
//! grows from round-off to the particle size; the time it takes is the case's horizon of
//! trajectory agreement, which the codes' bulk comparisons are built to live with.

use engine::observe::StepView;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The file of a code's frames, in its folder.
pub const FILE: &str = "particles.csv";

/// Its header.
pub const HEADER: &str = "step,t,id,x,y,z,vx,vy,vz";

/// The columns LIGGGHTS and LAMMPS dump to `particles.txt`.
pub const DUMP_COLUMNS: &str = "id x y z vx vy vz";

/// The LIGGGHTS and LAMMPS dump file.
pub const DUMP_FILE: &str = "particles.txt";

/// The steps between frames for N frames over a run of `steps`.
pub fn every(steps: u64, frames: u64) -> u64 {
    (steps / frames.max(1)).max(1)
}

/// The steps between a case's particle frames, when `--particles` asked for them.
pub fn every_for(built: &crate::case::build::BuiltCase) -> Option<u64> {
    built.particle_frames.map(|n| every(built.scene.steps, n))
}

/// One particle in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub step: u64,
    pub t: f64,
    pub id: u64,
    pub x: [f64; 3],
    pub v: [f64; 3],
}

fn line(out: &mut impl std::io::Write, r: &Row) -> std::io::Result<()> {
    // `{:?}` of an f64 is the shortest text that reads back to the same value.
    writeln!(
        out,
        "{},{:?},{},{:?},{:?},{:?},{:?},{:?},{:?}",
        r.step, r.t, r.id, r.x[0], r.x[1], r.x[2], r.v[0], r.v[1], r.v[2]
    )
}

/// Writes the engine's frames as it runs.
pub struct FrameWriter {
    out: std::io::BufWriter<std::fs::File>,
    every: u64,
}

impl FrameWriter {
    pub fn new(dir: &Path, every: u64) -> std::io::Result<FrameWriter> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(dir.join(FILE))?);
        writeln!(out, "{HEADER}")?;
        Ok(FrameWriter { out, every })
    }

    pub fn observe(&mut self, view: &StepView<'_>) -> std::io::Result<()> {
        if !view.step.is_multiple_of(self.every) {
            return Ok(());
        }
        let s = view.state;
        // In the scene's order (ids from 1), wherever the engine keeps each particle now: a
        // scene from 4096 particles is sorted in space at each neighbour-list rebuild.
        for k in 0..s.len() {
            let i = view.index(k);
            let (x, v) = (s.position[i], s.velocity[i]);
            let row = Row {
                step: view.step,
                t: view.time,
                id: k as u64 + 1,
                x: [x.x, x.y, x.z],
                v: [v.x, v.y, v.z],
            };
            line(&mut self.out, &row)?;
        }
        Ok(())
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// Writes `dir/particles.csv` from the frames of a LIGGGHTS or LAMMPS `particles.txt`, as
/// (step, rows of [`DUMP_COLUMNS`]) in id order (t = step·Δt).
pub fn from_dump(dir: &Path, frames: Vec<(u64, Vec<Vec<f64>>)>, dt: f64) -> Result<(), String> {
    let path = dir.join(FILE);
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| format!("{}: {e}", path.display());
    writeln!(out, "{HEADER}").map_err(io)?;
    for (step, atoms) in frames {
        for a in atoms {
            let row = Row {
                step,
                t: step as f64 * dt,
                id: a[0] as u64,
                x: [a[1], a[2], a[3]],
                v: [a[4], a[5], a[6]],
            };
            line(&mut out, &row).map_err(io)?;
        }
    }
    out.flush().map_err(io)
}

/// Column `i` of a record, parsed; else which field, and what it should be.
fn field<T: std::str::FromStr>(
    record: &csv::StringRecord,
    i: usize,
    expected: &str,
) -> Result<T, String> {
    record.get(i).and_then(|s| s.parse().ok()).ok_or_else(|| {
        let name = HEADER.split(',').nth(i).unwrap_or("?");
        format!("field `{name}`: expected {expected}")
    })
}

/// Reads a `particles.csv` (the csv path: the csv crate, row by row).
pub fn read(path: &Path) -> Result<Vec<Row>, String> {
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header = reader
        .headers()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .iter()
        .collect::<Vec<_>>()
        .join(",");
    if header != HEADER {
        return Err(format!(
            "{}: line 1: expected the header `{HEADER}`",
            path.display()
        ));
    }
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let bad = |what: &str| format!("{}: line {}: {what}", path.display(), k + 2);
        let record = record.map_err(|e| bad(&e.to_string()))?;
        let f = |i: usize| field::<f64>(&record, i, "a number").map_err(|e| bad(&e));
        let int = |i: usize| field::<u64>(&record, i, "a whole number").map_err(|e| bad(&e));
        rows.push(Row {
            step: int(0)?,
            t: f(1)?,
            id: int(2)?,
            x: [f(3)?, f(4)?, f(5)?],
            v: [f(6)?, f(7)?, f(8)?],
        });
    }
    Ok(rows)
}

/// How far one frame of a code is from the reference's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameError {
    pub step: u64,
    pub t: f64,
    /// Particles in both frames.
    pub matched: usize,
    /// The largest and the RMS |Δx| [m] and |Δv| [m/s] over the matched particles.
    pub max_dx: f64,
    pub rms_dx: f64,
    pub max_dv: f64,
    pub rms_dv: f64,
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Joins `other` with `reference` by (step, id), frame by frame: both sorted by (step, id), as
/// the writers leave them (sorted here otherwise), then merged in one pass.
pub fn compare(reference: &[Row], other: &[Row]) -> Vec<FrameError> {
    let sorted = |rows: &[Row]| -> Vec<Row> {
        let mut v = rows.to_vec();
        if !v
            .windows(2)
            .all(|w| (w[0].step, w[0].id) <= (w[1].step, w[1].id))
        {
            v.sort_by_key(|r| (r.step, r.id));
        }
        v
    };
    let (a, b) = (sorted(reference), sorted(other));
    let mut out: Vec<FrameError> = Vec::new();
    // Per frame: the sums of squares, the maxima and the count.
    let (mut i, mut j) = (0, 0);
    let mut acc: Option<(FrameError, f64, f64)> = None;
    let mut finish = |acc: &mut Option<(FrameError, f64, f64)>| {
        if let Some((mut e, sx, sv)) = acc.take() {
            e.rms_dx = (sx / e.matched as f64).sqrt();
            e.rms_dv = (sv / e.matched as f64).sqrt();
            out.push(e);
        }
    };
    while i < a.len() && j < b.len() {
        let (ka, kb) = ((a[i].step, a[i].id), (b[j].step, b[j].id));
        if ka < kb {
            i += 1;
            continue;
        }
        if kb < ka {
            j += 1;
            continue;
        }
        let (dx, dv) = (distance(&a[i].x, &b[j].x), distance(&a[i].v, &b[j].v));
        if acc.as_ref().is_some_and(|(e, _, _)| e.step != a[i].step) {
            finish(&mut acc);
        }
        let (e, sx, sv) = acc.get_or_insert((
            FrameError {
                step: a[i].step,
                t: a[i].t,
                matched: 0,
                max_dx: 0.0,
                rms_dx: 0.0,
                max_dv: 0.0,
                rms_dv: 0.0,
            },
            0.0,
            0.0,
        ));
        e.matched += 1;
        e.max_dx = e.max_dx.max(dx);
        e.max_dv = e.max_dv.max(dv);
        *sx += dx * dx;
        *sv += dv * dv;
        i += 1;
        j += 1;
    }
    finish(&mut acc);
    out
}

/// Every code's frames against the engine's, in a run folder.
pub struct RunComparison {
    pub dir: PathBuf,
    /// (code, its frames' errors).
    pub codes: Vec<(String, Vec<FrameError>)>,
    /// Codes whose folder has no frames.
    pub without: Vec<String>,
}

/// Compares every code's `particles.csv` in `dir` with the engine's (the csv path).
pub fn compare_run(dir: &Path) -> Result<RunComparison, String> {
    compare_run_with(dir, |reference, other| {
        Ok(compare(&read(reference)?, &read(other)?))
    })
}

/// Compares every code's `particles.csv` in `dir` with the engine's, each pair of files by
/// `compare_files(engine's, code's)`.
pub fn compare_run_with(
    dir: &Path,
    compare_files: impl Fn(&Path, &Path) -> Result<Vec<FrameError>, String>,
) -> Result<RunComparison, String> {
    let engine = dir.join("engine").join(FILE);
    if !engine.is_file() {
        return Err(format!(
            "{}: no engine frames; run the case with dembench run CASE --particles N --out {}",
            engine.display(),
            dir.display()
        ));
    }
    let mut out = RunComparison {
        dir: dir.to_path_buf(),
        codes: Vec::new(),
        without: Vec::new(),
    };
    let mut folders: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir() && p.join("summary.json").is_file())
        .collect();
    folders.sort();
    for folder in folders {
        let code = folder
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        if code == "engine" {
            continue;
        }
        let path = folder.join(FILE);
        if !path.is_file() {
            out.without.push(code);
            continue;
        }
        out.codes.push((code, compare_files(&engine, &path)?));
    }
    Ok(out)
}

/// Writes `particles-vs-engine.csv` into the run folder (the report's
/// `semilog::particle_distances` draws it).
pub fn write(c: &RunComparison) -> Result<(), String> {
    let mut text = String::from("code,step,t,matched,max_dx,rms_dx,max_dv,rms_dv\n");
    for (code, errors) in &c.codes {
        for e in errors {
            text += &format!(
                "{code},{},{:?},{},{:?},{:?},{:?},{:?}\n",
                e.step, e.t, e.matched, e.max_dx, e.rms_dx, e.max_dv, e.rms_dv
            );
        }
    }
    let path = c.dir.join("particles-vs-engine.csv");
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The comparison as text: per code, its frames with the largest and RMS distances.
pub fn table(c: &RunComparison) -> String {
    let mut s = format!(
        "{:<10} {:>10} {:>12} {:>8} {:>12} {:>12} {:>12} {:>12}\n",
        "code",
        "step",
        "t [s]",
        "matched",
        "max |Δx| m",
        "rms |Δx| m",
        "max |Δv| m/s",
        "rms |Δv| m/s"
    );
    for (code, errors) in &c.codes {
        for e in errors {
            s += &format!(
                "{code:<10} {:>10} {:>12.4e} {:>8} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e}\n",
                e.step, e.t, e.matched, e.max_dx, e.rms_dx, e.max_dv, e.rms_dv
            );
        }
    }
    for code in &c.without {
        s += &format!("{code:<10} wrote no frames (it does not write particles.csv)\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: u64, id: u64, x: f64, v: f64) -> Row {
        Row {
            step,
            t: step as f64 * 1e-3,
            id,
            x: [x, 0.0, 0.0],
            v: [0.0, v, 0.0],
        }
    }

    /// Four particles in two frames; in the second, particle 2 is 3e-3 m and 0.4 m/s off and
    /// particle 4 missing: max = the one offset, RMS = offset/√3, three matched.
    #[test]
    fn the_join_gives_closed_form_statistics() {
        let reference: Vec<Row> = (0..2)
            .flat_map(|s| (1..=4).map(move |id| row(s * 10, id, id as f64, 1.0)))
            .collect();
        let mut other: Vec<Row> = reference.clone();
        other[5].x[0] += 3e-3;
        other[5].v[1] += 0.4;
        other.pop();
        other.reverse();
        let e = compare(&reference, &other);
        assert_eq!(e.len(), 2);
        assert_eq!(
            (e[0].step, e[0].matched, e[0].max_dx, e[0].rms_dv),
            (0, 4, 0.0, 0.0)
        );
        assert_eq!((e[1].step, e[1].matched), (10, 3));
        assert!((e[1].max_dx - 3e-3).abs() < 1e-15, "{:?}", e[1]);
        assert!(
            (e[1].rms_dx - 3e-3 / 3f64.sqrt()).abs() < 1e-15,
            "{:?}",
            e[1]
        );
        assert!(
            (e[1].max_dv - 0.4).abs() < 1e-15 && (e[1].rms_dv - 0.4 / 3f64.sqrt()).abs() < 1e-15
        );
    }

    #[test]
    fn rows_round_trip_through_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let rows = vec![row(0, 1, 0.1, 1.0 / 3.0), row(5, 2, -2.5e-7, 7.0)];
        let mut text = format!("{HEADER}\n").into_bytes();
        for r in &rows {
            line(&mut text, r).unwrap();
        }
        std::fs::write(dir.path().join(FILE), text).unwrap();
        assert_eq!(read(&dir.path().join(FILE)).unwrap(), rows);
        std::fs::write(
            dir.path().join("bad.csv"),
            format!("{HEADER}\n1,0,1,x,0,0,0,0,0\n"),
        )
        .unwrap();
        let e = read(&dir.path().join("bad.csv")).unwrap_err();
        assert!(
            e.contains("bad.csv: line 2: field `x`: expected a number"),
            "{e}"
        );
    }
}
