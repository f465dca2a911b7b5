//! The colour of each code in every plot and table: fixed, so that a reader learns them once.
//! A baseline's curves (`<code> baseline`, from `verify --baseline`) are light grey, under the
//! run's own.

use plotters::style::RGBColor;

/// The suffix of a baseline curve's name: `engine baseline`.
pub const BASELINE: &str = " baseline";

/// The colour of a code, the same everywhere.
pub fn code_colour(code: &str) -> RGBColor {
    if code.ends_with(BASELINE) {
        return RGBColor(170, 170, 170);
    }
    match code {
        "engine" => RGBColor(0, 0, 0),
        "liggghts" => RGBColor(31, 119, 180),
        "lammps" => RGBColor(214, 39, 40),
        "yade" => RGBColor(44, 160, 44),
        "liggghts-hysteresis" => RGBColor(23, 190, 207),
        "engine kinetic" | "engine axial" | "engine k̂2" => RGBColor(0, 0, 0),
        "engine elastic" | "engine lateral" | "engine kc" => RGBColor(255, 127, 14),
        "engine k1" => RGBColor(148, 103, 189),
        super::cooling::HAFF | super::silo::BEVERLOO | super::pile::FIT => RGBColor(127, 127, 127),
        // A cyclic case's cycles, in order along a sequential ramp (orange to purple), so that
        // a reader sees the loops drift cycle by cycle.
        other if other.starts_with("engine cycle ") => {
            const RAMP: [RGBColor; 8] = [
                RGBColor(253, 174, 97),
                RGBColor(244, 109, 67),
                RGBColor(215, 48, 39),
                RGBColor(165, 0, 38),
                RGBColor(118, 42, 131),
                RGBColor(84, 39, 136),
                RGBColor(45, 0, 75),
                RGBColor(20, 20, 20),
            ];
            let k: usize = other["engine cycle ".len()..].parse().unwrap_or(1);
            RAMP[(k.max(1) - 1) % RAMP.len()]
        }
        // Further curves of one code (a staged case's stages): a fixed colour per name.
        other => {
            const PALETTE: [RGBColor; 6] = [
                RGBColor(148, 103, 189),
                RGBColor(140, 86, 75),
                RGBColor(227, 119, 194),
                RGBColor(188, 189, 34),
                RGBColor(255, 127, 14),
                RGBColor(127, 127, 127),
            ];
            let h = other
                .bytes()
                .fold(2166136261u32, |h, b| (h ^ b as u32).wrapping_mul(16777619));
            PALETTE[h as usize % PALETTE.len()]
        }
    }
}
