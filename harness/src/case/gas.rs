//! The seeded generator for a `[gas]`: equal spheres (discs in 2D) at random in a periodic
//! box, with Maxwellian velocities. (A bidisperse gas, `size_ratio`, shrinks every second one
//! at build.)
//!
//! - **Positions** by random sequential addition: each centre is drawn uniformly in the box and
//!   kept when it overlaps no sphere placed before (nearest images, through a grid of cells one
//!   diameter wide). At the solid fractions of a gas (ν ≤ 0.3, below the RSA jamming limit
//!   ≈ 0.38 in 3D and 0.547 in 2D, Talbot et al., Colloids Surf. A 165 (2000) 287) it places
//!   every sphere in a few draws each.
//! - **Velocities**: every component normal, from SplitMix64 by the Box–Muller transform; the
//!   mean is removed and the rest scaled so that ⟨c²⟩/D is the temperature exactly. Spins the
//!   same way, to I⟨ω²⟩/(D_rot·m) = the spin temperature.
//!
//! A seed gives the same gas on every machine and in every code that reads the exported state.

use super::lattice::SplitMix64;
use super::schema::GasSpec;
use engine::boundary::PeriodicBox;
use engine::dimension::Dimension;
use engine::Vec3;

/// How many draws per sphere before the generator gives up.
const DRAWS_PER_SPHERE: usize = 10_000;

/// How many failed draws in a row before it gives up: the box is then as full as random
/// sequential addition gets it (a free place is hit less than once in 1e5 draws).
const FAILED_IN_A_ROW: usize = 100_000;

/// A generated particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasParticle {
    pub position: Vec3,
    pub velocity: Vec3,
    pub angular_velocity: Vec3,
}

/// A normal deviate (Box–Muller; one of the pair is used, so every draw takes two uniforms).
fn normal(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64(); // in (0, 1]
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The axes a particle moves along: x, y, z in 3D; x and z in 2D.
fn axes(dimension: Dimension) -> &'static [usize] {
    match dimension {
        Dimension::Three => &[0, 1, 2],
        Dimension::Two => &[0, 2],
    }
}

/// The axes of rotation: all three in 3D, y in 2D.
fn spin_axes(dimension: Dimension) -> &'static [usize] {
    match dimension {
        Dimension::Three => &[0, 1, 2],
        Dimension::Two => &[1],
    }
}

/// Generates the gas in the box (periodic along every axis of `dimension`), or says why not.
/// `inertia_per_mass` is I/m of one particle (2r²/5 for a sphere, r²/2 for a disc).
pub fn generate(
    spec: &GasSpec,
    domain: &PeriodicBox,
    dimension: Dimension,
    inertia_per_mass: f64,
) -> Result<Vec<GasParticle>, String> {
    let mut rng = SplitMix64::new(spec.seed);
    let d = 2.0 * spec.radius;
    let ax = axes(dimension);
    // Cells at least one diameter wide: an overlapping sphere is in a neighbouring cell. At
    // most about 8 per sphere (wider cells stay correct), so that a tiny radius cannot ask for
    // more cells than memory, or overflow their count.
    let per_axis = (8.0 * spec.count.max(1) as f64).powf(1.0 / ax.len() as f64) + 1.0;
    let dims: [usize; 3] = [0, 1, 2].map(|k| {
        if ax.contains(&k) {
            (domain.length(k) / d).floor().clamp(1.0, per_axis) as usize
        } else {
            1
        }
    });
    let cell_len = Vec3::from_fn(|k, _| domain.length(k) / dims[k] as f64);
    let mut cells: Vec<Vec<u32>> = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    let cell_of = |x: &Vec3| -> [usize; 3] {
        [0, 1, 2].map(|k| {
            if ax.contains(&k) {
                (((x[k] - domain.lo[k]) / cell_len[k]).floor() as usize).min(dims[k] - 1)
            } else {
                0
            }
        })
    };
    let index = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    let mut positions: Vec<Vec3> = Vec::with_capacity(spec.count);
    let (mut draws, mut failed) = (0usize, 0usize);
    let limit = DRAWS_PER_SPHERE.saturating_mul(spec.count.max(1));
    while positions.len() < spec.count {
        draws += 1;
        if draws > limit || failed > FAILED_IN_A_ROW {
            return Err(format!(
                "placed {} of {} spheres in {draws} random draws: the gas is too dense for \
                 random sequential addition; make the box larger or the count smaller",
                positions.len(),
                spec.count
            ));
        }
        let mut x = Vec3::zeros();
        for &k in ax {
            x[k] = domain.lo[k] + rng.next_f64() * domain.length(k);
        }
        let c = cell_of(&x);
        let mut free = true;
        let span = |k: usize| -> Vec<usize> {
            let n = dims[k];
            let mut v = vec![c[k]];
            for o in [n - 1, 1] {
                let j = (c[k] + o) % n;
                if !v.contains(&j) {
                    v.push(j);
                }
            }
            v
        };
        'search: for cz in span(2) {
            for cy in span(1) {
                for cx in span(0) {
                    for &j in &cells[index([cx, cy, cz])] {
                        if domain.separation(&x, &positions[j as usize]).norm() < d {
                            free = false;
                            break 'search;
                        }
                    }
                }
            }
        }
        if free {
            cells[index(c)].push(positions.len() as u32);
            positions.push(x);
            failed = 0;
        } else {
            failed += 1;
        }
    }
    let velocities = thermal(&mut rng, spec.count, ax, spec.temperature);
    let spins = thermal(
        &mut rng,
        spec.count,
        spin_axes(dimension),
        spec.spin_temperature / inertia_per_mass,
    );
    Ok(positions
        .into_iter()
        .zip(velocities.into_iter().zip(spins))
        .map(|(position, (velocity, angular_velocity))| GasParticle {
            position,
            velocity,
            angular_velocity,
        })
        .collect())
}

