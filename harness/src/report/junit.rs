//! A verify run as JUnit XML (`dembench verify --junit FILE`), for CI systems that read it.
//!
//! One test suite, `dembench verify`; one test case per case × code, named after the case, with
//! the code as its class name. The engine's case passes when its checks against the closed form
//! pass; an external code's when its run finished and every check against the closed form and
//! against the engine passed. A failure's message names each failing quantity with its reference,
//! measured value, error and tolerance; a run that stopped is an error with its message and log;
//! a code that cannot represent the case is skipped with the reason, and so is one that is not
//! installed, except in CI (`CI=true`), where that is a failure, as in `verify` itself.
//! Serialised by the `quick-junit` crate (nextest's).

use crate::outcome::{CaseStatus, CaseVerdict, Check, CodeResult, CodeStatus, VerifyReport};
use quick_junit::{NonSuccessKind, Report, TestCase, TestCaseStatus, TestSuite};

/// The failing checks, one line each: who, quantity, reference, measured, error, tolerance.
fn failing(who: &str, checks: &[Check]) -> Vec<String> {
    checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| {
            format!(
                "{who}{}: reference {:e}, measured {:e}, error {:.3e}, tolerance {:e}",
                c.quantity, c.reference, c.measured, c.error, c.tolerance
            )
        })
        .collect()
}

fn non_success(kind: NonSuccessKind, message: &str, lines: &[String]) -> TestCaseStatus {
    let mut status = TestCaseStatus::non_success(kind);
    status.set_message(message);
    if !lines.is_empty() {
        status.set_description(lines.join("\n"));
    }
    status
}

fn skipped(message: &str) -> TestCaseStatus {
    let mut status = TestCaseStatus::skipped();
    status.set_message(message);
    status
}

/// The engine's test case of a case.
fn engine_case(v: &CaseVerdict) -> TestCase {
    let lines = failing("", &v.checks);
    let status = match v.status {
        CaseStatus::Error => non_success(
            NonSuccessKind::Error,
            v.message
                .as_deref()
                .unwrap_or("the case could not be run or measured"),
            &lines,
        ),
        _ if !lines.is_empty() => non_success(
            NonSuccessKind::Failure,
            &format!("{} check(s) failed: {}", lines.len(), lines.join("; ")),
            &lines,
        ),
        _ => match &v.message {
            // A failed engine run without failing checks (unstable, say).
            Some(m) if v.status == CaseStatus::Fail => {
                non_success(NonSuccessKind::Failure, m, &lines)
            }
            _ => TestCaseStatus::success(),
        },
    };
    let mut case = TestCase::new(v.name.as_str(), status);
    case.set_classname("engine");
    case.set_assertions(v.checks.len());
    case
}

/// An external code's test case of a case.
fn code_case(v: &CaseVerdict, r: &CodeResult, ci: bool) -> TestCase {
    let message = r.message.as_deref().unwrap_or("");
    let status = match r.status {
        CodeStatus::Finished => {
            let mut lines = failing("", &r.checks);
            lines.extend(failing("vs engine: ", &r.cross));
            if lines.is_empty() {
                TestCaseStatus::success()
            } else {
                non_success(
                    NonSuccessKind::Failure,
                    &format!("{} check(s) failed: {}", lines.len(), lines.join("; ")),
                    &lines,
                )
            }
        }
        CodeStatus::Failed => {
            let log = r
                .log
                .as_ref()
                .map(|l| format!(" (log: {})", l.display()))
                .unwrap_or_default();
            non_success(NonSuccessKind::Error, &format!("{message}{log}"), &[])
        }
        CodeStatus::Unsupported => skipped(&format!("unsupported: {message}")),
        CodeStatus::NotInstalled if ci => non_success(
            NonSuccessKind::Failure,
            &format!("not installed: {message}"),
            &[],
        ),
        CodeStatus::NotInstalled => skipped(&format!("not installed: {message}")),
    };
    let mut case = TestCase::new(v.name.as_str(), status);
    case.set_classname(r.code.as_str());
    case.set_assertions(r.checks.len() + r.cross.len());
    case
}

/// The report as a JUnit document.
pub fn report(v: &VerifyReport, ci: bool) -> Report {
    let mut suite = TestSuite::new("dembench verify");
    for case in &v.cases {
        suite.add_test_case(engine_case(case));
        for r in &case.codes {
            suite.add_test_case(code_case(case, r, ci));
        }
    }
    let mut report = Report::new("dembench");
    report.add_test_suite(suite);
    report
}

/// The JUnit XML text of a verify report.
pub fn xml(v: &VerifyReport, ci: bool) -> Result<String, String> {
    report(v, ci).to_string().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outcome::CodeResult;

    fn check(quantity: &str, pass: bool) -> Check {
        Check {
            quantity: quantity.into(),
            reference: 0.5,
            measured: if pass { 0.5 } else { 0.6 },
            error: if pass { 0.0 } else { 0.2 },
            tolerance: 1e-3,
            pass,
            source: "closed form".into(),
        }
    }

    fn result(code: &str, status: CodeStatus, cross: Vec<Check>) -> CodeResult {
        CodeResult {
            code: code.into(),
            status,
            failure: None,
            message: Some("why".into()),
            log: None,
            checks: vec![check("restitution", true)],
            cross,
            summary: None,
        }
    }

    /// Every case × code becomes a test case; the failure names the quantity with its numbers;
    /// what does not map is skipped, a missing code fails only in CI; and the XML reads back.
    #[test]
    fn a_verify_run_becomes_one_test_case_per_case_and_code() {
        let case = CaseVerdict {
            name: "collision/x".into(),
            path: "cases/collision/x.toml".into(),
            kind: None,
            status: CaseStatus::Fail,
            failure: None,
            message: None,
            checks: vec![check("restitution", true)],
            out_dir: "out".into(),
            summary: None,
            codes: vec![
                result(
                    "liggghts",
                    CodeStatus::Finished,
                    vec![check("max_overlap", false)],
                ),
                result("lammps", CodeStatus::Unsupported, vec![]),
                result("yade", CodeStatus::NotInstalled, vec![]),
            ],
        };
        let v = VerifyReport::new(vec![case], Vec::new(), Default::default());
        let text = xml(&v, false).unwrap();
        assert!(text.contains(r#"tests="4""#), "{text}");
        assert!(text.contains(r#"failures="1""#), "{text}");
        assert!(
            text.contains("vs engine: max_overlap: reference 5e-1, measured 6e-1"),
            "{text}"
        );
        assert!(text.contains("unsupported: why"), "{text}");
        let back = Report::deserialize_from_str(&text).unwrap();
        assert_eq!(back.test_suites[0].test_cases.len(), 4);
        let in_ci = xml(&v, true).unwrap();
        assert!(in_ci.contains(r#"failures="2""#), "{in_ci}");
    }
}
