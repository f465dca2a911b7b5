//! The laws a scene can name, and the one place where its choice becomes a concrete type.
//!
//! A [`LawSpec`] is the `[contact]` table of a case file: a normal model and up to three
//! friction parts, each its part's own parameter struct. [`with_law`] validates it, builds each
//! part in the run's floating-point type and hands the composed [`ContactLaw`] to a
//! [`LawVisitor`], so that everything the visitor does (the whole time loop) is monomorphised
//! for that law: no per-contact branch on the choice of model.
//!
//! Which choices are types and which are flags, as criterion measured them (README, "The
//! contact model"): the precision, the normal law and sliding friction are types (a law
//! without sliding has no tangential history and no tangential code). Rolling and torsion are
//! types for the two common cases, both off and rolling alone; with torsion on, each of the two
//! is an `Option` (a flag costs about 10 % of a contact's time where a type costs nothing, and
//! torsion is the rare part). Hertz–Mindlin sliding is a type with both spin parts `Option`s. The
//! clamp of attractive forces is a flag (within the noise of the const generic it replaced). That
//! makes 2 × 4 × (2 × 3 + 1) = 56 compositions of the force loop.
//!
//! **Registering a normal law** is one variant in [`NormalModel`] and one line in the
//! `each_normal!` macro below; see the crate docs, "Adding a contact law".

use super::friction::{
    CoulombParams, FrictionPart, MindlinParams, Off, RollingResistance, SlidingFriction,
    TorsionResistance,
};
use super::law::{ContactLaw, Law};
use super::normal::{
    HertzParams, LinearParams, LudingParams, NormalForce, NormalParams, SinteringParams,
};
use super::param::ParamError;
use super::real::{Precision, Real};
use crate::dimension::Dimension;
use crate::material::Elastic;
use serde::Deserialize;

/// `[contact.normal]`: the normal model, by its `model` name, with its parameters.
///
/// Non-exhaustive: code outside the engine that matches on it (the harness's backends,
/// references and sweeps) has a default arm, so a new law is "unsupported" there until it is
/// mapped, and adding one touches no backend.
// The sintering law's tables sit inline (16 rows each), so that a spec stays `Copy`; a spec is
// read once per run, never per contact.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(tag = "model", rename_all = "lowercase")]
#[non_exhaustive]
pub enum NormalModel {
    /// f_n = k·δ + γ·δ̇ ([`crate::contact::normal::linear`]).
    Linear(LinearParams),
    /// f_n = (4/3)·E*·√(R*δ)·δ + γ·δ̇ ([`crate::contact::normal::hertz`]).
    Hertz(HertzParams),
    /// Luding's adhesive elasto-plastic law ([`crate::contact::normal::luding`]).
    Luding(LudingParams),
    /// Luding's law with time- and temperature-dependent stiffness
    /// ([`crate::contact::normal::sintering`]).
    Sintering(SinteringParams),
}

/// Runs `$body` with `$p` bound to the parameters of whichever normal model `$model` holds:
/// every arm is typed by its own law. This is the registry of normal laws.
macro_rules! each_normal {
    ($model:expr, $p:ident => $body:expr) => {
        match $model {
            NormalModel::Linear($p) => $body,
            NormalModel::Hertz($p) => $body,
            NormalModel::Luding($p) => $body,
            NormalModel::Sintering($p) => $body,
        }
    };
}

fn name_of<P: NormalParams>(_: &P) -> &'static str {
    P::NAME
}

impl NormalModel {
    /// The model's name in a case file.
    pub fn name(&self) -> &'static str {
        each_normal!(self, p => name_of(p))
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        each_normal!(self, p => p.validate())
    }

    /// Whether the total normal force is clamped at zero.
    pub fn limit_force(&self) -> bool {
        each_normal!(self, p => p.limit_force())
    }

    /// Whether the law needs every partner's E and ν.
    pub fn needs_moduli(&self) -> bool {
        each_normal!(self, p => p.needs_moduli())
    }

    /// `Ok` when the law is defined in this dimension, or why not.
    pub fn check_dimension(&self, dimension: Dimension) -> Result<(), String> {
        each_normal!(self, p => p.check_dimension(dimension))
    }
}

