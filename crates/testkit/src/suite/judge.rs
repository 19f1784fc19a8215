//! [`judge`]: one rendered image against its golden — bless it, report it missing, or
//! compare it by FLIP and the test's thresholds — writing the render and the FLIP error map
//! of a failure beside the other failure images.

use super::compare::compare;
use super::config::RunConfig;
use super::image::{encode_rgb_png, Rgba8Image};
use super::manifest::{Manifest, TestCase};
use super::report::{FailureKind, Outcome};
use super::SuiteError;
use std::path::{Path, PathBuf};

/// A judged image: how the test ended and the failure images written.
pub struct Judged {
    /// How the test ended.
    pub outcome: Outcome,
    /// The render, written when the test did not pass.
    pub actual: Option<PathBuf>,
    /// The FLIP error map of a failed comparison.
    pub difference: Option<PathBuf>,
}

pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), SuiteError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(SuiteError::io(dir))?;
    }
    ashlight::write_atomically(path, |f| std::io::Write::write_all(f, bytes))?;
    Ok(())
}

/// Judges a rendered image of `test` (`png` is its encoding) against its golden, or blesses
/// it, writing the actual and FLIP images of a failure under `config.out_dir`.
pub fn judge(
    manifest: &Manifest,
    test: &TestCase,
    actual: &Rgba8Image,
    png: &[u8],
    config: &RunConfig,
) -> Result<Judged, SuiteError> {
    let golden_path = manifest.golden_path(test);
    if config.bless {
        let changed = std::fs::read(&golden_path).map_or(true, |old| old != png);
        if changed {
            write_file(&golden_path, png)?;
        }
        return Ok(Judged {
            outcome: Outcome::Blessed { changed },
            actual: None,
            difference: None,
        });
    }
    let actual_path = config.out_dir.join(format!("{}.actual.png", test.name));
    let failed = |kind, reason, comparison, difference| {
        write_file(&actual_path, png)?;
        Ok(Judged {
            outcome: Outcome::Failed {
                kind,
                reason,
                comparison,
            },
            actual: Some(actual_path.clone()),
            difference,
        })
    };
    if !golden_path.exists() {
        if !config.ci {
            write_file(&actual_path, png)?;
            return Ok(Judged {
                outcome: Outcome::Missing,
                actual: Some(actual_path),
                difference: None,
            });
        }
        let reason = format!(
            "no golden {} (CI=true: goldens are never created in CI)",
            golden_path.display()
        );
        return failed(FailureKind::NoGolden, reason, None, None);
    }
    let golden = Rgba8Image::read_png(&golden_path)?;
    let Some(comparison) = compare(&golden, actual, test.thresholds) else {
        let reason = format!(
            "the golden is {}x{}, the render {}x{}",
            golden.width, golden.height, actual.width, actual.height
        );
        return failed(FailureKind::SizeMismatch, reason, None, None);
    };
    if comparison.passed() {
        return Ok(Judged {
            outcome: Outcome::Passed(comparison),
            actual: None,
            difference: None,
        });
    }
    let flip_path = config.out_dir.join(format!("{}.flip.png", test.name));
    let heat = encode_rgb_png(
        comparison.flip.width,
        comparison.flip.height,
        &comparison.flip.heat,
    )?;
    write_file(&flip_path, &heat)?;
    let reason = format!("over {}", comparison.violations().join(", "));
    failed(
        FailureKind::OverThreshold,
        reason,
        Some(comparison),
        Some(flip_path),
    )
}
