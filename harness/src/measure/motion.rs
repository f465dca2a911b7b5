//! What a sphere moving on a wall measures, from its series.
//!
//! The direction of motion t̂ is the tangential part of the initial velocity, or of gravity when
//! the sphere starts at rest (an incline). With the wall normal n pointing at the sphere, the
//! rolling axis is n × t̂, and the contact point slips at w = u − r·s, where u = v·t̂ and
//! s = ω·(n × t̂).
//!
//! | motion | quantity | how |
//! |---|---|---|
//! | sliding to rolling | `slip_duration` | first zero of w(t), interpolated |
//! | | `slip_deceleration` | −slope of u(t), least squares over 10–90 % of the slip |
//! | | `rolling_speed` | mean u over the last 20 % of the run |
//! | incline | `acceleration`, `angular_acceleration` | slopes of u(t) and s(t) over 20–100 % of the run |
//! | rolling resistance | `deceleration` | −slope of u(t) from 5 % of the run until u < 0.2·u0 |
//! | torsion resistance | `angular_deceleration` | −slope of ω·n from 5 % of the run until ω·n < 0.2·ω0 |

use crate::case::schema::MotionKind;
use crate::series::Series;
use engine::simulation::Scene;
use engine::Vec3;
use std::collections::BTreeMap;

/// The directions and radius a motion is measured with.
#[derive(Clone, Copy, Debug)]
pub struct MotionGeometry {
    /// The wall normal, towards the sphere.
    pub normal: Vec3,
    /// t̂, in the wall plane.
    pub direction: Vec3,
    /// n × t̂.
    pub axis: Vec3,
    pub radius: f64,
}

fn tangential(v: Vec3, n: Vec3) -> Vec3 {
    v - v.dot(&n) * n
}

impl MotionGeometry {
    /// The geometry of a one-sphere, one-wall scene: the plane's normal, or a mesh floor's
    /// (its first triangle's, turned towards the sphere).
    pub fn of(scene: &Scene) -> Self {
        let n = match (scene.walls.first(), scene.meshes.first()) {
            (Some(w), _) => w.normal,
            (None, Some(m)) => {
                crate::case::build::facing_normal(&m.corners(0), &scene.particles.position[0])
            }
            (None, None) => Vec3::z(),
        };
        let v0 = tangential(scene.particles.velocity[0], n);
        let g = tangential(scene.gravity, n);
        let fallback = tangential(Vec3::x(), n)
            .try_normalize(1e-12)
            .unwrap_or(Vec3::y());
        let direction = v0
            .try_normalize(1e-12)
            .or_else(|| g.try_normalize(1e-12))
            .unwrap_or(fallback);
        MotionGeometry {
            normal: n,
            direction,
            axis: n.cross(&direction),
            radius: scene.particles.radius[0],
        }
    }
}

/// Least-squares slope of y(t) over the rows where `keep` holds.
fn slope(t: &[f64], y: &[f64], keep: impl Fn(usize) -> bool) -> Result<f64, String> {
    let idx: Vec<usize> = (0..t.len()).filter(|&k| keep(k)).collect();
    if idx.len() < 3 {
        return Err("too few rows in the fit window; run longer or output more often".into());
    }
    let n = idx.len() as f64;
    let mt = idx.iter().map(|&k| t[k]).sum::<f64>() / n;
    let my = idx.iter().map(|&k| y[k]).sum::<f64>() / n;
    let sty: f64 = idx.iter().map(|&k| (t[k] - mt) * (y[k] - my)).sum();
    let stt: f64 = idx.iter().map(|&k| (t[k] - mt).powi(2)).sum();
    Ok(sty / stt)
}

fn vectors(series: &Series, prefix: &str) -> Result<Vec<Vec3>, String> {
    let cols = ["x", "y", "z"].map(|a| format!("{prefix}{a}")).map(|c| {
        series
            .index(&c)
            .ok_or(format!("the series has no column `{c}`"))
    });
    let [a, b, c] = [cols[0].clone()?, cols[1].clone()?, cols[2].clone()?];
    Ok(series
        .rows
        .iter()
        .map(|r| Vec3::new(r[a], r[b], r[c]))
        .collect())
}

/// Measures the quantities of a motion case.
pub fn measure(
    series: &Series,
    g: &MotionGeometry,
    kind: MotionKind,
) -> Result<BTreeMap<String, f64>, String> {
    let t = series.column("t").ok_or("the series has no column `t`")?;
    let v = vectors(series, "v1")?;
    let w = vectors(series, "w1")?;
    let end = *t.last().ok_or("empty series")?;
    let u: Vec<f64> = v.iter().map(|v| v.dot(&g.direction)).collect();
    let s: Vec<f64> = w.iter().map(|w| w.dot(&g.axis)).collect();
    let mut out = BTreeMap::new();
    match kind {
        MotionKind::SlidingToRolling => {
            let slip: Vec<f64> = u.iter().zip(&s).map(|(u, s)| u - g.radius * s).collect();
            let k = slip
                .iter()
                .position(|&x| x <= 0.0)
                .ok_or("the sphere never stops slipping; run longer")?;
            if k == 0 {
                return Err("the sphere does not slip at the start".into());
            }
            let t_slip = t[k - 1] + (t[k] - t[k - 1]) * slip[k - 1] / (slip[k - 1] - slip[k]);
            let decel = -slope(&t, &u, |j| t[j] >= 0.1 * t_slip && t[j] <= 0.9 * t_slip)?;
            let tail: Vec<f64> = (0..t.len())
                .filter(|&j| t[j] >= 0.8 * end)
                .map(|j| u[j])
                .collect();
            if t_slip > 0.8 * end || tail.is_empty() {
                return Err("the rolling phase is too short to measure; run longer".into());
            }
            out.insert("slip_duration".into(), t_slip);
            out.insert("slip_deceleration".into(), decel);
            out.insert(
                "rolling_speed".into(),
                tail.iter().sum::<f64>() / tail.len() as f64,
            );
        }
        MotionKind::Incline => {
            let window = |j: usize| t[j] >= 0.2 * end;
            out.insert("acceleration".into(), slope(&t, &u, window)?);
            out.insert("angular_acceleration".into(), slope(&t, &s, window)?);
        }
        MotionKind::RollingResistance => {
            let u0 = u[0];
            let stop = u.iter().position(|&x| x < 0.2 * u0).unwrap_or(u.len());
            out.insert(
                "deceleration".into(),
                -slope(&t, &u, |j| t[j] >= 0.05 * end && j < stop)?,
            );
        }
        MotionKind::TorsionResistance => {
            let spin: Vec<f64> = w.iter().map(|w| w.dot(&g.normal)).collect();
            let w0 = spin[0];
            let stop = spin
                .iter()
                .position(|&x| x < 0.2 * w0)
                .unwrap_or(spin.len());
            out.insert(
                "angular_deceleration".into(),
                -slope(&t, &spin, |j| t[j] >= 0.05 * end && j < stop)?,
            );
        }
    }
    Ok(out)
}
