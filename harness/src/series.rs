//! Time series: named columns of numbers, one row per output step, written as CSV.
//!
//! Every backend writes the same schema, so the measurements and comparisons never know which
//! code produced a series. Two-body series have the columns `t`, `overlap`, `normal_force`,
//! the bodies' positions `x1 y1 z1 [x2 y2 z2]`, velocities `v1x v1y v1z [v2x v2y v2z]` and
//! angular velocities `w1x w1y w1z [w2x w2y w2z]`.

use std::fs::File;
use std::io::Write;
use std::path::Path;

/// A table of named columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    pub fn new(columns: &[&str]) -> Self {
        Series {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// The index of a column.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A whole column, copied.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.index(name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// Reads a CSV written by [`SeriesWriter`] or by a backend parser.
    pub fn read_csv(path: &Path) -> Result<Series, String> {
        let mut reader =
            csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let columns: Vec<String> = reader
            .headers()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for (n, record) in reader.records().enumerate() {
            let record = record.map_err(|e| format!("{}: {e}", path.display()))?;
            let row = record
                .iter()
                .map(|v| v.trim().parse::<f64>())
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| format!("{}: row {}: {e}", path.display(), n + 1))?;
            rows.push(row);
        }
        Ok(Series { columns, rows })
    }

    /// Writes the whole series as CSV.
    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        let mut w = SeriesWriter::create(path, &self.columns)?;
        for r in &self.rows {
            w.write(r)?;
        }
        w.flush()
    }
}

/// Writes series rows to a CSV file as they come, so that a run that stops early keeps what it
/// already produced.
/// The header is on disk at once, and the rows at least once a second ([`FLUSH_EVERY`]): a run
/// that is killed outright loses a second of rows at most.
pub struct SeriesWriter {
    out: std::io::BufWriter<File>,
    flushed: std::time::Instant,
}

/// How often the rows are flushed to disk.
pub const FLUSH_EVERY: std::time::Duration = std::time::Duration::from_secs(1);

impl SeriesWriter {
    pub fn create(path: &Path, columns: &[String]) -> std::io::Result<Self> {
        let mut out = std::io::BufWriter::new(File::create(path)?);
        writeln!(out, "{}", columns.join(","))?;
        out.flush()?;
        Ok(SeriesWriter {
            out,
            flushed: std::time::Instant::now(),
        })
    }

    /// Appends a row; numbers are written with round-trip precision.
    pub fn write(&mut self, row: &[f64]) -> std::io::Result<()> {
        let mut first = true;
        for v in row {
            if !first {
                self.out.write_all(b",")?;
            }
            first = false;
            write!(self.out, "{v:e}")?;
        }
        self.out.write_all(b"\n")?;
        if self.flushed.elapsed() >= FLUSH_EVERY {
            self.flushed = std::time::Instant::now();
            self.out.flush()?;
        }
        Ok(())
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.csv");
        let mut s = Series::new(&["t", "overlap"]);
        s.rows.push(vec![0.0, -2.0e-6]);
        s.rows.push(vec![1.0e-7, 0.1 + 0.2]);
        s.write_csv(&path).unwrap();
        assert_eq!(Series::read_csv(&path).unwrap(), s);
        assert_eq!(s.column("overlap").unwrap()[1], 0.1 + 0.2);
    }
}
