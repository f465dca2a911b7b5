//! The plots of agglomeration cases: how the clusters grow, every code overlaid.
//!
//! - the number of clusters N_c/N, the largest cluster S_max/N and the coordination Z against
//!   time (linear axes);
//! - the weight-average cluster size ⟨s⟩_w = Σs²/Σs and the temperature T/T₀ against time on
//!   log–log axes, where aggregation shows as power laws;
//! - for 2D, the engine's discs at the moments N_c falls to 80, 50 and 20 % of N and at the end,
//!   coloured by cluster (`engine/clusters/snapshot-*.json`, [`crate::measure::clusters::ClusterSnapshot`]).

use super::plot::{code_curves, log_plot, stem, thin, Extract, Figure, Plot};
use crate::measure::clusters::ClusterSnapshot;
use crate::outcome::CaseVerdict as Case;
use crate::series::Series;
use std::fmt::Write;
use std::path::Path;

/// (t, column/N) of a series of `n` particles.
fn per_particle(s: &Series, column: &str, n: f64) -> Option<Vec<(f64, f64)>> {
    let (t, y) = (s.column("t")?, s.column(column)?);
    Some(thin(
        t.into_iter().zip(y).map(|(t, y)| (t, y / n)).collect(),
    ))
}

/// The linear-axes plots of an agglomeration case of `n` particles.
fn plots(series: &[(String, Series)], n: usize, plots: &mut Vec<Plot>) {
    let n = n.max(1) as f64;
    let per_code = |f: &Extract| code_curves(series, f, false);
    plots.push((
        "clusters".into(),
        "Number of clusters over the number of particles".into(),
        "t [s]",
        "N_c/N",
        per_code(&move |s| per_particle(s, "clusters", n)),
    ));
    plots.push((
        "largest".into(),
        "The largest cluster's share of the particles".into(),
        "t [s]",
        "S_max/N",
        per_code(&move |s| per_particle(s, "largest_cluster", n)),
    ));
    plots.push((
        "coordination".into(),
        "Coordination number: contacts per particle".into(),
        "t [s]",
        "Z",
        per_code(&|s| per_particle(s, "coordination", 1.0)),
    ));
}

/// Every plot and figure of an agglomeration case: the linear plots into `plots`, the log–log
/// figures and the 2D snapshots into `out`.
pub(super) fn figures(
    case: &Case,
    series: &[(String, Series)],
    plots_dir: &Path,
    plots: &mut Vec<Plot>,
    out: &mut super::plot::CaseFigures,
) -> Result<(), String> {
    let n = case.summary.as_ref().map_or(0, |s| s.particles);
    self::plots(series, n, plots);
    out.figures.extend(log_figures(case, series, plots_dir)?);
    out.figures.extend(snapshots(case, plots_dir)?);
    Ok(())
}

/// The log–log figures: ⟨s⟩_w and T/T₀ against t.
fn log_figures(
    case: &Case,
    series: &[(String, Series)],
    plots_dir: &Path,
) -> Result<Vec<Figure>, String> {
    let mut out = Vec::new();
    let figures: [(&str, &str, &str, &Extract); 2] = [
        (
            "growth",
            "Cluster growth: weight-average size ⟨s⟩_w = Σs²/Σs (log–log)",
            "⟨s⟩_w [particles]",
            &|s: &Series| {
                let (t, y) = (s.column("t")?, s.column("mean_cluster_size")?);
                Some(t.into_iter().zip(y).filter(|(t, _)| *t > 0.0).collect())
            },
        ),
        (
            "temperature-log",
            "Temperature against time (log–log)",
            "T/T₀",
            &|s: &Series| {
                let (t, y) = (s.column("t")?, s.column("temperature")?);
                let t0 = *y.first().filter(|v| **v > 0.0)?;
                Some(
                    t.into_iter()
                        .zip(y)
                        .filter(|(t, _)| *t > 0.0)
                        .map(|(t, y)| (t, y / t0))
                        .collect(),
                )
            },
        ),
    ];
    for (tag, title, y_label, f) in figures {
        let curves = code_curves(series, f, true);
        if curves.is_empty() {
            continue;
        }
        let file = format!("{}-{tag}.svg", stem(&case.name));
        log_plot(
            &plots_dir.join(&file),
            &format!("{}: {title}", case.name),
            "t [s]",
            y_label,
            &curves,
        )?;
        out.push(Figure {
            file: format!("plots/{file}"),
            caption: title.into(),
        });
    }
    Ok(out)
}

/// Picture width in pixels.
const WIDTH: f64 = 520.0;

/// A fixed colour per cluster label: the largest cluster dark red, the others from a palette,
/// lone discs light grey.
fn cluster_colour(label: usize, size: usize, largest_label: usize) -> &'static str {
    const PALETTE: [&str; 8] = [
        "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
    ];
    if size <= 1 {
        "#e6e6e6"
    } else if label == largest_label {
        "#a50f15"
    } else {
        let h = (label as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 61;
        PALETTE[h as usize % PALETTE.len()]
    }
}

