//! The sintering law's tables: the temperature program T(t) (and the adhesion program a(t),
//! of the same form) and the stiffness factors s_i(T), each piecewise linear between its rows
//! and held beyond them (see [`super::sintering`]).

use crate::contact::param::ParamError;
use serde::Deserialize;

/// Most rows a [`Program`] or [`Targets`] table holds.
pub const MAX_ROWS: usize = 16;

/// The temperature program T(t): `[[t (s), T (K)], …]`, times non-decreasing.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(try_from = "Vec<[f64; 2]>")]
pub struct Program {
    points: [[f64; 2]; MAX_ROWS],
    len: usize,
}

/// The stiffness factors s_i(T): `[[T (K), s1, s2, sc], …]`, temperatures increasing.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(try_from = "Vec<[f64; 4]>")]
pub struct Targets {
    rows: [[f64; 4]; MAX_ROWS],
    len: usize,
}

fn rows<const C: usize>(v: Vec<[f64; C]>) -> Result<([[f64; C]; MAX_ROWS], usize), String> {
    if v.is_empty() || v.len() > MAX_ROWS {
        return Err(format!("expected 1 to {MAX_ROWS} rows, got {}", v.len()));
    }
    let mut out = [[0.0; C]; MAX_ROWS];
    out[..v.len()].copy_from_slice(&v);
    Ok((out, v.len()))
}

impl TryFrom<Vec<[f64; 2]>> for Program {
    type Error = String;
    fn try_from(v: Vec<[f64; 2]>) -> Result<Self, String> {
        let (points, len) = rows(v)?;
        Ok(Program { points, len })
    }
}

impl TryFrom<Vec<[f64; 4]>> for Targets {
    type Error = String;
    fn try_from(v: Vec<[f64; 4]>) -> Result<Self, String> {
        let (rows, len) = rows(v)?;
        Ok(Targets { rows, len })
    }
}

/// y(x) on the polyline through `points` (x non-decreasing), held beyond the ends; at a jump
/// (two equal x) the later value holds just after it, the earlier one at it.
fn polyline<const C: usize>(points: &[[f64; C]], x: f64, column: usize) -> f64 {
    let first = &points[0];
    if x <= first[0] {
        return first[column];
    }
    for w in points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if x <= b[0] {
            if b[0] == a[0] {
                return b[column];
            }
            return a[column] + (b[column] - a[column]) * (x - a[0]) / (b[0] - a[0]);
        }
    }
    points[points.len() - 1][column]
}

impl Program {
    /// A program from its points (checked by [`Program::validate`]).
    pub fn new(points: &[[f64; 2]]) -> Result<Self, String> {
        Program::try_from(points.to_vec())
    }

    pub fn points(&self) -> &[[f64; 2]] {
        &self.points[..self.len]
    }

    /// T(t) [K].
    pub fn at(&self, t: f64) -> f64 {
        polyline(self.points(), t, 1)
    }

    /// T just after t: T(t) but at a jump, where it is the later value.
    pub fn after(&self, t: f64) -> f64 {
        let p = self.points();
        p.iter()
            .rposition(|q| q[0] == t)
            .map_or_else(|| self.at(t), |k| p[k][1])
    }

    /// Checks a temperature program: finite times in order, temperatures above 0 K.
    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        self.validate_as("temperature", "a temperature in K above 0", |v| v > 0.0)
    }

    /// Checks a program named `field` whose values must satisfy `valid` (described by `what`).
    pub(crate) fn validate_as(
        &self,
        field: &'static str,
        what: &str,
        valid: impl Fn(f64) -> bool,
    ) -> Result<(), ParamError> {
        let p = self.points();
        for (k, [t, value]) in p.iter().enumerate() {
            if !(t.is_finite() && value.is_finite() && valid(*value)) {
                return Err(ParamError::new(
                    field,
                    format!(
                        "row {}: expected a time in s and {what}, got [{t}, {value}]",
                        k + 1
                    ),
                ));
            }
        }
        if let Some(k) = (1..p.len()).find(|&k| p[k][0] < p[k - 1][0]) {
            return Err(ParamError::new(
                field,
                format!(
                    "row {}: expected times in order, got {} after {}",
                    k + 1,
                    p[k][0],
                    p[k - 1][0]
                ),
            ));
        }
        Ok(())
    }
}

impl Targets {
    /// A table from its rows (checked by [`Targets::validate`]).
    pub fn new(rows: &[[f64; 4]]) -> Result<Self, String> {
        Targets::try_from(rows.to_vec())
    }

    pub fn rows(&self) -> &[[f64; 4]] {
        &self.rows[..self.len]
    }

    /// (s1, s2, sc) at temperature T.
    pub fn at(&self, temperature: f64) -> [f64; 3] {
        let r = self.rows();
        [1, 2, 3].map(|c| polyline(r, temperature, c))
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        let r = self.rows();
        for (k, row) in r.iter().enumerate() {
            let [t, s1, s2, sc] = *row;
            let positive = |x: f64| x.is_finite() && x > 0.0;
            let valid = positive(t) && positive(s1) && positive(s2) && sc.is_finite() && sc >= 0.0;
            if !valid {
                return Err(ParamError::new(
                    "stiffness",
                    format!(
                        "row {}: expected [T in K > 0, k1 factor > 0, k2_max factor > 0, kc factor ≥ 0], got {row:?}",
                        k + 1
                    ),
                ));
            }
        }
        if let Some(k) = (1..r.len()).find(|&k| r[k][0] <= r[k - 1][0]) {
            return Err(ParamError::new(
                "stiffness",
                format!(
                    "row {}: expected increasing temperatures, got {} after {}",
                    k + 1,
                    r[k][0],
                    r[k - 1][0]
                ),
            ));
        }
        Ok(())
    }
}
