//! The macroscopic response of a biaxial box: strains, stresses and the angles and moduli that
//! characterise them.
//!
//! Conventions (compression positive, as in soil mechanics and Luding's biaxial papers):
//! - the axial axis is that of the strain-controlled wall, the lateral axis that of the first
//!   stress-controlled wall; the out-of-plane axis is y (the 2D discs lie in the x–z plane);
//! - strains are engineering strains of the box: ε_a = (H₀ − H)/H₀, ε_l = (W₀ − W)/W₀,
//!   ε_v = (V₀ − V)/V₀ (dilation makes ε_v fall);
//! - wall stresses σ = −F·n/A, with F the particles' force on the wall, n its normal and A its
//!   current face area; σ_a on the axial wall, σ_l on the lateral one;
//! - the deviatoric stress is the Mohr radius q = (σ_a − σ_l)/2 and the mean stress
//!   p = (σ_a + σ_l)/2 of the plane of deformation, so sin φ = q/p (Mohr–Coulomb, no cohesion);
//! - the dilatancy angle is sin ψ = −dε_v/dε_D with ε_D = ε_a − ε_l (physics.md §3);
//! - the Poisson ratio is ν = −dε_l/dε_a and the modulus E = d(σ_a − σ_l)/dε_a, both from the
//!   initial slope (ε_a ≤ [`INITIAL_STRAIN`]).

use crate::series::Series;
use engine::simulation::Scene;
use engine::wall::Wall;
use engine::wall::WallControl;
use std::collections::BTreeMap;

/// The columns every code writes for a biaxial case.
pub const COLUMNS: [&str; 11] = [
    "t",
    "axial_strain",
    "lateral_strain",
    "volumetric_strain",
    "width",
    "depth",
    "height",
    "axial_stress",
    "lateral_stress",
    "deviatoric_stress",
    "mean_stress",
];

/// The further columns the engine writes (contact stress, energies, rotation, coordination and
/// the fabric of [`super::fabric`], from its own contacts).
pub const ENGINE_COLUMNS: [&str; 14] = [
    "contact_stress_xx",
    "contact_stress_yy",
    "contact_stress_zz",
    "contact_stress_xz",
    "kinetic_energy",
    "rotational_energy",
    "elastic_energy",
    "mean_rotation",
    "mean_abs_rotation",
    "coordination",
    "fabric_xx",
    "fabric_yy",
    "fabric_zz",
    "fabric_anisotropy",
];

/// The engine's column of the contact stress tensor's diagonal component along an axis.
pub fn contact_stress_column(axis: usize) -> &'static str {
    [
        "contact_stress_xx",
        "contact_stress_yy",
        "contact_stress_zz",
    ][axis]
}

/// The "large strain" window, as fractions of the largest axial strain: late in the run, but
/// before a cosine-driven wall slows down to rest (where the stress relaxes).
pub const LARGE_STRAIN: [f64; 2] = [0.6, 0.9];

/// The initial-slope range of the axial strain.
pub const INITIAL_STRAIN: f64 = 2.5e-3;

/// The walls of the box and its control axes.
#[derive(Clone, Debug, PartialEq)]
pub struct BiaxialBox {
    pub two_d: bool,
    /// Per axis, the indices of the lower (normal +e) and upper (normal −e) wall.
    pub pairs: [Option<[usize; 2]>; 3],
    pub axial_axis: usize,
    pub lateral_axis: usize,
    pub axial_wall: usize,
    pub lateral_wall: usize,
    /// The pressure on the lateral wall at t = 0 [Pa].
    pub pressure: f64,
}

