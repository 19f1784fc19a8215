//! JUnit XML of a suite run (`ashlight test --junit FILE`), the report CI servers read:
//! one `testsuite` for the manifest, one `testcase` per test with its time and FLIP figures
//! in `system-out`; a test over its thresholds (or of the wrong size, or without a golden in
//! CI) is a `failure` whose message names the thresholds, one that could not be rendered or
//! raised validation errors an `error`, a missing golden outside CI `skipped`. The layout is
//! the one `docs/render-tests.md` describes and `crates/cli/tests/junit.xsd` checks.

use super::report::{Outcome, Report, TestResult};
use super::SuiteError;
use quick_junit::{NonSuccessKind, Property, TestCase, TestCaseStatus, TestSuite};
use std::path::Path;
use std::time::Duration;

/// The name of the synthetic test case that carries validation errors no test was blamed
/// for (raised while creating the renderer, say).
pub const VALIDATION_CASE: &str = "vulkan-validation";

fn seconds(s: f64) -> Duration {
    Duration::from_secs_f64(s.max(0.0))
}

/// What `system-out` says of a test: its scene, golden, figures and failure images.
fn system_out(result: &TestResult) -> String {
    let mut lines = vec![
        format!("scene: {}", result.scene),
        format!("golden: {}", result.golden.display()),
    ];
    if let Some(c) = result.comparison() {
        lines.push(c.figures());
    }
    lines.extend(
        result
            .images_written()
            .map(|p| format!("wrote: {}", p.display())),
    );
    lines.push(format!(
        "render {:.1} ms, judge {:.1} ms",
        result.render_ms, result.judge_ms
    ));
    lines.join("\n")
}

fn test_case(report: &Report, result: &TestResult, classname: &str) -> TestCase {
    let status = match &result.outcome {
        Outcome::Passed(_) | Outcome::Blessed { .. } => TestCaseStatus::success(),
        Outcome::Missing => {
            let mut s = TestCaseStatus::skipped();
            s.set_message("no golden (run with --bless to create it)");
            s
        }
        Outcome::Failed {
            kind,
            reason,
            comparison,
        } => {
            let which = if kind.is_error() {
                NonSuccessKind::Error
            } else {
                NonSuccessKind::Failure
            };
            let message = match comparison {
                Some(c) => format!("{}; {reason}", c.figures()),
                None => reason.clone(),
            };
            let mut description = reason.clone();
            if result.actual.is_some() {
                description.push_str(&format!(
                    "\nto accept this render as the golden: {}",
                    report.bless_command(&result.name)
                ));
            }
            let mut s = TestCaseStatus::non_success(which);
            s.set_message(message)
                .set_type(kind.name())
                .set_description(description);
            s
        }
    };
    let mut case = TestCase::new(result.name.as_str(), status);
    case.set_classname(classname)
        .set_time(seconds(result.seconds()))
        .set_system_out(system_out(result));
    case
}

/// The JUnit XML of `report`.
pub fn junit_xml(report: &Report) -> Result<String, SuiteError> {
    let classname = report.manifest.file_stem().map_or_else(
        || "ashlight".to_owned(),
        |s| s.to_string_lossy().into_owned(),
    );
    let mut suite = TestSuite::new(report.manifest.display().to_string());
    suite
        .set_time(report.elapsed)
        .add_property(Property::new("driver", report.driver.as_str()))
        .add_property(Property::new("jobs", report.jobs.to_string()));
    if let Some(w) = &report.driver_warning {
        suite.add_property(Property::new("driver-warning", w.as_str()));
    }
    for result in &report.results {
        suite.add_test_case(test_case(report, result, &classname));
    }
    let blamed = report.results.iter().any(|r| {
        matches!(&r.outcome, Outcome::Failed { kind, .. }
            if *kind == super::FailureKind::ValidationError)
    });
    if report.validation_errors > 0 && !blamed {
        let mut status = TestCaseStatus::non_success(NonSuccessKind::Error);
        status
            .set_message(format!(
                "the Vulkan validation layer reported {} error(s)",
                report.validation_errors
            ))
            .set_type("validation-error")
            .set_description(report.validation_messages.join("\n"));
        let mut case = TestCase::new(VALIDATION_CASE, status);
        case.set_classname(classname.as_str());
        suite.add_test_case(case);
    }
    let mut errors = report.closing_lines();
    errors.pop(); // the summary line, which the counts already say
    if !errors.is_empty() {
        suite.set_system_err(errors.join("\n"));
    }
    let mut junit = quick_junit::Report::new("ashlight test");
    junit.set_time(report.elapsed).add_test_suite(suite);
    junit.to_string().map_err(|e| SuiteError::Report {
        what: "JUnit XML",
        detail: e.to_string(),
    })
}

/// Writes the JUnit XML of `report` to `path` (replacing it whole, or not at all).
pub fn write_junit(report: &Report, path: &Path) -> Result<(), SuiteError> {
    let xml = junit_xml(report)?;
    super::judge::write_file(path, xml.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::suite::report::tests::result;
    use crate::suite::FailureKind;

    #[test]
    fn each_outcome_maps_to_its_junit_element_and_unblamed_validation_errors_get_a_case() {
        let failed = |kind| Outcome::Failed {
            kind,
            reason: "why".into(),
            comparison: None,
        };
        let report = Report {
            manifest: "s/render.toml".into(),
            driver: "llvmpipe".into(),
            jobs: 1,
            results: vec![
                result(Outcome::Blessed { changed: true }),
                result(Outcome::Missing),
                result(failed(FailureKind::NoGolden)),
                result(failed(FailureKind::RenderError)),
            ],
            validation_errors: 2,
            validation_messages: vec!["VUID-x".into()],
            ..Report::default()
        };
        let xml = junit_xml(&report).unwrap();
        assert!(
            xml.contains(
                r#"<testsuite name="s/render.toml" tests="5" skipped="1" errors="2" failures="1""#
            ),
            "{xml}"
        );
        assert!(xml.contains(r#"<skipped message="no golden"#), "{xml}");
        assert!(
            xml.contains(r#"<failure message="why" type="no-golden""#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<error message="why" type="render-error""#),
            "{xml}"
        );
        assert!(
            xml.contains(VALIDATION_CASE) && xml.contains("VUID-x"),
            "{xml}"
        );
        assert!(xml.contains(r#"classname="render""#), "{xml}");
    }
}
