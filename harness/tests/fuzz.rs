//! Property-based tests of the case format (issue 20): random mutations of every shipped case
//! and random two-body cases with hostile numbers. Loading, building and validating any of
//! them never panics, each refusal names a field or a line, and none takes a second.

use harness::case::{build, load};
use proptest::prelude::*;
use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Every shipped case: its path and text.
fn shipped() -> &'static [(PathBuf, String)] {
    static CASES: OnceLock<Vec<(PathBuf, String)>> = OnceLock::new();
    CASES.get_or_init(|| {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases");
        load::discover(&root)
            .unwrap()
            .into_iter()
            .map(|p| {
                let text = std::fs::read_to_string(&p).unwrap();
                (p, text)
            })
            .collect()
    })
}

/// Numbers and values a hostile user types.
const NASTY: [&str; 16] = [
    "0",
    "-1",
    "-0.0",
    "1e300",
    "-1e300",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "18446744073709551616",
    "\"x\"",
    "[]",
    "true",
    "{}",
    "[1e300, -1e300, nan]",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// The value of the k-th `key = value` line becomes a nasty one.
    Value(usize, usize),
    /// The k-th line goes.
    Delete(usize),
    /// The k-th line appears twice.
    Duplicate(usize),
    /// The text ends after this fraction of it.
    Truncate(f64),
    /// An unknown key after the k-th line.
    Unknown(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..NASTY.len()).prop_map(|(k, v)| Mutation::Value(k, v)),
        1 => any::<usize>().prop_map(Mutation::Delete),
        1 => any::<usize>().prop_map(Mutation::Duplicate),
        1 => (0.0..1.0f64).prop_map(Mutation::Truncate),
        1 => any::<usize>().prop_map(Mutation::Unknown),
    ]
}

fn mutate(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let assignments: Vec<usize> = (0..lines.len())
        .filter(|&k| lines[k].contains(" = ") && !lines[k].trim_start().starts_with('#'))
        .collect();
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    match *m {
        Mutation::Value(k, v) => {
            let k = assignments[k % assignments.len()];
            let key = lines[k].split(" = ").next().unwrap();
            out[k] = format!("{key} = {}", NASTY[v]);
        }
        Mutation::Delete(k) => {
            out.remove(k % lines.len());
        }
        Mutation::Duplicate(k) => {
            let k = k % lines.len();
            out.insert(k, lines[k].to_string());
        }
        Mutation::Truncate(f) => {
            let mut end = (text.len() as f64 * f) as usize;
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            return text[..end].to_string();
        }
        Mutation::Unknown(k) => {
            out.insert(k % lines.len() + 1, "surely_not_a_field = 1".into());
        }
    }
    out.join("\n") + "\n"
}

/// Loads, builds and validates a case text: never a panic; an error names a field or a line;
/// under a second.
fn judge(path: &std::path::Path, text: &str) -> Result<(), TestCaseError> {
    let start = Instant::now();
    let outcome = std::panic::catch_unwind(|| {
        let case = load::parse(path, text).map_err(|e| e.to_string())?;
        let built = build::build(&case).map_err(|e| e.to_string())?;
        harness::compare::cross::validate(&case, &harness::backend::all_code_names())
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok::<_, String>(built.scene.particles.len())
    });
    let elapsed = start.elapsed();
    prop_assert!(outcome.is_ok(), "panicked on:\n{text}");
    if let Ok(Err(e)) = &outcome {
        let one_line = !e.contains('\n');
        let names = e.contains("field `") || e.contains(".toml:");
        prop_assert!(one_line && names, "{e}\non:\n{text}");
        prop_assert!(
            e.starts_with(&path.display().to_string()),
            "the file is not named: {e}"
        );
    }
    prop_assert!(elapsed < Duration::from_secs(1), "{elapsed:?} for:\n{text}");
    Ok(())
}

/// The fuzzer's seed: fixed, so that CI sees the same 856 cases every run; set
/// `DEMBENCH_FUZZ_SEED=random` (with `PROPTEST_CASES=20000`, say) to explore, or a number to
/// replay one exploration.
fn seed() -> proptest::test_runner::RngSeed {
    use proptest::test_runner::RngSeed;
    match std::env::var("DEMBENCH_FUZZ_SEED").as_deref() {
        Ok("random") => RngSeed::Random,
        Ok(n) => RngSeed::Fixed(n.parse().expect("DEMBENCH_FUZZ_SEED: a number or `random`")),
        Err(_) => RngSeed::Fixed(2026),
    }
}

