//! The seeded generator for `[[lattice]]` blocks.
//!
//! Spheres sit on a simple-cubic lattice, x fastest, then y, then z (the order of the
//! LIGGGHTS/LAMMPS performance deck, liggghts-lammps.md §7). Each velocity component is drawn
//! uniformly from [−jitter, jitter] with SplitMix64, so a seed gives the same packing on every
//! machine and in every code that reads the exported positions.

use super::schema::LatticeSpec;

/// SplitMix64 (Steele, Lea & Flood 2014): small, fast and fully reproducible.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A generated sphere: position and velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeSphere {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
}

/// Generates the spheres of a lattice block.
pub fn generate(spec: &LatticeSpec) -> Vec<LatticeSphere> {
    let mut rng = SplitMix64::new(spec.seed);
    let [nx, ny, nz] = spec.count;
    let j = spec.velocity_jitter;
    let mut out = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for jy in 0..ny {
            for i in 0..nx {
                let position = [
                    spec.origin[0] + i as f64 * spec.spacing,
                    spec.origin[1] + jy as f64 * spec.spacing,
                    spec.origin[2] + k as f64 * spec.spacing,
                ];
                let velocity = [rng.uniform(-j, j), rng.uniform(-j, j), rng.uniform(-j, j)];
                out.push(LatticeSphere { position, velocity });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(seed: u64) -> LatticeSpec {
        LatticeSpec {
            material: "glass".into(),
            radius: 5e-4,
            origin: [5.5e-4, 5.5e-4, 5.5e-4],
            spacing: 1.1e-3,
            count: [3, 2, 4],
            velocity_jitter: 0.1,
            seed,
        }
    }

    #[test]
    fn lattice_is_ordered_and_reproducible() {
        let a = generate(&spec(7));
        assert_eq!(a.len(), 24);
        assert!((a[1].position[0] - a[0].position[0] - 1.1e-3).abs() < 1e-15);
        assert!((a[3].position[1] - (5.5e-4 + 1.1e-3)).abs() < 1e-15);
        assert_eq!(a[3].position[0], a[0].position[0]);
        assert_eq!(a, generate(&spec(7)));
        assert_ne!(a, generate(&spec(8)));
        assert!(a.iter().all(|s| s.velocity.iter().all(|v| v.abs() <= 0.1)));
        let mean: f64 = a.iter().map(|s| s.velocity[0]).sum::<f64>() / 24.0;
        assert!(mean.abs() < 0.05);
    }

    #[test]
    fn splitmix_matches_the_published_sequence() {
        // First outputs of SplitMix64 seeded with 0 (reference implementation by Vigna).
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220A8397B1DCDAF);
        assert_eq!(r.next_u64(), 0x6E789E6AA1B965F4);
    }
}
