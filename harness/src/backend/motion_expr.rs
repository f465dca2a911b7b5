//! A prescribed wall motion as text the external codes evaluate: s(t) and ṡ(t) of an
//! [`engine::wall::WallMotion`], written once in the syntax that both LIGGGHTS' equal-style
//! variables and Python read.
//!
//! The expressions use `cos`, `sin`, `floor`, `abs`, `PI`, the comparisons `<`, `<=`, `>=`
//! (1 or 0 in LIGGGHTS, True or False in Python, which multiply as 1 and 0) and no power: a
//! LIGGGHTS formula reads them as written (`PI` is its constant), a Python script after
//! `from math import cos, sin, floor, pi as PI` (`abs` is a builtin). Each branch of a profile
//! is a product with its time window's indicator, and no branch divides by a duration that can
//! be zero, so both codes evaluate the same piecewise function as the engine
//! (`engine/src/wall/control.rs`), to round-off.

use engine::wall::{Cycles, Pressure, WallMotion, Wave};

/// The Python import the expressions need.
pub const PYTHON_IMPORT: &str = "from math import cos, sin, floor, pi as PI";

/// s(t) [m] with `t` the time (an expression, put in parentheses here).
pub fn displacement(m: &WallMotion, t: &str) -> String {
    let t = format!("({t})");
    match *m {
        WallMotion::Cosine {
            displacement,
            duration,
        } => cosine_displacement(displacement, duration, &t),
        WallMotion::Ramp { velocity, duration } => {
            format!("({velocity:?}*(({t}<{duration:?})*{t}+({t}>={duration:?})*{duration:?}))")
        }
        WallMotion::Cyclic(c) => cycles_value(&c, &t),
    }
}

/// p(t) [Pa] of a stress-controlled wall with `t` the time; `None` for a ramp, which the
/// scripts do not take.
pub fn pressure(p: &Pressure, t: &str) -> Option<String> {
    let t = format!("({t})");
    match *p {
        Pressure::Constant(p) => Some(format!("{p:?}")),
        Pressure::Cyclic { from, cycles } => {
            Some(format!("({from:?}+{})", cycles_value(&cycles, &t)))
        }
        Pressure::Ramp { .. } => None,
    }
}

/// The value of a cycles program at `t` (parenthesised): a cosine ramp to the low point, the
/// cycles, and the low point after them.
fn cycles_value(c: &Cycles, t: &str) -> String {
    let inside = window(c, t);
    let swing = match c.wave {
        Wave::Cosine => format!(
            "{:?}*(1.0-cos(2.0*PI*({t}-{:?})/{:?}))",
            c.amplitude, c.ramp, c.period
        ),
        Wave::Triangle => {
            let u = phase(c, t);
            format!(
                "{:?}*(1.0-abs(1.0-2.0*({u}-floor({u}))))",
                2.0 * c.amplitude
            )
        }
    };
    let ramp = if c.ramp > 0.0 {
        format!(
            "({t}<{:?})*{}+",
            c.ramp,
            cosine_displacement(c.low, c.ramp, t)
        )
    } else {
        String::new()
    };
    format!("({ramp}({t}>={:?})*{:?}+{inside}*{swing})", c.ramp, c.low)
}

/// ṡ(t) [m/s] with `t` the time.
pub fn speed(m: &WallMotion, t: &str) -> String {
    let t = format!("({t})");
    match *m {
        WallMotion::Cosine {
            displacement,
            duration,
        } => cosine_speed(displacement, duration, &t),
        WallMotion::Ramp { velocity, duration } => {
            format!("({velocity:?}*({t}<{duration:?}))")
        }
        WallMotion::Cyclic(c) => {
            let inside = window(&c, &t);
            let wave = match c.wave {
                Wave::Cosine => format!(
                    "{:?}*(2.0*PI/{:?})*sin(2.0*PI*({t}-{:?})/{:?})",
                    c.amplitude, c.period, c.ramp, c.period
                ),
                Wave::Triangle => {
                    let u = phase(&c, &t);
                    format!(
                        "{:?}*(1.0-2.0*(({u}-floor({u}))>=0.5))",
                        4.0 * c.amplitude / c.period
                    )
                }
            };
            let ramp = if c.ramp > 0.0 {
                format!("({t}<{:?})*{}+", c.ramp, cosine_speed(c.low, c.ramp, &t))
            } else {
                String::new()
            };
            format!("({ramp}{inside}*{wave})")
        }
    }
}