impl BiaxialBox {
    /// The box of a scene; fails unless the scene is a closed axis-aligned box with one
    /// strain-controlled and a stress-controlled wall.
    pub fn of(scene: &Scene) -> Result<Self, String> {
        let two_d = scene.dimension == engine::dimension::Dimension::Two;
        let mut pairs = [None; 3];
        for (a, pair) in pairs.iter_mut().enumerate() {
            let find = |sign: f64| {
                scene
                    .walls
                    .iter()
                    .position(|w| w.axis() == Some(a) && w.normal[a] * sign > 0.0)
            };
            if let (Some(lo), Some(hi)) = (find(1.0), find(-1.0)) {
                *pair = Some([lo, hi]);
            }
        }
        let control = |want: fn(&WallControl) -> bool| {
            scene
                .wall_controls
                .iter()
                .position(want)
                .ok_or("a biaxial box needs a strain- and a stress-controlled wall")
        };
        // The axial wall is the strain-controlled one, or (a load-controlled cyclic box) the
        // one whose pressure cycles; the lateral one the first other stress-controlled wall.
        let axial_wall = control(|c| matches!(c, WallControl::Prescribed(_)))
            .or_else(|_| control(WallControl::cycles_pressure))?;
        let lateral_wall =
            control(|c| matches!(c, WallControl::Stress(_)) && !c.cycles_pressure())?;
        let axis = |k: usize| {
            scene.walls[k]
                .axis()
                .ok_or("box walls must be axis-aligned")
        };
        let pressure = match &scene.wall_controls[lateral_wall] {
            WallControl::Stress(s) => s.pressure.at(0.0),
            _ => 0.0,
        };
        let b = BiaxialBox {
            two_d,
            pairs,
            axial_axis: axis(axial_wall)?,
            lateral_axis: axis(lateral_wall)?,
            axial_wall,
            lateral_wall,
            pressure,
        };
        for a in 0..3 {
            if b.pairs[a].is_none() && !(two_d && a == 1) {
                return Err(format!("the box has no pair of walls across axis {a}"));
            }
        }
        Ok(b)
    }

    /// The box's extents along x, y, z [m]; 1 along y in 2D (unit thickness).
    pub fn spans(&self, walls: &[Wall]) -> [f64; 3] {
        [0, 1, 2].map(|a| match self.pairs[a] {
            Some([lo, hi]) => walls[hi].point[a] - walls[lo].point[a],
            None => 1.0,
        })
    }

    /// The face area of wall k for these spans.
    pub fn face_area(&self, walls: &[Wall], k: usize, spans: &[f64; 3]) -> f64 {
        let a = walls[k].axis().unwrap_or(0);
        (0..3).filter(|&b| b != a).map(|b| spans[b]).product()
    }

    /// σ = −F·n/A of wall k [Pa], F the particles' force on it.
    pub fn wall_stress(
        &self,
        walls: &[Wall],
        forces: &[engine::Vec3],
        k: usize,
        spans: &[f64; 3],
    ) -> f64 {
        -forces[k].dot(&walls[k].normal) / self.face_area(walls, k, spans)
    }

    /// The shared columns of one row, from the walls, their forces and the initial spans.
    pub fn row(
        &self,
        time: f64,
        walls: &[Wall],
        forces: &[engine::Vec3],
        spans0: &[f64; 3],
    ) -> Vec<f64> {
        let spans = self.spans(walls);
        let strain = |a: usize| (spans0[a] - spans[a]) / spans0[a];
        let v0: f64 = spans0.iter().product();
        let v: f64 = spans.iter().product();
        let sa = self.wall_stress(walls, forces, self.axial_wall, &spans);
        let sl = self.wall_stress(walls, forces, self.lateral_wall, &spans);
        vec![
            time,
            strain(self.axial_axis),
            strain(self.lateral_axis),
            (v0 - v) / v0,
            spans[0],
            spans[1],
            spans[2],
            sa,
            sl,
            0.5 * (sa - sl),
            0.5 * (sa + sl),
        ]
    }
}

/// `lateral_pressure`, |⟨σ_l⟩/p − 1|, and (where the series has the engine's contact stress)
/// `wall_stress_balance`, |⟨σ_c − σ_wall⟩|/p, the larger of the axial and lateral one, each a
/// mean over `rows`; nothing without a pressure.
pub(crate) fn wall_balance(
    series: &Series,
    geometry: &BiaxialBox,
    rows: &[usize],
    out: &mut BTreeMap<String, f64>,
) -> Result<(), String> {
    let p = geometry.pressure;
    if !(p > 0.0) {
        return Ok(());
    }
    let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
    let (sa, sl) = (col("axial_stress")?, col("lateral_stress")?);
    let n = rows.len().max(1) as f64;
    let mean_l = rows.iter().map(|&k| sl[k]).sum::<f64>() / n;
    out.insert("lateral_pressure".into(), (mean_l / p - 1.0).abs());
    // The engine's contact stress against the wall stresses (quasi-static equilibrium).
    let contact = |axis: usize| series.column(contact_stress_column(axis));
    if let (Some(ca), Some(cl)) = (contact(geometry.axial_axis), contact(geometry.lateral_axis)) {
        let gap =
            |c: &[f64], w: &[f64]| (rows.iter().map(|&k| c[k] - w[k]).sum::<f64>() / n / p).abs();
        out.insert(
            "wall_stress_balance".into(),
            gap(&ca, &sa).max(gap(&cl, &sl)),
        );
    }
    Ok(())
}

