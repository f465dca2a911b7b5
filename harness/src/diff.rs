//! `dembench diff RUN_A RUN_B`: what changed from one run to another, for any run the harness
//! writes. RUN_A is the reference, RUN_B the run judged.
//!
//! | run | found by | compared | a change |
//! |---|---|---|---|
//! | verify | `verify.json` | each case's, code's measured quantity and series column ([`crate::baseline::compare`]) | relative difference above `--tolerance` (1e-9) |
//! | dt sweep | `sweep.json` | each run's (code, Δt) measured values | relative difference above `--tolerance` |
//! | stability sweep | `stability.json` | each run's (code, value) class | any other class |
//! | bench | `bench.json` | each deck's, code's (threads, ranks) particle-steps per CPU-second and per wall second | a slowdown above `--threshold` percent (5) and above the noise |
//!
//! The noise of a bench row is the spread of its repeats, (max − min)/median of the
//! throughputs of `dembench bench --repeat N`, the larger of the two runs'. A row measured once
//! has no noise estimate; its diff says so and judges by the threshold alone. Runs that only one
//! side holds are listed, not judged.

use crate::outcome::{BenchResult, BenchSuite, StabilityReport, SweepReport, VerifyReport};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What kind of run a directory holds, by the file it has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    Verify,
    SweepDt,
    Stability,
    Bench,
}

impl Kind {
    const FILES: [(&'static str, Kind); 4] = [
        ("verify.json", Kind::Verify),
        ("sweep.json", Kind::SweepDt),
        ("stability.json", Kind::Stability),
        ("bench.json", Kind::Bench),
    ];

    /// The kind of run in `dir`.
    pub fn of(dir: &Path) -> Result<Kind, String> {
        Self::FILES
            .iter()
            .find(|(f, _)| dir.join(f).is_file())
            .map(|(_, k)| *k)
            .ok_or_else(|| {
                format!(
                    "{}: no verify.json, sweep.json, stability.json or bench.json: expected the \
                     folder of a verify, sweep or bench run",
                    dir.display()
                )
            })
    }

    fn file(self) -> &'static str {
        Self::FILES.iter().find(|(_, k)| *k == self).unwrap().0
    }

    pub fn word(self) -> &'static str {
        match self {
            Kind::Verify => "verify",
            Kind::SweepDt => "dt sweep",
            Kind::Stability => "stability sweep",
            Kind::Bench => "bench",
        }
    }
}

/// One compared item.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Item {
    /// The case (deck) and code: `collision/linear-e0.9 [engine]`, with the run's setting.
    pub run: String,
    pub quantity: String,
    pub a: String,
    pub b: String,
    /// (b − a)/|a| for a value; for a bench throughput the slowdown 1 − b/a; none for a class.
    pub relative: Option<f64>,
    /// A bench row's noise (the larger relative spread of the two runs' repeats).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<f64>,
    pub changed: bool,
}

/// The diff of two runs, as written to `diff.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Diff {
    pub kind: Kind,
    pub a: PathBuf,
    pub b: PathBuf,
    /// The relative tolerance of values.
    pub tolerance: f64,
    /// The slowdown of a bench that counts as a change [%].
    pub threshold_percent: f64,
    pub compared: usize,
    /// The changed items (every compared row for a bench).
    pub items: Vec<Item>,
    /// Runs that one side holds and the other does not, and other remarks.
    pub notes: Vec<String>,
}

impl Diff {
    pub fn changes(&self) -> usize {
        self.items.iter().filter(|i| i.changed).count()
    }

    pub fn ok(&self) -> bool {
        self.changes() == 0
    }

    /// One line per change (per row for a bench), the notes, and the count.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for i in &self.items {
            let change = match (self.kind, i.relative) {
                (Kind::Bench, Some(r)) => format!(
                    "{}, noise {}",
                    slower(r),
                    i.noise.map_or("not measured".into(), percent)
                ),
                (_, Some(r)) => format!("relative {r:.3e}"),
                (_, None) => "class changed".into(),
            };
            let mark = if i.changed { "changed" } else { "same" };
            if i.quantity.starts_with("curve:") {
                let r = i.relative.unwrap_or(f64::NAN);
                s += &format!(
                    "{mark}: {} {}: differs by {r:.3e} of A's largest |value| ({})\n",
                    i.run, i.quantity, i.b
                );
            } else {
                s += &format!(
                    "{mark}: {} {}: {} → {} ({change})\n",
                    i.run, i.quantity, i.a, i.b
                );
            }
        }
        for n in &self.notes {
            s += &format!("note: {n}\n");
        }
        s += &format!(
            "diff ({}): {} of {} compared changed\n",
            self.kind.word(),
            self.changes(),
            self.compared
        );
        s
    }
}