/// The shipped case at `path` (under cases/) with the first line starting `key =` replaced.
fn shipped_with(path: &str, key: &str, value: &str) -> (PathBuf, String) {
    let (p, text) = shipped()
        .iter()
        .find(|(p, _)| p.ends_with(path))
        .unwrap_or_else(|| panic!("{path} is shipped"));
    let mut done = false;
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            if !done && l.starts_with(&format!("{key} =")) {
                done = true;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(done, "{path} has a `{key} =` line");
    (p.clone(), lines.join("\n") + "\n")
}

/// What random seeds found, kept as fixed cases: a lattice spread over 1e302 m overflowed the
/// cell count (an index out of bounds in the engine's cell list), and 10 000 spheres that all
/// overlap took seconds to list their n² pairs before the first overlap was reported.
#[test]
fn what_random_seeds_found_is_refused_cleanly() {
    for (path, key, value) in [
        ("bench/disc-10k.toml", "spacing", "1e300"),
        ("stability/energy-drift-hertz.toml", "spacing", "1e300"),
        ("bench/luding-10k.toml", "radius", "4294967296"),
        ("bench/hertz-10k.toml", "radius", "4294967296"),
    ] {
        let (p, text) = shipped_with(path, key, value);
        judge(&p, &text).unwrap();
    }
    // A 300-digit ratio once filled the wall-overlap message.
    let (p, text) = shipped_with("bench/disc-10k.toml", "spacing", "1e300");
    let e = build::build(&load::parse(&p, &text).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.len() < 400, "{e}");
}

proptest! {
    // No regression files beside the sources: a failure prints its minimal input.
    #![proptest_config(ProptestConfig { cases: 600, failure_persistence: None, rng_seed: seed(), ..ProptestConfig::default() })]

    #[test]
    fn mutated_shipped_cases_are_refused_cleanly(k in any::<usize>(), m in mutation()) {
        let (path, text) = &shipped()[k % shipped().len()];
        judge(path, &mutate(text, &m))?;
    }

    #[test]
    fn random_two_body_cases_are_refused_cleanly(
        radius in 0..NASTY.len() + 3,
        density in 0..NASTY.len() + 3,
        stiffness in 0..NASTY.len() + 3,
        speed in 0..NASTY.len() + 3,
        dt in 0..NASTY.len() + 3,
        duration in 0..NASTY.len() + 3,
        law in 0..3usize,
    ) {
        // An index past NASTY picks a sane value, so that one field at a time goes wrong too.
        let pick = |k: usize, sane: &str| NASTY.get(k).copied().unwrap_or(sane).to_string();
        let normal = match law {
            0 => format!("model = \"linear\"\nstiffness = {}\nrestitution = 0.5", pick(stiffness, "1000.0")),
            1 => "model = \"hertz\"\nrestitution = 0.5".to_string(),
            _ => format!("model = \"luding\"\nk1 = {}\nk2_max = 5000.0\nkc = 100.0\nphi_f = 0.05", pick(stiffness, "1000.0")),
        };
        let text = format!(
            "[case]\nname = \"fuzz/two-body\"\ndescription = \"fuzz\"\nkind = \"collision\"\n\n\
             [time]\ndt = {}\nduration = {}\n\n[[material]]\nname = \"m\"\ndensity = {}\n{elastic}\n\n\
             [contact.normal]\n{normal}\n\n\
             [[particle]]\nmaterial = \"m\"\nradius = {r}\nposition = [-0.001, 0.0, 0.0]\nvelocity = [{v}, 0.0, 0.0]\n\n\
             [[particle]]\nmaterial = \"m\"\nradius = {r}\nposition = [0.001, 0.0, 0.0]\nvelocity = [0.0, 0.0, 0.0]\n",
            pick(dt, "1e-7"),
            pick(duration, "1e-4"),
            pick(density, "2000.0"),
            elastic = if law == 1 {
                format!("youngs_modulus = {}\npoisson_ratio = 0.3", pick(stiffness, "5e7"))
            } else {
                String::new()
            },
            r = pick(radius, "5e-4"),
            v = pick(speed, "1.0"),
        );
        judge(std::path::Path::new("fuzz.toml"), &text)?;
    }
}
