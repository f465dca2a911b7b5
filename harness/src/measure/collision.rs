//! What a two-body collision measures, from its series.
//!
//! - Contact start and end: the zero crossings of the overlap δ(t), linearly interpolated
//!   between output rows (not rounded to whole steps).
//! - Contact duration t_c: end − start.
//! - Force duration: from the start to the first zero of the normal force while the bodies still
//!   overlap, interpolated between the last positive and the first negative value, or, when the
//!   force is clamped at zero, extrapolated from the last two positive values. When the force
//!   stays positive until the overlap closes, it equals t_c. It differs from t_c only where the
//!   force reaches zero before the overlap does (Schwager & Pöschel 2007).
//! - Restitution e: the separation normal speed after the contact divided by the approach normal
//!   speed before it, both along the line of centres (or the wall normal) at the rows just
//!   outside the contact.
//! - Kinetic energy (translational and rotational) at those two rows.

pub use crate::outcome::CollisionSummary;
use crate::series::Series;
use engine::Vec3;

/// The bodies of a two-body case, as the measurement needs them.
#[derive(Clone, Debug)]
pub struct TwoBodies {
    /// Masses and moments of inertia; one entry for a sphere–wall case.
    pub mass: Vec<f64>,
    pub inertia: Vec<f64>,
    /// For a sphere–wall case, the wall: its normal at the sphere (from the nearest point of
    /// its surface, for a plane its normal) is the contact's.
    pub wall: Option<engine::wall::Wall>,
    /// The periodic box the two spheres meet in, if any: their separation goes through the
    /// nearest image.
    pub periodic: Option<engine::boundary::PeriodicBox>,
}

impl TwoBodies {
    /// x₂ − x₁, through the nearest image in a periodic box.
    fn separation(&self, x1: &Vec3, x2: &Vec3) -> Vec3 {
        self.periodic.map_or(x2 - x1, |p| p.separation(x1, x2))
    }

    /// The wall's unit normal pointing at a sphere centred at x.
    fn wall_normal(&self, x: &Vec3) -> Option<Vec3> {
        self.wall.as_ref().map(|w| -w.nearest(x).normal)
    }
}

fn vec_at(series: &Series, row: usize, names: [&str; 3]) -> Result<Vec3, String> {
    let mut v = Vec3::zeros();
    for (k, n) in names.iter().enumerate() {
        let c = series
            .index(n)
            .ok_or_else(|| format!("the series has no column `{n}`"))?;
        v[k] = series.rows[row][c];
    }
    Ok(v)
}

fn body(n: usize, prefix: char, suffix: bool) -> [String; 3] {
    ["x", "y", "z"].map(|a| {
        if suffix {
            format!("{prefix}{n}{a}")
        } else {
            format!("{a}{n}")
        }
    })
}

fn names(s: &[String; 3]) -> [&str; 3] {
    [s[0].as_str(), s[1].as_str(), s[2].as_str()]
}

/// The summary of bodies that never separate: e = 0.
fn stuck(
    series: &Series,
    bodies: &TwoBodies,
    t: &[f64],
    delta: &[f64],
    force: &[f64],
    first: usize,
) -> Result<CollisionSummary, String> {
    let before = first - 1;
    let end = t.len() - 1;
    let start = crossing(t[before], delta[before], t[first], delta[first]);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(CollisionSummary {
        restitution: 0.0,
        contact_duration: t[end] - start,
        force_duration: t[end] - start,
        max_overlap: max(&delta[first..]),
        max_normal_force: max(&force[first..]),
        kinetic_energy_before: kinetic_energy(series, bodies, before)?,
        kinetic_energy_after: kinetic_energy(series, bodies, end)?,
        contact_start: start,
        approach_speed: approach_speed(series, bodies, before)?,
        separation_speed: 0.0,
        stuck: true,
        tangential_speed_after: f64::NAN,
        spin_after: f64::NAN,
        angular_momentum_balance: angular_momentum_balance(series, bodies)?,
    })
}

/// Translational plus rotational kinetic energy at a row.
fn kinetic_energy(series: &Series, bodies: &TwoBodies, row: usize) -> Result<f64, String> {
    let mut e = 0.0;
    for (b, (m, i)) in bodies.mass.iter().zip(&bodies.inertia).enumerate() {
        let v = vec_at(series, row, names(&body(b + 1, 'v', true)))?;
        let w = vec_at(series, row, names(&body(b + 1, 'w', true)))?;
        e += 0.5 * m * v.norm_squared() + 0.5 * i * w.norm_squared();
    }
    Ok(e)
}