fn percent(r: f64) -> String {
    format!("{:.1} %", 100.0 * r)
}

/// A slowdown as people say it: `8.6 % slower`, or `2.3 % faster`.
fn slower(r: f64) -> String {
    if r < 0.0 {
        format!("{} faster", percent(-r))
    } else {
        format!("{} slower", percent(r))
    }
}

fn read<T: serde::de::DeserializeOwned>(dir: &Path, kind: Kind) -> Result<T, String> {
    let path = dir.join(kind.file());
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The diff of `b` against `a`.
pub fn diff(a: &Path, b: &Path, tolerance: f64, threshold_percent: f64) -> Result<Diff, String> {
    let (ka, kb) = (Kind::of(a)?, Kind::of(b)?);
    if ka != kb {
        return Err(format!(
            "{} is a {} run and {} a {} run: a diff compares runs of one kind",
            a.display(),
            ka.word(),
            b.display(),
            kb.word()
        ));
    }
    let mut d = Diff {
        kind: ka,
        a: a.to_path_buf(),
        b: b.to_path_buf(),
        tolerance,
        threshold_percent,
        compared: 0,
        items: Vec::new(),
        notes: Vec::new(),
    };
    match ka {
        Kind::Verify => verify(&mut d, read(a, ka)?, read(b, ka)?),
        Kind::SweepDt => sweep(&mut d, read(a, ka)?, read(b, ka)?),
        Kind::Stability => stability(&mut d, read(a, ka)?, read(b, ka)?),
        Kind::Bench => {
            let suite = |dir: &Path| -> Result<BenchSuite, String> {
                let path = dir.join("bench.json");
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                BenchSuite::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))
            };
            bench(&mut d, &suite(a)?, &suite(b)?)
        }
    }
    Ok(d)
}

fn verify(d: &mut Diff, a: VerifyReport, b: VerifyReport) {
    let c = crate::baseline::compare(&b, &d.b, &a, &d.a, d.tolerance);
    d.compared = c.compared;
    d.items = c
        .changes
        .iter()
        .map(|x| {
            let curve = x.quantity.starts_with("curve:");
            Item {
                run: format!("{} [{}]", x.case, x.code),
                quantity: x.quantity.clone(),
                a: if curve {
                    "-".into()
                } else {
                    format!("{:e}", x.baseline)
                },
                b: match (curve, x.rms) {
                    (true, Some(rms)) => format!("RMS {rms:.3e}"),
                    (true, None) => "-".into(),
                    (false, _) => format!("{:e}", x.now),
                },
                relative: Some(x.relative),
                noise: None,
                changed: true,
            }
        })
        .collect();
    d.notes
        .extend(c.only_in_baseline.iter().map(|k| format!("only in A: {k}")));
    d.notes
        .extend(c.only_now.iter().map(|k| format!("only in B: {k}")));
}

/// Pairs the rows of two lists by a key; the unpaired are noted.
fn pair<'a, T>(
    d: &mut Diff,
    a: &'a [T],
    b: &'a [T],
    key: impl Fn(&T) -> String,
) -> Vec<(String, &'a T, &'a T)> {
    let mut pairs = Vec::new();
    for x in a {
        let k = key(x);
        match b.iter().find(|y| key(y) == k) {
            Some(y) => pairs.push((k, x, y)),
            None => d.notes.push(format!("only in A: {k}")),
        }
    }
    for y in b {
        let k = key(y);
        if !a.iter().any(|x| key(x) == k) {
            d.notes.push(format!("only in B: {k}"));
        }
    }
    pairs
}