/// `[contact.tangential]`: the sliding model, by its `model` name (non-exhaustive, as
/// [`NormalModel`]).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(tag = "model", rename_all = "lowercase")]
#[non_exhaustive]
pub enum TangentialModel {
    /// A tangential Coulomb spring ([`crate::contact::friction::sliding`]).
    Sliding(CoulombParams),
    /// Hertz–Mindlin: k_t = 8·G*·√(R*·δ) ([`crate::contact::friction::mindlin`]).
    Mindlin(MindlinParams),
}

impl TangentialModel {
    /// The model's name in a case file.
    pub fn name(&self) -> &'static str {
        match self {
            TangentialModel::Sliding(_) => "sliding",
            TangentialModel::Mindlin(_) => "mindlin",
        }
    }
}

/// `[contact] friction_load`: what normal load the Coulomb limits of the friction parts take.
///
/// A dashpot that is not clamped pulls at the end of a contact (f_n < 0), and LIGGGHTS and
/// LAMMPS still load the friction limits with |f_n| then: the contact resists sliding while it
/// separates. `Compressive` takes max(f_n, 0) instead (for Luding's law, of f_n + kc·δ).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum FrictionLoad {
    /// |f_n| (LIGGGHTS, LAMMPS).
    #[default]
    Magnitude,
    /// max(f_n, 0): no friction while the dashpot pulls.
    Compressive,
}

/// `[contact]`: the parts of a scene's contact law; a part left out is off.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LawSpec {
    pub normal: NormalModel,
    pub tangential: Option<TangentialModel>,
    pub rolling: Option<CoulombParams>,
    pub torsion: Option<CoulombParams>,
    /// The normal load of the friction limits.
    #[serde(default)]
    pub friction_load: FrictionLoad,
}

impl LawSpec {
    /// A law with only a normal part.
    pub fn normal(normal: NormalModel) -> Self {
        LawSpec {
            normal,
            tangential: None,
            rolling: None,
            torsion: None,
            friction_load: FrictionLoad::Magnitude,
        }
    }

    /// The linear sliding spring's parameters, when that is the tangential model.
    pub fn sliding(&self) -> Option<CoulombParams> {
        match self.tangential {
            Some(TangentialModel::Sliding(p)) => Some(p),
            _ => None,
        }
    }

    /// The Hertz–Mindlin part's parameters, when that is the tangential model.
    pub fn mindlin(&self) -> Option<MindlinParams> {
        match self.tangential {
            Some(TangentialModel::Mindlin(p)) => Some(p),
            _ => None,
        }
    }

    /// Whether some part needs every partner's E and ν.
    pub fn needs_moduli(&self) -> bool {
        self.normal.needs_moduli() || self.mindlin().is_some()
    }

    /// Checks every part; the error names the field within `[contact]` (`normal.k1`,
    /// `tangential.mu_dynamic`, …).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.normal.validate().map_err(|e| e.within("normal"))?;
        for (table, spring) in [
            ("tangential", self.sliding()),
            ("rolling", self.rolling),
            ("torsion", self.torsion),
        ] {
            if let Some(s) = spring {
                s.validate().map_err(|e| e.within(table))?;
            }
        }
        if let Some(m) = self.mindlin() {
            m.validate().map_err(|e| e.within("tangential"))?;
        }
        Ok(())
    }
}

/// Something to do with a concrete law (a generic closure).
pub trait LawVisitor {
    type Output;
    fn visit<L: Law + 'static>(self, law: L) -> Self::Output;
}

/// Validates `spec`, builds its law in `precision` for contact partners with these elastic
/// constants (see [`NormalParams::build`]), and calls `f` with it.
pub fn with_law<R>(
    spec: &LawSpec,
    precision: Precision,
    elastic: &[Option<Elastic>],
    f: impl LawVisitor<Output = R>,
) -> Result<R, String> {
    spec.validate().map_err(|e| e.to_string())?;
    match precision {
        Precision::F64 => with_normal::<f64, R>(spec, elastic, f),
        Precision::F32 => with_normal::<f32, R>(spec, elastic, f),
    }
}

