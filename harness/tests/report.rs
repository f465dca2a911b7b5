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

/// Headless Chromium renders the page: every image loads at the plot size, and the page logs no
/// console error.
#[test]
fn report_renders_in_headless_chromium() {
    let Some(chromium) = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|b| harness::backend::on_path(b))
    else {
        let line = "chromium is not installed; install it with: apt-get install -y chromium";
        assert!(!in_ci(), "{line}");
        eprintln!("NOT INSTALLED: {line}: skipping the browser test");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let index = engine_report(dir.path());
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
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    let status = dom
        .split("data-plots=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap_or_else(|| panic!("the page did not report its plots; stderr:\n{log}"));
    assert!(status.starts_with("ok "), "{status}");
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
