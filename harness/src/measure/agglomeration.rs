//! An agglomerating gas: how far its clusters have grown, the same for every code.
//!
//! The series holds the cooling columns (the temperatures and energies, [`super::cooling`])
//! and the clusters of touching particles at each row ([`super::clusters`]). The quantities
//! read its last row and the time the clusters took to form:
//! - `largest_fraction`: S_max/N at the end, the share of the largest cluster (a
//!   gelation indicator: it goes to 1 when one cluster takes the whole box);
//! - `cluster_fraction`: N_c/N at the end (1 for a gas of singletons);
//! - `mean_cluster_size`: ⟨s⟩_w = Σs²/Σs at the end [particles];
//! - `coordination`: Z = 2·bonds/N at the end;
//! - `temperature_ratio`: T/T₀ at the end;
//! - `halving_time` [s]: the first time N_c ≤ N/2, where the number-average size N/N_c
//!   reaches 2, if it does.

use crate::series::Series;
use std::collections::BTreeMap;

/// Measures an agglomeration series of `particles` particles.
pub fn measure(series: &Series, particles: usize) -> Result<BTreeMap<String, f64>, String> {
    let col = |n: &str| series.column(n).ok_or(format!("no column `{n}`"));
    let (t, temp) = (col("t")?, col("temperature")?);
    let (clusters, largest) = (col("clusters")?, col("largest_cluster")?);
    let (mean, z) = (col("mean_cluster_size")?, col("coordination")?);
    let last = t.len().checked_sub(1).ok_or("empty series")?;
    let t0 = temp[0];
    if !(t0 > 0.0) {
        return Err(format!("the initial temperature is {t0}, expected > 0"));
    }
    if particles == 0 {
        return Err("no particles".into());
    }
    let n = particles as f64;
    let mut out = BTreeMap::new();
    out.insert("largest_fraction".into(), largest[last] / n);
    out.insert("cluster_fraction".into(), clusters[last] / n);
    out.insert("mean_cluster_size".into(), mean[last]);
    out.insert("coordination".into(), z[last]);
    out.insert("temperature_ratio".into(), temp[last] / t0);
    if let Some(k) = clusters.iter().position(|&c| c <= 0.5 * n) {
        out.insert("halving_time".into(), t[k]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows of t, T, N_c, S_max, ⟨s⟩_w, Z.
    fn series(rows: &[[f64; 6]]) -> Series {
        let mut s = Series::new(&[
            "t",
            "temperature",
            "clusters",
            "largest_cluster",
            "mean_cluster_size",
            "coordination",
        ]);
        s.rows = rows.iter().map(|r| r.to_vec()).collect();
        s
    }

    #[test]
    fn reads_the_last_row_and_the_time_the_clusters_halve() {
        let s = series(&[
            [0.0, 2.0, 10.0, 1.0, 1.0, 0.0],
            [1.0, 1.0, 6.0, 3.0, 2.0, 0.8],
            [2.0, 0.5, 5.0, 4.0, 3.0, 1.0],
            [3.0, 0.25, 2.0, 8.0, 6.8, 1.6],
        ]);
        let m = measure(&s, 10).unwrap();
        assert_eq!(m["largest_fraction"], 0.8);
        assert_eq!(m["cluster_fraction"], 0.2);
        assert_eq!(m["mean_cluster_size"], 6.8);
        assert_eq!(m["coordination"], 1.6);
        assert_eq!(m["temperature_ratio"], 0.125);
        assert_eq!(m["halving_time"], 2.0);
    }

    #[test]
    fn a_gas_that_does_not_halve_has_no_halving_time() {
        let s = series(&[
            [0.0, 1.0, 10.0, 1.0, 1.0, 0.0],
            [1.0, 0.9, 9.0, 2.0, 1.2, 0.2],
        ]);
        let m = measure(&s, 10).unwrap();
        assert!(!m.contains_key("halving_time"), "{m:?}");
        assert!(measure(&s, 0).is_err());
    }
}