fn with_normal<S: Real, R>(
    spec: &LawSpec,
    elastic: &[Option<Elastic>],
    f: impl LawVisitor<Output = R>,
) -> Result<R, String> {
    each_normal!(&spec.normal, p => {
        let normal = p.build::<S>(elastic)?;
        with_sliding(spec, normal, elastic, f)
    })
}

fn with_sliding<N: NormalForce + 'static, R>(
    spec: &LawSpec,
    normal: N,
    elastic: &[Option<Elastic>],
    f: impl LawVisitor<Output = R>,
) -> Result<R, String> {
    Ok(match spec.tangential {
        None => with_spin(spec, normal, Off, f),
        Some(TangentialModel::Sliding(p)) => {
            let sliding = SlidingFriction {
                spring: p.spring::<N::Real>(),
            };
            with_spin(spec, normal, sliding, f)
        }
        // The rarer part: its rolling and torsion are `Option`s, one composition per law.
        Some(TangentialModel::Mindlin(p)) => {
            let sliding = p.build::<N::Real>(elastic)?;
            with_optional_spin(spec, normal, sliding, f)
        }
    })
}

fn with_spin<N, T, R>(spec: &LawSpec, normal: N, sliding: T, f: impl LawVisitor<Output = R>) -> R
where
    N: NormalForce + 'static,
    T: FrictionPart<N::Real> + 'static,
{
    let non_negative = spec.normal.limit_force();
    let compressive_load = spec.friction_load == FrictionLoad::Compressive;
    let rolling = |p: CoulombParams| RollingResistance {
        spring: p.spring::<N::Real>(),
    };
    match (spec.rolling, spec.torsion) {
        (None, None) => {
            return f.visit(ContactLaw {
                normal,
                sliding,
                rolling: Off,
                torsion: Off,
                non_negative,
                compressive_load,
            })
        }
        (Some(r), None) => {
            return f.visit(ContactLaw {
                normal,
                sliding,
                rolling: rolling(r),
                torsion: Off,
                non_negative,
                compressive_load,
            })
        }
        _ => {}
    }
    with_optional_spin(spec, normal, sliding, f)
}

/// Rolling and torsion each as an `Option`.
fn with_optional_spin<N, T, R>(
    spec: &LawSpec,
    normal: N,
    sliding: T,
    f: impl LawVisitor<Output = R>,
) -> R
where
    N: NormalForce + 'static,
    T: FrictionPart<N::Real> + 'static,
{
    let spring = |p: CoulombParams| p.spring::<N::Real>();
    f.visit(ContactLaw {
        normal,
        sliding,
        rolling: spec
            .rolling
            .map(|p| RollingResistance { spring: spring(p) }),
        torsion: spec
            .torsion
            .map(|p| TorsionResistance { spring: spring(p) }),
        non_negative: spec.normal.limit_force(),
        compressive_load: spec.friction_load == FrictionLoad::Compressive,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every model deserialises from its own `model` name, and the name it reports is that one.
    #[test]
    fn model_names_round_trip() {
        #[derive(Deserialize)]
        struct Table {
            normal: NormalModel,
        }
        for text in [
            "model = 'linear'\nstiffness = 1.0",
            "model = 'hertz'",
            "model = 'luding'\nk1 = 1.0\nk2_max = 2.0\nphi_f = 0.05",
        ] {
            let t: Table = toml::from_str(&format!("[normal]\n{text}")).unwrap();
            assert_eq!(t.normal.name(), text.split('\'').nth(1).unwrap());
        }
        let typo = toml::from_str::<Table>("[normal]\nmodel = 'linear'\nstifness = 1.0");
        assert!(typo
            .err()
            .unwrap()
            .to_string()
            .contains("unknown field `stifness`"));
    }

    #[test]
    fn validation_names_the_part() {
        let spec = LawSpec {
            rolling: Some(CoulombParams {
                stiffness: 1.0,
                damping: 0.0,
                mu_static: 0.1,
                mu_dynamic: Some(0.2),
            }),
            ..LawSpec::normal(NormalModel::Linear(LinearParams {
                stiffness: 1.0,
                damping: None,
                restitution: None,
                limit_force: false,
                restitution_rule: crate::contact::normal::calibrate::RestitutionRule::Realised,
            }))
        };
        assert_eq!(spec.validate().unwrap_err().field, "rolling.mu_dynamic");
    }
}