fn sweep(d: &mut Diff, a: SweepReport, b: SweepReport) {
    let key =
        |r: &crate::outcome::SweepRun| format!("{} [{}] dt = t_c/{}", a.case, r.code, r.divisions);
    for (k, x, y) in pair(d, &a.runs, &b.runs, key) {
        for (q, va) in &x.values {
            let Some(vb) = y.values.get(q) else {
                d.notes.push(format!("{k}: {q} only in A"));
                continue;
            };
            d.compared += 1;
            let r = crate::baseline::relative(*vb, *va);
            let changed = r > d.tolerance || r.is_nan();
            if changed {
                d.items.push(Item {
                    run: k.clone(),
                    quantity: q.clone(),
                    a: format!("{va:e}"),
                    b: format!("{vb:e}"),
                    relative: Some(r),
                    noise: None,
                    changed,
                });
            }
        }
    }
}

fn stability(d: &mut Diff, a: StabilityReport, b: StabilityReport) {
    let p = a.parameter.as_str();
    let key =
        |r: &crate::outcome::StabilityRun| format!("{} [{}] {p} = {}", a.case, r.code, r.value);
    for (k, x, y) in pair(d, &a.runs, &b.runs, key) {
        d.compared += 1;
        if x.class != y.class {
            d.items.push(Item {
                run: k,
                quantity: "class".into(),
                a: x.class.word().into(),
                b: y.class.word().into(),
                relative: None,
                noise: None,
                changed: true,
            });
        }
    }
}

/// The relative spread of a row's repeats, (max − min)/median; none for fewer than two.
pub fn noise(samples: &[f64]) -> Option<f64> {
    if samples.len() < 2 {
        return None;
    }
    let mut s = samples.to_vec();
    s.sort_by(f64::total_cmp);
    let median = s[s.len() / 2];
    Some((s[s.len() - 1] - s[0]) / median)
}

/// A bench measure of a row in A and B: its name, the two values and the two runs' repeats.
type Measure<'a> = (&'static str, Option<f64>, Option<f64>, &'a [f64], &'a [f64]);

fn bench(d: &mut Diff, a: &BenchSuite, b: &BenchSuite) {
    let rows = |s: &BenchSuite| -> Vec<(String, BenchResult)> {
        s.cases
            .iter()
            .chain(&s.scaling)
            .flat_map(|c| c.results.iter().map(move |r| (c.case.clone(), r.clone())))
            .collect()
    };
    let key = |(deck, r): &(String, BenchResult)| {
        let mut k = format!("{deck} [{}]", r.code);
        if let Some(t) = r.threads {
            k += &format!(" {t} thr");
        }
        if let Some(n) = r.ranks {
            k += &format!(" {n} rk");
        }
        k
    };
    let (ra, rb) = (rows(a), rows(b));
    let mut unmeasured = false;
    for (k, (_, x), (_, y)) in pair(d, &ra, &rb, key) {
        let measures: [Measure; 2] = [
            (
                "particle-steps per CPU-second",
                x.particle_steps_per_cpu_second,
                y.particle_steps_per_cpu_second,
                &x.samples_cpu,
                &y.samples_cpu,
            ),
            (
                "particle-steps per wall second",
                x.particle_steps_per_second,
                y.particle_steps_per_second,
                &x.samples_wall,
                &y.samples_wall,
            ),
        ];
        for (q, va, vb, sa, sb) in measures {
            let (Some(va), Some(vb)) = (va, vb) else {
                continue;
            };
            d.compared += 1;
            let slowdown = 1.0 - vb / va;
            let noise = match (noise(sa), noise(sb)) {
                (Some(p), Some(q)) => Some(p.max(q)),
                (p, q) => p.or(q),
            };
            unmeasured |= noise.is_none();
            let changed =
                100.0 * slowdown > d.threshold_percent && noise.is_none_or(|n| slowdown > n);
            d.items.push(Item {
                run: k.clone(),
                quantity: q.into(),
                a: format!("{va:.3e}"),
                b: format!("{vb:.3e}"),
                relative: Some(slowdown),
                noise,
                changed,
            });
        }
    }
    if unmeasured {
        d.notes.push(
            "a row measured once has no noise estimate (run dembench bench --repeat 3 on each \
             side): it is judged by the threshold alone"
                .into(),
        );
    }
}

