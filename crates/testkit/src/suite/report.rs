//! [`Report`]: what a suite run found — per test an [`Outcome`] and one printable line, the
//! driver warning, validation errors — and the summary line `N passed, N failed[, N missing]`.
//! The JUnit XML ([`super::junit`]) and HTML ([`super::html`]) reports are written from it.

use super::compare::{Comparison, Thresholds};
use std::path::PathBuf;
use std::time::Duration;

/// Why a test failed: a finding about its image, or an error that kept it from being judged
/// (JUnit's `failure` and `error`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// The render is outside the test's thresholds.
    OverThreshold,
    /// The golden and the render differ in size.
    SizeMismatch,
    /// There is no golden, in CI.
    NoGolden,
    /// The scene could not be loaded or rendered.
    RenderError,
    /// The Vulkan validation layer reported errors during the test.
    ValidationError,
}

impl FailureKind {
    /// Whether the test could not be judged (JUnit `error`) rather than judged and found
    /// wanting (JUnit `failure`).
    pub fn is_error(self) -> bool {
        matches!(self, Self::RenderError | Self::ValidationError)
    }

    /// A short name: `over-threshold`, `size-mismatch`, `no-golden`, `render-error`,
    /// `validation-error` (the JUnit `type`).
    pub fn name(self) -> &'static str {
        match self {
            Self::OverThreshold => "over-threshold",
            Self::SizeMismatch => "size-mismatch",
            Self::NoGolden => "no-golden",
            Self::RenderError => "render-error",
            Self::ValidationError => "validation-error",
        }
    }
}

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
        /// What kind of failure.
        kind: FailureKind,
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
    /// Its scene, as the manifest names it (`builtin:NAME` or a path).
    pub scene: String,
    /// Where its golden is (or would be).
    pub golden: PathBuf,
    /// The render, written beside the other failure images when the test did not pass.
    pub actual: Option<PathBuf>,
    /// The FLIP error map of a failed comparison.
    pub difference: Option<PathBuf>,
    /// What it accepts.
    pub thresholds: Thresholds,
    /// Render time in milliseconds (load on first use, render, read back).
    pub render_ms: f64,
    /// Time to judge it (golden decode, comparison, writing failure images), in milliseconds.
    pub judge_ms: f64,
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
            Outcome::Failed {
                reason, comparison, ..
            } => match comparison {
                Some(c) => format!("FAILED  {}  {}; {reason}", self.name, c.figures()),
                None => format!("FAILED  {}  {reason}", self.name),
            },
        };
        line.push_str(&format!("  ({:.0} ms)", self.render_ms + self.judge_ms));
        let files: Vec<String> = self
            .images_written()
            .map(|p| p.display().to_string())
            .collect();
        if !files.is_empty() {
            line.push_str(&format!("; wrote {}", files.join(", ")));
        }
        line
    }

    /// The failure images written for it: the render, then the FLIP error map.
    pub fn images_written(&self) -> impl Iterator<Item = &PathBuf> {
        self.actual.iter().chain(&self.difference)
    }

    /// The comparison with its golden, when there was one.
    pub fn comparison(&self) -> Option<&Comparison> {
        match &self.outcome {
            Outcome::Passed(c) => Some(c),
            Outcome::Failed { comparison, .. } => comparison.as_ref(),
            _ => None,
        }
    }

    /// Total time in seconds (render and judge).
    pub fn seconds(&self) -> f64 {
        (self.render_ms + self.judge_ms) / 1e3
    }
}

/// A suite run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// The manifest that was run.
    pub manifest: PathBuf,
    /// The device and driver of this run, in words.
    pub driver: String,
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
    /// How many tests rendered at once.
    pub jobs: usize,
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

    /// The command that re-blesses one test of this run's manifest.
    pub fn bless_command(&self, test: &str) -> String {
        format!(
            "ashlight test {} --bless --filter {} --exact",
            shell_word(&self.manifest.display().to_string()),
            shell_word(test)
        )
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

/// `word` quoted for a POSIX shell when it holds anything but letters, digits and `-_./:=@%+,`.
fn shell_word(word: &str) -> String {
    let plain = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./:=@%+,".contains(c));
    if plain {
        word.to_owned()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn result(outcome: Outcome) -> TestResult {
        TestResult {
            name: "t".into(),
            outcome,
            scene: "builtin:cube".into(),
            golden: PathBuf::from("goldens/t.png"),
            actual: None,
            difference: None,
            thresholds: Thresholds::default(),
            render_ms: 0.0,
            judge_ms: 0.0,
        }
    }

    #[test]
    fn the_bless_command_quotes_what_a_shell_would_split() {
        let r = Report {
            manifest: PathBuf::from("my suite/render.toml"),
            ..Report::default()
        };
        assert_eq!(
            r.bless_command("it's"),
            "ashlight test 'my suite/render.toml' --bless --filter 'it'\\''s' --exact"
        );
        let plain = Report {
            manifest: PathBuf::from("tests/render.toml"),
            ..Report::default()
        };
        assert_eq!(
            plain.bless_command("cube-4x"),
            "ashlight test tests/render.toml --bless --filter cube-4x --exact"
        );
    }

    #[test]
    fn the_summary_counts_and_mentions_missing_only_when_there_are_any() {
        let failed = Outcome::Failed {
            kind: FailureKind::RenderError,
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
