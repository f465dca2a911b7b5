//! The reference of a loop case: its law evaluated independently along the same overlap path.
//!
//! - Luding: the piecewise law in clamp form ([`super::luding::forces`]);
//! - sintering: the same with the stiffnesses of [`super::sintering::stiffness_along`];
//! - linear: f_n = k·δ + γ·δ̇ with γ given, or calibrated to the case's restitution from m*
//!   (the free or the clamped formula of [`super::linear_dashpot`]);
//! - Hertz: f_n = (4/3)·E*·√(R*·δ)·δ + c·√(m*·S_n)·δ̇, S_n = 2E*·√(R*·δ), elastic (c = 0) or
//!   with LIGGGHTS's c = −2√(5/6)·β(e), which is the realised e of a free contact;
//!
//! each zero at δ ≤ 0 and clamped at zero with `limit_force`.

use super::collision::pair;
use super::linear_dashpot::{clamped_damping_for_restitution, damping_for_restitution};
use super::luding::AdhesiveUpdate;
use crate::case::Case;
use crate::series::Series;
use engine::contact::normal::calibrate::RestitutionRule;
use engine::contact::NormalModel;

/// The reference force at every (δ, δ̇) of the path, sampled at `times`; `update` is the code's
/// δ_max rule on Luding's adhesive branch.
pub fn forces(
    case: &Case,
    times: &[f64],
    path: &[(f64, f64)],
    update: AdhesiveUpdate,
) -> Result<Vec<f64>, String> {
    let p = pair(&case.file)?;
    let clamp = |f: f64, on: bool| if on { f.max(0.0) } else { f };
    match &case.file.contact.normal {
        NormalModel::Luding(law) => Ok(super::luding::forces_with(
            law,
            p.reduced_radius,
            path,
            update,
        )),
        NormalModel::Sintering(law) => {
            // The stiffnesses along the path by RK4 on the sintering ODE, then Luding's law
            // with them (reference/sintering.rs).
            let touching: Vec<bool> = path.iter().map(|&(d, _)| d > 0.0).collect();
            let dt = case.file.time.dt;
            let k = super::sintering::stiffness_along(law, times, &touching, dt, 16);
            let at = |n: usize| {
                let [k1, k2, kc] = k[n].unwrap_or([law.k1, law.k2_max, law.kc]);
                engine::contact::normal::LudingParams {
                    k1,
                    k2_max: k2,
                    kc,
                    ..law.luding_at([1.0; 3])
                }
            };
            Ok(super::luding::forces_varying(
                at,
                p.reduced_radius,
                path,
                update,
            ))
        }
        NormalModel::Linear(law) => {
            let realised = law.restitution_rule == RestitutionRule::Realised;
            let gamma = match (law.damping, law.restitution) {
                (Some(g), _) => g,
                (None, Some(e)) if law.limit_force && realised => {
                    clamped_damping_for_restitution(law.stiffness, p.reduced_mass, e)
                }
                (None, Some(e)) => damping_for_restitution(law.stiffness, p.reduced_mass, e),
                (None, None) => 0.0,
            };
            Ok(path
                .iter()
                .map(|&(d, rate)| {
                    if d <= 0.0 {
                        0.0
                    } else {
                        clamp(law.stiffness * d + gamma * rate, law.limit_force)
                    }
                })
                .collect())
        }
        NormalModel::Hertz(law) => {
            let e_star = p
                .effective_modulus
                .ok_or("the Hertz law needs Young's modulus and Poisson ratio")?;
            let c = match law.restitution {
                Some(e) if e < 1.0 => {
                    if law.limit_force && law.restitution_rule == RestitutionRule::Realised {
                        return Err("no loop reference for a clamped, calibrated Hertz law".into());
                    }
                    super::hertz::liggghts_damping_factor(e)
                }
                _ => 0.0,
            };
            let (r, m) = (p.reduced_radius, p.reduced_mass);
            Ok(path
                .iter()
                .map(|&(d, rate)| {
                    if d <= 0.0 {
                        return 0.0;
                    }
                    let root = (r * d).sqrt();
                    let elastic = 4.0 / 3.0 * e_star * root * d;
                    let sn = 2.0 * e_star * root;
                    clamp(elastic + c * (m * sn).sqrt() * rate, law.limit_force)
                })
                .collect())
        }
        other => Err(format!("no loop reference for the {} law", other.name())),
    }
}

/// The largest deviation of a loop case's force from its reference along the same path,
/// relative to the largest force: max_k |f_k − f_ref,k| / max_k |f_ref,k|.
pub fn loop_force_error(
    case: &Case,
    series: &Series,
    update: AdhesiveUpdate,
) -> Result<f64, String> {
    let col = |name: &str| series.column(name).ok_or(format!("no column `{name}`"));
    let (d, rate, f) = (col("overlap")?, col("overlap_rate")?, col("normal_force")?);
    let path: Vec<(f64, f64)> = d.iter().copied().zip(rate).collect();
    let expected = forces(case, &col("t")?, &path, update)?;
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = f
        .iter()
        .zip(&expected)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    Ok(worst / scale)
}
