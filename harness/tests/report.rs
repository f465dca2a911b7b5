//! The verification report: a Markdown snapshot, valid plot files, and the HTML page rendered in
//! headless Chromium with every image loaded and no console error.

mod common;

use harness::outcome::in_ci;
use harness::report;
use harness::verify::{self, verify_path};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A report of engine-only runs of a fixed set of cases.
fn engine_report(dir: &Path) -> PathBuf {
    let cases = [
        "collision/linear-e0.5",
        "collision/hertz-elastic",
        "wall/oblique-friction",
        "luding/loop",
        "luding/plastic-adhesive",
        "friction/sliding-to-rolling",
    ];
    let verdicts = cases
        .iter()
        .map(|c| verify_path(&common::root().join(format!("cases/{c}.toml")), dir, &[]))
        .collect();
    let report = verify::report(verdicts, &[]);
    std::fs::write(
        dir.join("verify.json"),
        serde_json::to_string_pretty(&report).unwrap(),
    )
    .unwrap();
    report::write(dir).unwrap()
}

#[test]
fn markdown_summary_of_engine_only_cases() {
    let dir = tempfile::tempdir().unwrap();
    engine_report(dir.path());
    let md = std::fs::read_to_string(dir.path().join("summary.md")).unwrap();
    insta::assert_snapshot!(md);
}

/// Every plot is an SVG document of the size the page declares, with axis labels and a legend.
#[test]
fn plot_files_are_valid_images_of_the_expected_size() {
    let dir = tempfile::tempdir().unwrap();
    let index = engine_report(dir.path());
    let html = std::fs::read_to_string(&index).unwrap();
    let plots: Vec<_> = std::fs::read_dir(dir.path().join("plots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(plots.len() >= 12, "{} plots", plots.len());
    for p in &plots {
        let svg = std::fs::read_to_string(p).unwrap();
        let head = format!(
            "<svg width=\"{}\" height=\"{}\"",
            report::plot::WIDTH,
            report::plot::HEIGHT
        );
        assert!(
            svg.starts_with(&head),
            "{}: {}",
            p.display(),
            &svg[..80.min(svg.len())]
        );
        assert!(svg.trim_end().ends_with("</svg>"), "{}", p.display());
        assert!(
            svg.contains("[s]") || svg.contains("[m]"),
            "{}: no axis units",
            p.display()
        );
        assert!(
            svg.contains(">\nengine\n<") || svg.contains("engine"),
            "{}: no legend",
            p.display()
        );
        let name = format!("plots/{}", p.file_name().unwrap().to_string_lossy());
        assert!(html.contains(&name), "{name} not in the page");
    }
}

/// The DOM of a page as headless Chromium leaves it (scripts run, images loaded), and its
/// stderr log; `None`, loudly (a failure in CI), when Chromium is not installed.
fn dump_dom(index: &Path) -> Option<(String, String)> {
    let Some(chromium) = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|b| harness::backend::on_path(b))
    else {
        let line = "chromium is not installed; install it with: apt-get install -y chromium";
        assert!(!in_ci(), "{line}");
        eprintln!("NOT INSTALLED: {line}: skipping the browser test");
        return None;
    };
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("file://{}", index.display()))
        .output()
        .unwrap();
    Some((
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    ))
}

/// What the page's script reports of its plots (`ok N WxH …` when every image loaded), checked
/// to start with `ok`.
fn plots_status(dom: &str, log: &str) -> String {
    let status = dom
        .split("data-plots=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap_or_else(|| panic!("the page did not report its plots; stderr:\n{log}"));
    assert!(status.starts_with("ok "), "{status}");
    status.to_string()
}

/// Headless Chromium renders the page: every image loads at the plot size, and the page logs no
/// console error.
#[test]
fn report_renders_in_headless_chromium() {
    let dir = tempfile::tempdir().unwrap();
    let index = engine_report(dir.path());
    let Some((dom, log)) = dump_dom(&index) else {
        return;
    };
    let status = plots_status(&dom, &log);
    let sizes: Vec<&str> = status.split_whitespace().skip(2).collect();
    let count: usize = status.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(count >= 12 && sizes.len() == count, "{status}");
    let expected = format!("{}x{}", report::plot::WIDTH, report::plot::HEIGHT);
    assert!(sizes.iter().all(|s| *s == expected), "{status}");
    let console: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("CONSOLE") || l.contains("Failed to load resource"))
        .collect();
    assert!(
        console.is_empty(),
        "console messages:\n{}",
        console.join("\n")
    );
}

/// `verify --baseline` in the browser: a run whose linear stiffness moved from 1000 to
/// 1001 N/m has the "against the baseline" column, with the collision changed in the engine and
/// the unchanged wall case unchanged, the section listing the changes, every plot loaded, and
/// the baseline's curves drawn in light grey.
#[test]
fn the_baseline_column_shows_in_the_browser() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let collision = common::root().join("cases/collision/linear-e0.9.toml");
    let text = std::fs::read_to_string(&collision).unwrap();
    for (folder, stiffness) in [("before", "1000.0"), ("after", "1001.0")] {
        let cases = d.join(folder);
        std::fs::create_dir_all(&cases).unwrap();
        let edited = text.replace("stiffness = 1000.0", &format!("stiffness = {stiffness}"));
        assert_ne!(
            folder == "after",
            edited == text,
            "the constant is in the case"
        );
        std::fs::write(cases.join("collision.toml"), edited).unwrap();
        std::fs::copy(
            common::root().join("cases/wall/linear-e0.5.toml"),
            cases.join("wall.toml"),
        )
        .unwrap();
    }
    let verify = |folder: &str, extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_dembench"))
            .args(["verify", "--codes", "engine", "--cases"])
            .arg(d.join(folder))
            .arg("--out")
            .arg(d.join(format!("run-{folder}")))
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(verify("before", &[]).status.success());
    let base = d.join("run-before");
    let after = verify("after", &["--baseline", base.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&after.stdout);
    assert_eq!(after.status.code(), Some(1), "{stdout}");
    let Some((dom, log)) = dump_dom(&d.join("run-after/index.html")) else {
        return;
    };
    assert!(dom.contains("<th>against the baseline</th>"), "{dom}");
    let row = |case: &str| {
        dom.split("<tr>")
            .find(|r| r.contains(&format!(">{case}</a>")) && r.contains("pass"))
            .unwrap_or_else(|| panic!("no row of {case}"))
            .to_string()
    };
    assert!(
        row("collision/linear-e0.9").contains("changed (engine "),
        "{dom}"
    );
    assert!(row("wall/linear-e0.5").contains(">unchanged<"), "{dom}");
    assert!(dom.contains("Against the baseline"), "{dom}");
    assert!(
        dom.contains("restitution") && dom.contains("curve:normal_force"),
        "{dom}"
    );
    plots_status(&dom, &log);
    let svg =
        std::fs::read_to_string(d.join("run-after/plots/collision-linear-e0-9-force-time.svg"))
            .unwrap();
    assert!(svg.contains("stroke=\"#AAAAAA\"") && svg.contains("engine baseline"));
}