/// `count` vectors with normal components along `axes`, of zero mean, scaled so that the mean
/// of |c|²/axes is `variance` exactly (zero vectors for a zero variance).
fn thermal(rng: &mut SplitMix64, count: usize, axes: &[usize], variance: f64) -> Vec<Vec3> {
    let mut v: Vec<Vec3> = (0..count)
        .map(|_| {
            let mut c = Vec3::zeros();
            for &k in axes {
                c[k] = normal(rng);
            }
            c
        })
        .collect();
    if count == 0 || variance == 0.0 {
        return vec![Vec3::zeros(); count];
    }
    let mean = v.iter().sum::<Vec3>() / count as f64;
    for c in &mut v {
        *c -= mean;
    }
    let measured = v.iter().map(|c| c.norm_squared()).sum::<f64>() / (count * axes.len()) as f64;
    let scale = (variance / measured).sqrt();
    for c in &mut v {
        *c *= scale;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(count: usize) -> GasSpec {
        GasSpec {
            material: "glass".into(),
            radius: 5.0e-4,
            count,
            temperature: 2.0,
            spin_temperature: 0.5,
            seed: 3,
            size_ratio: None,
            small_material: None,
        }
    }

    #[test]
    fn a_gas_fills_the_box_without_overlap_at_its_temperature() {
        let l = 1.5e-2;
        let domain = PeriodicBox::new(Vec3::zeros(), Vec3::repeat(l), [true; 3]);
        let gas = generate(&spec(600), &domain, Dimension::Three, 0.4 * 2.5e-7).unwrap();
        assert_eq!(gas.len(), 600);
        for (i, a) in gas.iter().enumerate() {
            assert!((0..3).all(|k| a.position[k] >= 0.0 && a.position[k] < l));
            for b in &gas[..i] {
                assert!(domain.separation(&a.position, &b.position).norm() >= 1.0e-3);
            }
        }
        let mean = gas.iter().map(|p| p.velocity).sum::<Vec3>() / 600.0;
        assert!(mean.norm() < 1e-14, "{mean}");
        let t = gas.iter().map(|p| p.velocity.norm_squared()).sum::<f64>() / 1800.0;
        assert!((t - 2.0).abs() < 1e-12, "T = {t}");
        let w2 = gas
            .iter()
            .map(|p| p.angular_velocity.norm_squared())
            .sum::<f64>()
            / 1800.0;
        assert!((0.4 * 2.5e-7 * w2 - 0.5).abs() < 1e-12);
        // Reproducible, and a different seed is a different gas.
        assert_eq!(
            gas,
            generate(&spec(600), &domain, Dimension::Three, 1e-7).unwrap()
        );
        let other = GasSpec {
            seed: 4,
            ..spec(600)
        };
        assert_ne!(
            gas[0],
            generate(&other, &domain, Dimension::Three, 1e-7).unwrap()[0]
        );
    }

    #[test]
    fn velocities_are_maxwellian() {
        // The kurtosis ⟨c⁴⟩/⟨c²⟩² of one component is 3 for a normal distribution.
        let domain = PeriodicBox::new(Vec3::zeros(), Vec3::repeat(0.1), [true; 3]);
        let gas = generate(&spec(20_000), &domain, Dimension::Three, 1e-7).unwrap();
        let (m2, m4) = gas.iter().fold((0.0, 0.0), |(a, b), p| {
            let c = p.velocity.x;
            (a + c * c, b + c.powi(4))
        });
        let n = gas.len() as f64;
        let kurtosis = (m4 / n) / (m2 / n).powi(2);
        assert!((kurtosis - 3.0).abs() < 0.1, "kurtosis {kurtosis}");
    }

    #[test]
    fn discs_stay_in_the_plane_and_a_crowded_box_is_refused() {
        let domain = PeriodicBox::new(
            Vec3::zeros(),
            Vec3::new(1.0e-2, 0.0, 1.0e-2),
            [true, false, true],
        );
        let gas = generate(&spec(30), &domain, Dimension::Two, 0.5 * 2.5e-7).unwrap();
        assert!(gas
            .iter()
            .all(|p| p.position.y == 0.0 && p.velocity.y == 0.0 && p.angular_velocity.x == 0.0));
        // 200 discs of 1 mm in 1 cm² would cover 157 %.
        let e = generate(&spec(200), &domain, Dimension::Two, 1e-7).unwrap_err();
        assert!(e.contains("too dense"), "{e}");
    }
}