/// Writes `diff.json` and `index.html` into `out`.
pub fn write(d: &Diff, out: &Path) -> Result<(), String> {
    use crate::report::page::{Cell, Page};
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(d).map_err(|e| e.to_string())?;
    std::fs::write(out.join("diff.json"), json + "\n").map_err(|e| e.to_string())?;
    let mut page = Page::new(&format!("dembench diff ({})", d.kind.word()));
    page.paragraph(&format!(
        "A: {}. B: {}. {} of {} compared changed (values: relative tolerance {:e}; bench: a \
         slowdown above {} % and above the noise).",
        d.a.display(),
        d.b.display(),
        d.changes(),
        d.compared,
        d.tolerance,
        d.threshold_percent
    ));
    let rows = d.items.iter().map(|i| {
        vec![
            Cell::text(&i.run),
            Cell::text(&i.quantity),
            Cell::text(&i.a),
            Cell::text(&i.b),
            Cell::text(&match (d.kind, i.relative) {
                (Kind::Bench, Some(r)) => slower(r),
                (_, Some(r)) => format!("{r:.3e}"),
                (_, None) => "-".into(),
            }),
            Cell::text(&i.noise.map_or("-".into(), percent)),
            if i.changed {
                Cell::class("changed", "fail")
            } else {
                Cell::class("same", "pass")
            },
        ]
    });
    page.table(&["run", "quantity", "A", "B", "change", "noise", ""], rows);
    for n in &d.notes {
        page.paragraph(n);
    }
    std::fs::write(out.join("index.html"), page.finish()).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bench suite of one deck with one engine row: its throughput and its repeats.
    fn suite(cpu: f64, samples: &[f64]) -> BenchSuite {
        let json = serde_json::json!({
            "cases": [{
                "case": "bench/settle-10k",
                "threads_engine": 1,
                "results": [{
                    "code": "engine", "status": "finished", "message": null,
                    "particles": 10000, "steps": 100, "threads": 1,
                    "wall_seconds": 1.0, "cpu_seconds": 1.0,
                    "particle_steps_per_second": null,
                    "particle_steps_per_cpu_second": cpu,
                    "engine_ratio_wall": null, "engine_ratio_cpu": null,
                    "final_kinetic_energy": null,
                    "samples_cpu": samples,
                }],
            }],
        });
        serde_json::from_value(json).unwrap()
    }

    fn judged(a: &BenchSuite, b: &BenchSuite, threshold: f64) -> Diff {
        let mut d = Diff {
            kind: Kind::Bench,
            a: "a".into(),
            b: "b".into(),
            tolerance: 0.0,
            threshold_percent: threshold,
            compared: 0,
            items: Vec::new(),
            notes: Vec::new(),
        };
        bench(&mut d, a, b);
        d
    }

    #[test]
    fn noise_is_the_relative_range_of_the_repeats() {
        assert_eq!(noise(&[1.0]), None);
        let n = noise(&[9.0, 10.0, 12.0]).unwrap();
        assert!((n - 0.3).abs() < 1e-12, "{n}");
    }

    /// 20 % slower with repeats spread by 2 % is a change at a 5 % threshold; 3 % slower is
    /// not (below the threshold), nor is 20 % slower when the repeats spread by 30 %.
    #[test]
    fn a_slowdown_counts_past_the_threshold_and_the_noise() {
        let a = suite(1e7, &[0.99e7, 1e7, 1.01e7]);
        let d = judged(&a, &suite(0.8e7, &[0.79e7, 0.8e7, 0.81e7]), 5.0);
        assert_eq!((d.compared, d.changes()), (1, 1), "{}", d.text());
        let r = d.items[0].relative.unwrap();
        assert!((r - 0.2).abs() < 1e-12 && d.items[0].noise.unwrap() < 0.03);
        let d = judged(&a, &suite(0.97e7, &[0.96e7, 0.97e7, 0.98e7]), 5.0);
        assert_eq!(d.changes(), 0, "{}", d.text());
        let d = judged(&a, &suite(0.8e7, &[0.7e7, 0.8e7, 0.94e7]), 5.0);
        assert_eq!(d.changes(), 0, "{}", d.text());
        // Measured once on both sides: the threshold alone, and a note that says so.
        let d = judged(&suite(1e7, &[]), &suite(0.8e7, &[]), 5.0);
        assert_eq!(d.changes(), 1, "{}", d.text());
        assert!(
            d.notes.iter().any(|n| n.contains("--repeat")),
            "{:?}",
            d.notes
        );
        // Faster is never a change.
        let d = judged(&suite(1e7, &[]), &suite(2e7, &[]), 5.0);
        assert_eq!(d.changes(), 0);
        assert!(d.text().contains("100.0 % faster"), "{}", d.text());
    }
}
