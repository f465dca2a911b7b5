//! Pictures of a 2D packing at chosen axial strains, from the engine's snapshots
//! (`engine/snapshots/strain-*.json`), as hand-written SVG (one `<circle>` per disc, one `<line>`
//! per contact):
//! - discs coloured by their rotation θ_y since the start (blue clockwise, red anticlockwise,
//!   white none; the scale is the 95th percentile of |θ|, so a few spinning rattlers do not wash
//!   out the rest) with the contact-force chains on top: a black line between the centres (or to
//!   the wall) whose width is 3 px × f_n/max f_n;
//! - discs coloured by their fluctuating kinetic energy ½m|v − v_affine|² (the motion beyond the
//!   box's homogeneous deformation) on a log scale over four decades below the largest.
//!
//! - for the sintering law, contacts coloured by their adhesion stiffness kc (light yellow the
//!   weakest, dark red the strongest contact of the picture), width ∝ f_n, on grey discs: the
//!   contacts that sintered or healed longest against those that formed later.
//!
//! A staged case's snapshots (`stage-*.json`, one at the end of every stage) are drawn the same
//! way. The box walls are drawn as a grey frame. z points up.

use super::plot::{stem, Figure};
use crate::backend::engine_biaxial::Snapshot;
use crate::outcome::CaseVerdict as Case;
use std::fmt::Write;
use std::path::Path;

/// Picture width in pixels; the height follows the box's aspect ratio.
const WIDTH: f64 = 560.0;

fn mix(a: (f64, f64, f64), b: (f64, f64, f64), t: f64) -> String {
    let t = t.clamp(0.0, 1.0);
    let c = |x: f64, y: f64| (x + (y - x) * t).round() as u8;
    format!("rgb({},{},{})", c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// Blue–white–red for s in [−1, 1].
fn diverging(s: f64) -> String {
    let white = (255.0, 255.0, 255.0);
    if s < 0.0 {
        mix(white, (33.0, 102.0, 172.0), -s)
    } else {
        mix(white, (178.0, 24.0, 43.0), s)
    }
}

/// Light yellow to dark red for t in [0, 1].
pub(super) fn sequential(t: f64) -> String {
    if t < 0.5 {
        mix((255.0, 255.0, 204.0), (253.0, 141.0, 60.0), 2.0 * t)
    } else {
        mix((253.0, 141.0, 60.0), (128.0, 0.0, 38.0), 2.0 * t - 1.0)
    }
}

/// What a picture colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Colouring {
    /// Discs by rotation, with the force chains.
    Rotation,
    /// Discs by fluctuating kinetic energy.
    Kinetic,
    /// Contacts by kc, width by force.
    Stiffness,
}

/// The SVG text of one picture, coloured as asked.
pub fn svg(s: &Snapshot, title: &str, colouring: Colouring) -> String {
    let by_rotation = colouring == Colouring::Rotation;
    let (x0, z0) = (s.box_min[0], s.box_min[1]);
    let (w, h) = (s.box_max[0] - x0, s.box_max[1] - z0);
    let margin = 30.0;
    let scale = (WIDTH - 2.0 * margin) / w.max(1e-300);
    let height = h * scale + 2.0 * margin + 20.0;
    let px = |x: f64| margin + (x - x0) * scale;
    let pz = |z: f64| height - margin - (z - z0) * scale;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height:.0}\" viewBox=\"0 0 {WIDTH} {height:.0}\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{margin}\" y=\"18\" font-family=\"sans-serif\" font-size=\"13\">{title}</text>\n"
    );
    let _ = writeln!(
        out,
        "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"none\" stroke=\"#888\" stroke-width=\"2\"/>",
        px(x0),
        pz(z0 + h),
        w * scale,
        h * scale
    );
    let mut thetas: Vec<f64> = s.particles.iter().map(|p| p[3].abs()).collect();
    thetas.sort_by(f64::total_cmp);
    let theta_max = thetas
        .get((thetas.len() * 95 / 100).min(thetas.len().saturating_sub(1)))
        .copied()
        .unwrap_or(0.0)
        .max(1e-300);
    let ke_max = s.particles.iter().map(|p| p[4]).fold(0.0, f64::max);
    for p in &s.particles {
        let fill = if colouring == Colouring::Stiffness {
            "rgb(235,235,235)".to_string()
        } else if by_rotation {
            diverging((p[3] / theta_max).clamp(-1.0, 1.0))
        } else if ke_max > 0.0 && p[4] > 0.0 {
            sequential(1.0 + (p[4] / ke_max).log10() / 4.0)
        } else {
            sequential(0.0)
        };
        let _ = writeln!(
            out,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"{fill}\" stroke=\"#999\" stroke-width=\"0.4\"/>",
            px(p[0]),
            pz(p[1]),
            p[2] * scale
        );
    }
    if by_rotation {
        let f_max = s.contacts.iter().map(|c| c[4]).fold(0.0, f64::max);
        if f_max > 0.0 {
            for c in &s.contacts {
                let width = 3.0 * c[4] / f_max;
                if width < 0.05 {
                    continue;
                }
                let _ = writeln!(
                    out,
                    "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"black\" stroke-width=\"{width:.2}\" stroke-linecap=\"round\"/>",
                    px(c[0]),
                    pz(c[1]),
                    px(c[2]),
                    pz(c[3])
                );
            }
        }
    }
    let stiff: Vec<f64> = s.contact_stiffness.iter().flatten().copied().collect();
    let (k_lo, k_hi) = stiff
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), k| {
            (a.min(*k), b.max(*k))
        });
    if colouring == Colouring::Stiffness {
        let f_max = s.contacts.iter().map(|c| c[4]).fold(0.0, f64::max);
        for (c, k) in s.contacts.iter().zip(&s.contact_stiffness) {
            let Some(k) = k else { continue };
            let width = (3.0 * c[4] / f_max.max(1e-300)).max(0.6);
            let t = if k_hi > k_lo {
                (k - k_lo) / (k_hi - k_lo)
            } else {
                1.0
            };
            let _ = writeln!(
                out,
                "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"{}\" stroke-width=\"{width:.2}\" stroke-linecap=\"round\"/>",
                px(c[0]),
                pz(c[1]),
                px(c[2]),
                pz(c[3]),
                sequential(t)
            );
        }
    }
    let legend = if colouring == Colouring::Stiffness {
        format!(
            "contact colour: kc from {} (light) to {} N/m (dark); line width ∝ f_n",
            super::plot::tick(k_lo),
            super::plot::tick(k_hi)
        )
    } else if by_rotation {
        format!(
            "θ_y: blue ≤ −{theta_max:.3}, red ≥ +{theta_max:.3} rad (95th pct.); line width ∝ f_n"
        )
    } else {
        format!("colour: fluctuating kinetic energy ½m|v − v_affine|², log scale, 1e-4 … 1 × {ke_max:.3e} J")
    };
    let _ = writeln!(
        out,
        "<text x=\"{margin}\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"11\">{legend}</text>\n</svg>",
        height - 8.0
    );
    out
}