/// |L_end − L_0| / scale for two spheres (see `CollisionSummary::angular_momentum_balance`);
/// NaN with a wall.
fn angular_momentum_balance(series: &Series, bodies: &TwoBodies) -> Result<f64, String> {
    // Σ x × m·v has no meaning across periodic faces.
    if bodies.wall.is_some() || bodies.periodic.is_some() || series.rows.len() < 2 {
        return Ok(f64::NAN);
    }
    let at = |row: usize| -> Result<(Vec3, f64), String> {
        let (mut l, mut scale) = (Vec3::zeros(), 0.0);
        for (b, (m, i)) in bodies.mass.iter().zip(&bodies.inertia).enumerate() {
            let x = vec_at(series, row, names(&body(b + 1, 'x', false)))?;
            let v = vec_at(series, row, names(&body(b + 1, 'v', true)))?;
            let w = vec_at(series, row, names(&body(b + 1, 'w', true)))?;
            l += *m * x.cross(&v) + *i * w;
            scale += m * x.norm() * v.norm() + i * w.norm();
        }
        Ok((l, scale))
    };
    let ((l0, s0), (l1, s1)) = (at(0)?, at(series.rows.len() - 1)?);
    Ok((l1 - l0).norm() / (s0 + s1))
}

/// The unit normal at a row: the wall's at body 1, or the line of centres from body 1 to 2.
fn normal_at(series: &Series, bodies: &TwoBodies, row: usize) -> Result<Vec3, String> {
    let x1 = vec_at(series, row, names(&body(1, 'x', false)))?;
    match bodies.wall_normal(&x1) {
        Some(n) => Ok(n),
        None => {
            let x2 = vec_at(series, row, names(&body(2, 'x', false)))?;
            Ok(bodies.separation(&x1, &x2).normalize())
        }
    }
}

/// The normal relative speed at a row, positive when approaching.
fn approach_speed(series: &Series, bodies: &TwoBodies, row: usize) -> Result<f64, String> {
    let v1 = vec_at(series, row, names(&body(1, 'v', true)))?;
    let n = normal_at(series, bodies, row)?;
    if bodies.wall.is_some() {
        return Ok(-v1.dot(&n));
    }
    let v2 = vec_at(series, row, names(&body(2, 'v', true)))?;
    Ok((v1 - v2).dot(&n))
}

/// The speed of body 1 across the normal at a row.
fn tangential_speed(series: &Series, bodies: &TwoBodies, row: usize) -> Result<f64, String> {
    let v1 = vec_at(series, row, names(&body(1, 'v', true)))?;
    let n = normal_at(series, bodies, row)?;
    Ok((v1 - v1.dot(&n) * n).norm())
}

/// Zero crossing of the line through (t0, y0) and (t1, y1).
fn crossing(t0: f64, y0: f64, t1: f64, y1: f64) -> f64 {
    t0 + (t1 - t0) * y0 / (y0 - y1)
}

/// Measures the first collision in a two-body series.
pub fn measure(series: &Series, bodies: &TwoBodies) -> Result<CollisionSummary, String> {
    let t = series.column("t").ok_or("the series has no column `t`")?;
    let delta = series
        .column("overlap")
        .ok_or("the series has no column `overlap`")?;
    let force = series
        .column("normal_force")
        .ok_or("the series has no column `normal_force`")?;
    let first = delta
        .iter()
        .position(|&d| d > 0.0)
        .ok_or("the bodies never touch")?;
    if first == 0 {
        return Err("the bodies touch at the first row; start them apart".into());
    }
    let Some(open) = delta[first..].iter().position(|&d| d <= 0.0) else {
        return stuck(series, bodies, &t, &delta, &force, first);
    };
    let last = first + open;
    let (before, after) = (first - 1, last);
    let start = crossing(t[before], delta[before], t[first], delta[first]);
    let end = crossing(t[last - 1], delta[last - 1], t[last], delta[last]);

    // The force ends with the overlap unless it reaches zero while the bodies still overlap.
    let zero = (first..last).find(|&k| force[k] <= 0.0);
    let force_end = match zero {
        None => end,
        Some(k) if force[k] < 0.0 && k > first => crossing(t[k - 1], force[k - 1], t[k], force[k]),
        Some(k) if k >= first + 2 => {
            crossing(t[k - 2], force[k - 2], t[k - 1], force[k - 1]).min(t[k])
        }
        Some(k) => t[k],
    };

    let approach = approach_speed(series, bodies, before)?;
    let separation_speed = -approach_speed(series, bodies, after)?;
    let window = &delta[first..last];
    Ok(CollisionSummary {
        restitution: separation_speed / approach,
        contact_duration: end - start,
        force_duration: force_end - start,
        max_overlap: window.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        max_normal_force: force[first..last]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max),
        kinetic_energy_before: kinetic_energy(series, bodies, before)?,
        kinetic_energy_after: kinetic_energy(series, bodies, after)?,
        contact_start: start,
        approach_speed: approach,
        separation_speed,
        stuck: false,
        tangential_speed_after: tangential_speed(series, bodies, after)?,
        spin_after: vec_at(series, after, names(&body(1, 'w', true)))?.norm(),
        angular_momentum_balance: angular_momentum_balance(series, bodies)?,
    })
}
