//! `dembench prepare CASE`: the packing a biaxial case starts from, or a silo's or a pile's fill.

use super::bad_input;
use harness::case;
use std::path::Path;
use std::process::ExitCode;

pub fn run(path: &Path, out: Option<&Path>) -> ExitCode {
    let case = match case::load(path) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    if matches!(
        case.file.case.kind,
        case::CaseKind::Silo | case::CaseKind::Pile
    ) {
        return match harness::prepare_silo::fill(&case, out) {
            Ok(p) => {
                println!(
                    "{}: {} particles poured into the closed {} in {:.1} s: top at {:.4e} m, \
                     core solid fraction {:.4}, kinetic energy/(M·g·d) {:.2e}; wrote {}",
                    case.name(),
                    p.packing.particles.len(),
                    if case.file.pile.is_some() {
                        "box"
                    } else {
                        "silo"
                    },
                    p.wall_seconds,
                    p.top,
                    p.packing.solid_fraction,
                    p.kinetic_ratio,
                    p.path.display()
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(3)
            }
        };
    }
    match harness::prepare::prepare(&case, out) {
        Ok(p) => {
            let s = p.packing.stress;
            println!(
                "{}: {} particles compressed to p0 = {:e} Pa in {:.1} s: stress xx {:.4e}, yy \
                 {:.4e}, zz {:.4e} Pa, solid fraction {:.4}, kinetic/elastic energy {:.2e}; \
                 wrote {}",
                case.name(),
                p.packing.particles.len(),
                p.packing.pressure,
                p.wall_seconds,
                s[0],
                s[1],
                s[2],
                p.packing.solid_fraction,
                p.kinetic_to_elastic,
                p.path.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}