/// Least-squares slope of y against x.
pub(crate) fn slope(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    if x.len() < 3 {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The measurements of a biaxial series:
/// - `peak_friction_angle` [°]: asin of the largest q/p;
/// - `residual_friction_angle` [°]: asin of the mean q/p over the large-strain window
///   ([`LARGE_STRAIN`] of the largest axial strain);
/// - `peak_deviatoric_stress`, `residual_deviatoric_stress` [Pa]: the same for q;
/// - `strain_at_peak`;
/// - `dilatancy_angle` [°]: asin(−dε_v/dε_D), the slope fitted from the peak to the end;
/// - `poisson_ratio` and `initial_modulus` [Pa]: the initial slopes (ε_a ≤ 0.25 %);
/// - `lateral_pressure`: |⟨σ_l⟩/p − 1| after the first 1 % of axial strain, how well the
///   stress-controlled wall held its pressure on average;
/// - `wall_stress_balance` (engine): |⟨σ_c − σ_wall⟩|/p over the same rows, the larger of the
///   axial and lateral one, σ_c the contact stress tensor's component. The two differ at any
///   instant by (1/V)·Σ m·a⊗x (the virial of the particles' accelerations), which averages out
///   over a run that starts and ends at rest; the instantaneous difference does not (stick–slip).
pub fn measure(series: &Series, geometry: &BiaxialBox) -> Result<BTreeMap<String, f64>, String> {
    let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
    let (ea, el, ev) = (
        col("axial_strain")?,
        col("lateral_strain")?,
        col("volumetric_strain")?,
    );
    let (q, p, sl) = (
        col("deviatoric_stress")?,
        col("mean_stress")?,
        col("lateral_stress")?,
    );
    let e_max = ea.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(e_max > 4.0 * INITIAL_STRAIN) {
        return Err(format!(
            "the axial strain reaches only {e_max:.3e}; a biaxial run needs several times {INITIAL_STRAIN}"
        ));
    }
    let mut out = BTreeMap::new();
    let ratio: Vec<f64> = q.iter().zip(&p).map(|(q, p)| q / p).collect();
    let (k_peak, r_peak) = ratio
        .iter()
        .enumerate()
        .filter(|(k, _)| ea[*k] > INITIAL_STRAIN)
        .fold(
            (0, f64::NEG_INFINITY),
            |m, (k, r)| if *r > m.1 { (k, *r) } else { m },
        );
    let deg = |s: f64| s.clamp(-1.0, 1.0).asin().to_degrees();
    out.insert("peak_friction_angle".into(), deg(r_peak));
    out.insert("strain_at_peak".into(), ea[k_peak]);
    let q_peak = (0..q.len())
        .filter(|&k| ea[k] > INITIAL_STRAIN)
        .map(|k| q[k])
        .fold(f64::NEG_INFINITY, f64::max);
    out.insert("peak_deviatoric_stress".into(), q_peak);
    let late: Vec<usize> = (0..ea.len())
        .filter(|&k| ea[k] >= LARGE_STRAIN[0] * e_max && ea[k] <= LARGE_STRAIN[1] * e_max)
        .collect();
    let mean = |v: &[f64]| late.iter().map(|&k| v[k]).sum::<f64>() / late.len() as f64;
    out.insert("residual_friction_angle".into(), deg(mean(&ratio)));
    out.insert("residual_deviatoric_stress".into(), mean(&q));
    let after: Vec<usize> = (k_peak..ea.len()).collect();
    let ed: Vec<f64> = after.iter().map(|&k| ea[k] - el[k]).collect();
    let evs: Vec<f64> = after.iter().map(|&k| ev[k]).collect();
    if let Some(s) = slope(&ed, &evs) {
        out.insert("dilatancy_angle".into(), deg(-s));
    }
    let early: Vec<usize> = (0..ea.len()).filter(|&k| ea[k] <= INITIAL_STRAIN).collect();
    let pick = |v: &[f64]| early.iter().map(|&k| v[k]).collect::<Vec<_>>();
    let (ea0, el0) = (pick(&ea), pick(&el));
    let diff: Vec<f64> = early.iter().map(|&k| 2.0 * q[k]).collect();
    if let Some(s) = slope(&ea0, &el0) {
        out.insert("poisson_ratio".into(), -s);
    }
    if let Some(s) = slope(&ea0, &diff) {
        out.insert("initial_modulus".into(), s);
    }
    let held: Vec<usize> = (0..sl.len()).filter(|&k| ea[k] > 0.01).collect();
    wall_balance(series, geometry, &held, &mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic response with known angles: q/p rising to sin 30° at ε_a = 2 %, settling at
    /// sin 20° from 5.5 %; ε_l = −ν·ε_a at first, then dε_v = −0.2·dε_D (sin ψ = 0.2).
    #[test]
    fn angles_and_slopes_of_a_synthetic_curve() {
        let mut rows = Vec::new();
        let p = 100.0;
        let (nu, modulus) = (0.3, 5.0e3);
        let r_end = 20f64.to_radians().sin();
        let q0 = 0.5 * modulus * INITIAL_STRAIN;
        let r0 = q0 / (p + q0);
        let (mut el_prev, mut ea_prev, mut ev_prev) = (0.0, 0.0, 0.0);
        for k in 0..=4000 {
            let ea = 0.1 * k as f64 / 4000.0;
            let q = if ea <= INITIAL_STRAIN {
                0.5 * modulus * ea
            } else {
                let r = if ea <= 0.02 {
                    r0 + (0.5 - r0) * (ea - INITIAL_STRAIN) / (0.02 - INITIAL_STRAIN)
                } else if ea < 0.055 {
                    0.5 + (r_end - 0.5) * (ea - 0.02) / 0.035
                } else {
                    r_end
                };
                r * p / (1.0 - r)
            };
            let sa = p + 2.0 * q;
            let (el, ev) = if ea <= 0.02 + 1e-12 {
                (-nu * ea, ea * (1.0 - nu))
            } else {
                // dε_v = dε_a + dε_l = −0.2·(dε_a − dε_l)  ⇒  dε_l = −1.2/0.8·dε_a.
                let dea = ea - ea_prev;
                let del = -1.5 * dea;
                (el_prev + del, ev_prev + dea + del)
            };
            el_prev = el;
            ea_prev = ea;
            ev_prev = ev;
            rows.push(vec![ea, el, ev, sa, p, q, p + q]);
        }
        let series = Series {
            columns: [
                "axial_strain",
                "lateral_strain",
                "volumetric_strain",
                "axial_stress",
                "lateral_stress",
                "deviatoric_stress",
                "mean_stress",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        };
        let geometry = BiaxialBox {
            two_d: true,
            pairs: [Some([0, 1]), None, Some([2, 3])],
            axial_axis: 2,
            lateral_axis: 0,
            axial_wall: 3,
            lateral_wall: 1,
            pressure: p,
        };
        let m = measure(&series, &geometry).unwrap();
        assert!((m["peak_friction_angle"] - 30.0).abs() < 1e-9, "{m:?}");
        assert!((m["strain_at_peak"] - 0.02).abs() < 1e-12);
        assert!((m["residual_friction_angle"] - 20.0).abs() < 1e-9, "{m:?}");
        assert!(
            (m["dilatancy_angle"] - 0.2f64.asin().to_degrees()).abs() < 1e-9,
            "{m:?}"
        );
        assert!((m["poisson_ratio"] - nu).abs() < 1e-9, "{m:?}");
        assert!(
            (m["initial_modulus"] - modulus).abs() < 1e-6 * modulus,
            "{m:?}"
        );
        assert!(m["lateral_pressure"] < 1e-12);
    }
}
