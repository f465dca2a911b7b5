//! Curves on a linear x axis and a logarithmic y axis: quantities that grow or decay
//! exponentially in time (the distance between two codes' particles in a chaotic case).

use super::plot::{code_colour, tick, Curve, HEIGHT, WIDTH};
use crate::particles::RunComparison;
use plotters::prelude::*;
use std::path::Path;

/// A log axis's range for these values: the positive finite ones with a margin of 1.5, out to
/// the decades around them where that would hold fewer than two decade ticks (a log axis labels
/// its decades only).
pub fn log_span(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let (a, b) = (lo / 1.5, hi * 1.5);
    if !(lo.is_finite() && hi > 0.0) {
        (1e-12, 1.0)
    } else if b.log10().floor() - a.log10().ceil() < 1.0 {
        (10f64.powf(a.log10().floor()), 10f64.powf(b.log10().ceil()))
    } else {
        (a, b)
    }
}

/// Draws the curves' positive points, t linear and y logarithmic, each code in its colour.
pub fn semilog_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let points = |c: &Curve| -> Vec<(f64, f64)> {
        c.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && *y > 0.0)
            .collect()
    };
    let all: Vec<(f64, f64)> = curves.iter().flat_map(points).collect();
    let fold = |f: fn(&(f64, f64)) -> f64| {
        all.iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let (x0, x1) = match fold(|p| p.0) {
        (a, b) if a < b => (a, b),
        (a, _) if a.is_finite() => (a - 1.0, a + 1.0),
        _ => (0.0, 1.0),
    };
    let (y0, y1) = match fold(|p| p.1) {
        (a, b) if a.is_finite() => (a / 2.0, b * 2.0),
        _ => (1e-12, 1.0),
    };
    let root = SVGBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(6)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(|e| err(&e))?;
    for c in curves {
        let colour = code_colour(&c.code);
        let p = points(c);
        chart
            .draw_series(LineSeries::new(p.iter().copied(), colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(c.code.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(p.iter().map(|q| Circle::new(*q, 3, colour.filled())))
            .map_err(|e| err(&e))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// `plots/particles-dx.svg` of a run folder: each code's largest distance from the engine's
/// particles against t (a frame where the codes agree exactly has no place on the log axis).
pub fn particle_distances(c: &RunComparison) -> Result<(), String> {
    let curves: Vec<Curve> = c
        .codes
        .iter()
        .map(|(code, errors)| Curve {
            code: code.clone(),
            points: errors.iter().map(|e| (e.t, e.max_dx)).collect(),
        })
        .collect();
    std::fs::create_dir_all(c.dir.join("plots")).map_err(|e| e.to_string())?;
    semilog_plot(
        &c.dir.join("plots/particles-dx.svg"),
        "Largest distance of a particle from its engine twin",
        "t [s]",
        "max |Δx| [m]",
        &curves,
    )
}

#[cfg(test)]
mod span_tests {
    use super::log_span;

    #[test]
    fn a_log_axis_always_holds_two_decades() {
        // Within one decade: out to the decades around it.
        assert_eq!(log_span([0.02, 0.045].into_iter()), (1e-2, 1e-1));
        assert_eq!(log_span([2.2, 16.7].into_iter()), (1.0, 100.0));
        // Across decades: the values with a margin of 1.5; non-positive values left out.
        let (a, b) = log_span([1e-6, 0.0, -1.0, 1e-2].into_iter());
        assert!((a - 1e-6 / 1.5).abs() < 1e-20 && (b - 1.5e-2).abs() < 1e-15);
        assert_eq!(log_span([f64::NAN].into_iter()), (1e-12, 1.0));
    }
}