/// The SVG text of one snapshot: discs coloured by cluster inside the periodic box, each disc
/// that crosses a face drawn again at its image on the other side (clipped to the box).
pub fn svg(s: &ClusterSnapshot, title: &str) -> String {
    let (x0, z0) = (s.box_min[0], s.box_min[1]);
    let (w, h) = (s.box_max[0] - x0, s.box_max[1] - z0);
    let margin = 24.0;
    let scale = (WIDTH - 2.0 * margin) / w.max(1e-300);
    let height = h * scale + 2.0 * margin + 28.0;
    let px = |x: f64| margin + (x - x0) * scale;
    let pz = |z: f64| height - margin - (z - z0) * scale;
    let mut sizes = std::collections::BTreeMap::<usize, usize>::new();
    for d in &s.discs {
        *sizes.entry(d[3] as usize).or_default() += 1;
    }
    let largest_label = sizes
        .iter()
        .max_by_key(|(label, size)| (**size, std::cmp::Reverse(**label)))
        .map_or(0, |(l, _)| *l);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height:.0}\" viewBox=\"0 0 {WIDTH} {height:.0}\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{margin}\" y=\"16\" font-family=\"sans-serif\" font-size=\"13\">{title}</text>\n\
         <clipPath id=\"box\"><rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\"/></clipPath>\n<g clip-path=\"url(#box)\">\n",
        px(x0),
        pz(z0 + h),
        w * scale,
        h * scale
    );
    for d in &s.discs {
        let (x, z, r, label) = (d[0], d[1], d[2], d[3] as usize);
        let fill = cluster_colour(label, sizes[&label], largest_label);
        // The images that reach into the box: shifts of −L, 0, +L where the disc crosses.
        let shifts = |c: f64, lo: f64, len: f64| {
            let mut v = vec![0.0];
            if c - r < lo {
                v.push(len);
            }
            if c + r > lo + len {
                v.push(-len);
            }
            v
        };
        for dx in shifts(x, x0, w) {
            for dz in shifts(z, z0, h) {
                let _ = writeln!(
                    out,
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"{fill}\" stroke=\"#555\" stroke-width=\"0.3\"/>",
                    px(x + dx),
                    pz(z + dz),
                    r * scale
                );
            }
        }
    }
    let _ = writeln!(
        out,
        "</g>\n<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"none\" stroke=\"#888\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\"/>",
        px(x0),
        pz(z0 + h),
        w * scale,
        h * scale
    );
    let _ = writeln!(
        out,
        "<text x=\"{margin}\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"11\">N_c = {} clusters of {} discs; the largest ({}) dark red; lone discs grey; dashed: the box</text>\n</svg>",
        height - 8.0,
        s.clusters,
        s.discs.len(),
        s.largest
    );
    out
}

/// Draws the engine's cluster snapshots of a 2D case.
fn snapshots(case: &Case, plots_dir: &Path) -> Result<Vec<Figure>, String> {
    let dir = case.out_dir.join("engine").join("clusters");
    let mut out = Vec::new();
    for (path, snap) in super::input::json_files::<ClusterSnapshot>(&dir)? {
        let tag = path.file_stem().unwrap_or_default().to_string_lossy();
        let name = format!("{}-{tag}.svg", stem(&case.name));
        let caption = format!(
            "{} at t = {} s: discs coloured by cluster",
            case.name,
            super::plot::tick(snap.time)
        );
        std::fs::write(plots_dir.join(&name), svg(&snap, &caption))
            .map_err(|e| format!("{name}: {e}"))?;
        out.push(Figure {
            file: format!("plots/{name}"),
            caption,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discs_across_a_face_are_drawn_twice_and_clusters_by_colour() {
        let s = ClusterSnapshot {
            time: 0.05,
            box_min: [0.0, 0.0],
            box_max: [1.0, 1.0],
            // A pair across the x faces (label 0), a lone disc, a pair in the middle (label 3).
            discs: vec![
                [0.02, 0.5, 0.05, 0.0],
                [0.96, 0.5, 0.05, 0.0],
                [0.5, 0.9, 0.05, 2.0],
                [0.5, 0.2, 0.05, 3.0],
                [0.59, 0.2, 0.05, 3.0],
            ],
            clusters: 3,
            largest: 2,
        };
        let text = svg(&s, "t");
        // 5 discs, of which two cross x = 0 or x = 1 and get an image each.
        assert_eq!(text.matches("<circle").count(), 7);
        // The largest cluster (a tie of two pairs: the smaller label) is dark red, the other
        // pair a palette colour, the lone disc grey.
        assert_eq!(text.matches("#a50f15").count(), 4);
        assert_eq!(text.matches("#e6e6e6").count(), 1);
        assert!(text.contains("N_c = 3 clusters of 5 discs; the largest (2)"));
    }
}
