//! `verify --junit` against the JUnit schema (issue 18): a run with a passing, a failing, an
//! erroring and a skipped test case validates with xmllint against `tests/data/junit.xsd` (the
//! format Jenkins and GitLab read); a file that breaks the format does not.
//!
//! xmllint (Debian's `libxml2-utils`) not installed fails the test in CI (`CI=true`) and is
//! reported loudly, with its install command, elsewhere.

mod common;

use common::{finish, root, spawn};
use harness::outcome::in_ci;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// xmllint's verdict on `file` against the schema: (valid, its output).
fn validate(file: &Path) -> (bool, String) {
    let schema = root().join("harness/tests/data/junit.xsd");
    let out = Command::new("xmllint")
        .args(["--noout", "--schema"])
        .arg(schema)
        .arg(file)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_junit_file_validates_against_the_schema() {
    if !harness::backend::on_path("xmllint") {
        let line = "xmllint is not installed; install it with: apt-get install -y libxml2-utils";
        assert!(!in_ci(), "{line}");
        eprintln!("NOT INSTALLED: {line}: skipping the schema check");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = d.join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    let text = std::fs::read_to_string(root().join("cases/collision/linear-e0.9.toml")).unwrap();
    std::fs::write(cases.join("pass.toml"), &text).unwrap();
    // A tolerance no integrator meets: the restitution check fails.
    let failing = text.replace("collision/linear-e0.9", "collision/too-strict")
        + "\n[verify]\nrestitution = 1e-15\n";
    std::fs::write(cases.join("fail.toml"), failing).unwrap();
    // A case that cannot be built: an error.
    std::fs::write(
        cases.join("error.toml"),
        text.replace("collision/linear-e0.9", "collision/no-dt")
            .replace("dt = 1.0e-7", "dt = -1.0"),
    )
    .unwrap();
    let junit = d.join("junit.xml");
    let (code, stdout, stderr) = finish(
        spawn(
            &[
                "verify",
                "--codes",
                "engine,yade",
                "--cases",
                cases.to_str().unwrap(),
                "--out",
                d.join("run").to_str().unwrap(),
                "--junit",
                junit.to_str().unwrap(),
            ],
            None,
        ),
        Duration::from_secs(600),
    );
    assert_eq!(code, Some(1), "{stdout}{stderr}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    for element in ["<failure", "<error", "<skipped", "<testcase"] {
        assert!(xml.contains(element), "no {element} in\n{xml}");
    }
    let (valid, log) = validate(&junit);
    assert!(valid, "{log}\n{xml}");
    // The validator can say no: a test case without its name, and a count that is no number.
    for (from, to) in [
        ("<testcase name=\"collision/too-strict\"", "<testcase"),
        ("tests=\"", "tests=\"many"),
    ] {
        assert!(xml.contains(from), "{from}");
        let broken = d.join("broken.xml");
        std::fs::write(&broken, xml.replacen(from, to, 1)).unwrap();
        let (valid, log) = validate(&broken);
        assert!(!valid, "{from} → {to} passed the schema: {log}");
    }
}
