//! [`Report`]: what a suite run found — per test an [`Outcome`] and one printable line, the
//! driver warning, validation errors — and the summary line `N passed, N failed[, N missing]`.

use super::compare::Comparison;
use std::path::PathBuf;
use std::time::Duration;

/// How one test ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Within its thresholds.
    Passed(Comparison),
    /// Its golden was (re)written — `changed` is false when the bytes were already equal.
    Blessed {
        /// Whether the golden file changed.
        changed: bool,
    },
    /// No golden, outside CI (`--bless` creates it).
    Missing,
    /// Over its thresholds, a render error, a validation error, or a missing golden in CI.
    Failed {
        /// Why, in one line.
        reason: String,
        /// The comparison, when there was one.
        comparison: Option<Comparison>,
    },
}

/// One test's result.
#[derive(Clone, Debug, PartialEq)]
pub struct TestResult {
    /// The test's name.
    pub name: String,
    /// How it ended.
    pub outcome: Outcome,
    /// Files written for it (the actual and the FLIP difference image of a failure).
    pub artifacts: Vec<PathBuf>,
    /// Render time in milliseconds.
    pub render_ms: f64,
}

impl TestResult {
    /// Whether the test passed (or was blessed).
    pub fn passed(&self) -> bool {
        matches!(self.outcome, Outcome::Passed(_) | Outcome::Blessed { .. })
    }

    /// One line: status, name, figures, and where failure images went.
    pub fn line(&self) -> String {
        let mut line = match &self.outcome {
            Outcome::Passed(c) => format!("ok      {}  {}", self.name, c.figures()),
            Outcome::Blessed { changed: true } => format!("blessed {}  golden written", self.name),
            Outcome::Blessed { changed: false } => {
                format!("blessed {}  golden unchanged", self.name)
            }
            Outcome::Missing => format!(
                "missing {}  no golden (run with --bless to create it)",
                self.name
            ),
            Outcome::Failed { reason, comparison } => match comparison {
                Some(c) => format!("FAILED  {}  {}; {reason}", self.name, c.figures()),
                None => format!("FAILED  {}  {reason}", self.name),
            },
        };
        if !self.artifacts.is_empty() {
            let files: Vec<String> = self
                .artifacts
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            line.push_str(&format!("; wrote {}", files.join(", ")));
        }
        line
    }
}

/// A suite run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Per test, in manifest order.
    pub results: Vec<TestResult>,
    /// Set when the goldens were made with another driver (or the record is missing).
    pub driver_warning: Option<String>,
    /// Validation errors over the whole run.
    pub validation_errors: u32,
    /// The first validation messages.
    pub validation_messages: Vec<String>,
    /// Wall time of the run.
    pub elapsed: Duration,
}

impl Report {
    /// Tests that passed or were blessed.
    pub fn passed(&self) -> usize {
        self.results.iter().filter(|r| r.passed()).count()
    }

    /// Tests that failed.
    pub fn failed(&self) -> usize {
        self.results
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Failed { .. }))
            .count()
    }

    /// Tests without a golden (outside CI).
    pub fn missing(&self) -> usize {
        self.results
            .iter()
            .filter(|r| r.outcome == Outcome::Missing)
            .count()
    }

    /// Whether every test passed and validation reported no error.
    pub fn success(&self) -> bool {
        self.failed() == 0 && self.missing() == 0 && self.validation_errors == 0
    }

    /// `N passed, N failed`, followed by `, N missing` when there are any.
    pub fn summary_line(&self) -> String {
        let mut s = format!("{} passed, {} failed", self.passed(), self.failed());
        if self.missing() > 0 {
            s.push_str(&format!(", {} missing", self.missing()));
        }
        s
    }

    /// The lines after the per-test ones: the driver warning, validation errors, then the
    /// summary.
    pub fn closing_lines(&self) -> Vec<String> {
        let mut lines = Vec::new();
        if let Some(w) = &self.driver_warning {
            lines.push(format!("warning: {w}"));
        }
        if self.validation_errors > 0 {
            lines.push(format!(
                "error: the Vulkan validation layer reported {} error(s): {}",
                self.validation_errors,
                self.validation_messages.join(" | ")
            ));
        }
        lines.push(self.summary_line());
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(outcome: Outcome) -> TestResult {
        TestResult {
            name: "t".into(),
            outcome,
            artifacts: vec![],
            render_ms: 0.0,
        }
    }

    #[test]
    fn the_summary_counts_and_mentions_missing_only_when_there_are_any() {
        let failed = Outcome::Failed {
            reason: "x".into(),
            comparison: None,
        };
        let mut r = Report {
            results: vec![result(Outcome::Blessed { changed: true }), result(failed)],
            ..Report::default()
        };
        assert_eq!(r.summary_line(), "1 passed, 1 failed");
        assert!(!r.success());
        r.results.push(result(Outcome::Missing));
        assert_eq!(r.summary_line(), "1 passed, 1 failed, 1 missing");
        assert!(r.results[1].line().starts_with("FAILED  t  x"));
        let ok = Report {
            results: vec![result(Outcome::Blessed { changed: false })],
            ..Report::default()
        };
        assert!(ok.success());
        assert_eq!(ok.closing_lines(), vec!["1 passed, 0 failed".to_owned()]);
    }
}