/// Draws the pictures of every snapshot of a 2D case's engine run.
pub fn snapshots(case: &Case, plots_dir: &Path) -> Result<Vec<Figure>, String> {
    let dir = case.out_dir.join("engine").join("snapshots");
    let mut out = Vec::new();
    for (path, snap) in super::input::json_files::<Snapshot>(&dir)? {
        if snap.dimension != 2 {
            continue;
        }
        let tag = path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let mut colourings = vec![
            (
                Colouring::Rotation,
                "rotation",
                "rotations and force chains",
            ),
            (Colouring::Kinetic, "kinetic", "fluctuating kinetic energy"),
        ];
        if snap.contact_stiffness.iter().any(Option::is_some) {
            colourings.push((
                Colouring::Stiffness,
                "adhesion",
                "contact adhesion kc and force",
            ));
        }
        let at = match tag.strip_prefix("stage-") {
            Some(stage) => format!(
                "after stage {} (t = {} s, ε_a = {:.4})",
                stage.split_once('-').map_or(stage, |(_, name)| name),
                super::plot::tick(snap.time),
                snap.axial_strain
            ),
            None => format!("at ε_a = {:.3}", snap.axial_strain),
        };
        for (colouring, what, label) in colourings {
            let name = format!("{}-{tag}-{what}.svg", stem(&case.name));
            let caption = format!("{} {at}: {label}", case.name);
            std::fs::write(plots_dir.join(&name), svg(&snap, &caption, colouring))
                .map_err(|e| format!("{name}: {e}"))?;
            out.push(Figure {
                file: format!("plots/{name}"),
                caption,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot() -> Snapshot {
        Snapshot {
            axial_strain: 0.05,
            time: 0.1,
            dimension: 2,
            box_min: [0.0, 0.0],
            box_max: [4.0e-3, 2.0e-3],
            particles: vec![
                [1.0e-3, 1.0e-3, 5.0e-4, 0.3, 1.0e-6],
                [2.0e-3, 1.0e-3, 5.0e-4, -0.3, 1.0e-9],
                [3.0e-3, 1.0e-3, 5.0e-4, 0.0, 0.0],
            ],
            contacts: vec![
                [1.0e-3, 1.0e-3, 2.0e-3, 1.0e-3, 2.0],
                [2.0e-3, 1.0e-3, 3.0e-3, 1.0e-3, 1.0],
                [3.0e-3, 1.0e-3, 4.0e-3, 1.0e-3, 1.0e-3],
            ],
            contact_stiffness: Vec::new(),
        }
    }

    /// One circle per disc, coloured by the sign of its rotation; one line per contact that is
    /// visible, its width proportional to the normal force; the box is 4:2, so is the picture.
    #[test]
    fn discs_chains_and_colours() {
        let s = svg(&snapshot(), "t", Colouring::Rotation);
        assert_eq!(s.matches("<circle").count(), 3);
        // The third contact carries 1/2000 of the largest force: 0.0015 px, not drawn.
        assert_eq!(s.matches("<line").count(), 2);
        assert!(s.contains("stroke-width=\"3.00\""), "{s}");
        assert!(s.contains("stroke-width=\"1.50\""), "{s}");
        // +θ red, −θ blue, θ = 0 white.
        assert!(s.contains("fill=\"rgb(178,24,43)\""), "{s}");
        assert!(s.contains("fill=\"rgb(33,102,172)\""), "{s}");
        assert!(s.contains("fill=\"rgb(255,255,255)\""), "{s}");
        let k = svg(&snapshot(), "t", Colouring::Kinetic);
        assert_eq!(k.matches("<line").count(), 0);
        // The most energetic disc is darkest; one 1000 times weaker sits 3/4 down the scale.
        assert!(k.contains("fill=\"rgb(128,0,38)\""), "{k}");
        // Width 560 px for a 4 mm box, so 1 mm is 125 px: the disc radius 0.5 mm is 62.5 px.
        assert!(s.contains("r=\"62.50\""), "{s}");
    }
}