fn cosine_displacement(d: f64, duration: f64, t: &str) -> String {
    format!("(0.5*{d:?}*(1.0-cos(PI*({t}<{duration:?})*{t}/{duration:?}+PI*({t}>={duration:?}))))")
}

fn cosine_speed(d: f64, duration: f64, t: &str) -> String {
    format!("(0.5*{d:?}*(PI/{duration:?})*sin((PI/{duration:?})*{t})*({t}<={duration:?}))")
}

/// 1 within the cycles, T_r ≤ t < T_r + N·T.
fn window(c: &Cycles, t: &str) -> String {
    format!("({t}>={:?})*({t}<{:?})", c.ramp, c.end())
}

/// u = (t − T_r)/T.
fn phase(c: &Cycles, t: &str) -> String {
    format!("(({t}-{:?})/{:?})", c.ramp, c.period)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Evaluates an expression with Python, as YADE's scripts do, at times `ts`.
    fn python(expr: &str, ts: &[f64]) -> Option<Vec<f64>> {
        let code = format!("{PYTHON_IMPORT}\nfor t in {ts:?}:\n    print(repr(float({expr})))\n");
        let out = std::process::Command::new("python3")
            .arg("-c")
            .arg(code)
            .output()
            .ok()?;
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        Some(
            String::from_utf8_lossy(&out.stdout)
                .lines()
                .map(|l| l.parse().unwrap())
                .collect(),
        )
    }

    /// Each profile's expressions, evaluated by Python, are the engine's s(t) and ṡ(t) to
    /// round-off, across every branch (ramp, cycles, both reversals, after the end).
    #[test]
    fn expressions_evaluate_to_the_engines_profile() {
        let motions = [
            WallMotion::Cosine {
                displacement: -2e-4,
                duration: 0.01,
            },
            WallMotion::Ramp {
                velocity: 3e-3,
                duration: 0.02,
            },
            WallMotion::Cyclic(Cycles {
                low: 1e-5,
                ramp: 0.004,
                amplitude: 2e-6,
                period: 0.003,
                cycles: 3,
                wave: Wave::Cosine,
            }),
            WallMotion::Cyclic(Cycles {
                low: 0.0,
                ramp: 0.0,
                amplitude: 2e-6,
                period: 0.003,
                cycles: 2,
                wave: Wave::Triangle,
            }),
        ];
        let ts: Vec<f64> = (0..=70).map(|k| k as f64 * 2.17e-4).collect();
        for m in &motions {
            let (Some(s), Some(v)) = (
                python(&displacement(m, "t"), &ts),
                python(&speed(m, "t"), &ts),
            ) else {
                panic!("python3 is needed by this test (YADE's scripts are Python)");
            };
            for (k, &t) in ts.iter().enumerate() {
                let (se, ve) = (m.displacement(t), m.speed(t));
                assert!(
                    (s[k] - se).abs() <= 1e-12 * se.abs().max(1e-9),
                    "{m:?} s({t}): {} vs {se}",
                    s[k]
                );
                assert!(
                    (v[k] - ve).abs() <= 1e-12 * ve.abs().max(1e-9),
                    "{m:?} v({t}): {} vs {ve}",
                    v[k]
                );
            }
        }
    }

    /// A cycled pressure's expression, evaluated by Python, is the engine's p(t) to round-off.
    #[test]
    fn pressure_evaluates_to_the_engines_program() {
        let p = Pressure::Cyclic {
            from: 1e4,
            cycles: Cycles {
                low: 5e3,
                ramp: 0.004,
                amplitude: 4e3,
                period: 0.003,
                cycles: 3,
                wave: Wave::Triangle,
            },
        };
        let ts: Vec<f64> = (0..=70).map(|k| k as f64 * 2.17e-4).collect();
        let Some(values) = python(&pressure(&p, "t").unwrap(), &ts) else {
            panic!("python3 is needed by this test (YADE's scripts are Python)");
        };
        for (k, &t) in ts.iter().enumerate() {
            let want = p.at(t);
            assert!(
                (values[k] - want).abs() <= 1e-12 * want,
                "p({t}): {} vs {want}",
                values[k]
            );
        }
        assert_eq!(
            pressure(&Pressure::Constant(2.5), "t").as_deref(),
            Some("2.5")
        );
    }
}
