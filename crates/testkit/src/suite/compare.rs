//! Comparing a render with its golden: [`Thresholds`] (FLIP mean and percentile, and an
//! optional exact per-pixel check) and the measured [`Comparison`].

use super::flip::{flip, FlipResult};
use super::image::Rgba8Image;

/// What a test accepts. FLIP limits always apply; the exact check applies when
/// `max_abs_diff` or `max_failing_fraction` is set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Largest accepted mean FLIP error.
    pub flip_mean: f32,
    /// Largest accepted FLIP error at [`Thresholds::percentile`].
    pub flip_percentile: f32,
    /// The percentile (0–100) `flip_percentile` is checked at.
    pub percentile: f32,
    /// Largest accepted difference of any channel of any pixel (0–255).
    pub max_abs_diff: Option<u8>,
    /// Largest accepted fraction of pixels with a channel differing by more than
    /// [`Thresholds::pixel_tolerance`].
    pub max_failing_fraction: Option<f32>,
    /// The per-channel difference (0–255) a pixel may have before it counts as failing.
    pub pixel_tolerance: u8,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            flip_mean: 0.01,
            flip_percentile: 0.1,
            percentile: 99.0,
            max_abs_diff: None,
            max_failing_fraction: None,
            pixel_tolerance: 0,
        }
    }
}

/// What a comparison measured and whether it is within the thresholds.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// FLIP statistics and the error map.
    pub flip: FlipResult,
    /// The largest difference of any channel (alpha included) of any pixel.
    pub max_abs_diff: u8,
    /// The fraction of pixels with a channel differing by more than the tolerance.
    pub failing_fraction: f32,
    /// The thresholds compared against.
    pub thresholds: Thresholds,
}

impl Comparison {
    /// Whether every measure is within its threshold.
    pub fn passed(&self) -> bool {
        self.violations().is_empty()
    }

    /// The manifest keys of the thresholds that were exceeded (`flip_mean`,
    /// `flip_percentile`, `max_abs_diff`, `max_failing_fraction`).
    pub fn violations(&self) -> Vec<&'static str> {
        let t = &self.thresholds;
        let mut out = Vec::new();
        if self.flip.mean > t.flip_mean {
            out.push("flip_mean");
        }
        if self.flip.percentile > t.flip_percentile {
            out.push("flip_percentile");
        }
        if t.max_abs_diff.is_some_and(|max| self.max_abs_diff > max) {
            out.push("max_abs_diff");
        }
        if t.max_failing_fraction
            .is_some_and(|max| self.failing_fraction > max)
        {
            out.push("max_failing_fraction");
        }
        out
    }

    /// `FLIP mean M (≤ T), p99 P (≤ T)` and the exact figures where checked.
    pub fn figures(&self) -> String {
        let t = &self.thresholds;
        let mut s = format!(
            "FLIP mean {:.6} (max {}), p{} {:.6} (max {})",
            self.flip.mean, t.flip_mean, t.percentile, self.flip.percentile, t.flip_percentile
        );
        if let Some(max) = t.max_abs_diff {
            s.push_str(&format!(", max abs diff {} (max {max})", self.max_abs_diff));
        }
        if let Some(max) = t.max_failing_fraction {
            s.push_str(&format!(
                ", off by > {}: {:.5} (max {max})",
                t.pixel_tolerance, self.failing_fraction
            ));
        }
        s
    }
}

/// Compares `actual` with `golden`; `None` when their sizes differ.
pub fn compare(
    golden: &Rgba8Image,
    actual: &Rgba8Image,
    thresholds: Thresholds,
) -> Option<Comparison> {
    if (golden.width, golden.height) != (actual.width, actual.height) {
        return None;
    }
    let flip = flip(
        golden.width,
        golden.height,
        &golden.rgb(),
        &actual.rgb(),
        thresholds.percentile,
    );
    let mut max_abs_diff = 0u8;
    let mut failing = 0usize;
    for (g, a) in golden
        .pixels
        .chunks_exact(4)
        .zip(actual.pixels.chunks_exact(4))
    {
        let d = g
            .iter()
            .zip(a)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max_abs_diff = max_abs_diff.max(d);
        if d > thresholds.pixel_tolerance {
            failing += 1;
        }
    }
    let pixels = (golden.width as usize * golden.height as usize).max(1);
    Some(Comparison {
        flip,
        max_abs_diff,
        failing_fraction: failing as f32 / pixels as f32,
        thresholds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(value: u8) -> Rgba8Image {
        Rgba8Image {
            width: 8,
            height: 8,
            pixels: (0..64).flat_map(|_| [value, value, value, 255]).collect(),
        }
    }

    #[test]
    fn identical_images_pass_and_exact_checks_catch_small_changes() {
        let exact = Thresholds {
            max_abs_diff: Some(2),
            max_failing_fraction: Some(0.0),
            pixel_tolerance: 1,
            ..Thresholds::default()
        };
        let same = compare(&image(100), &image(100), exact).unwrap();
        assert!(same.passed(), "{}", same.figures());
        assert_eq!((same.max_abs_diff, same.failing_fraction), (0, 0.0));

        let mut one_off = image(100);
        one_off.pixels[0] = 104;
        let c = compare(&image(100), &one_off, exact).unwrap();
        assert_eq!(c.max_abs_diff, 4);
        assert_eq!(c.failing_fraction, 1.0 / 64.0);
        assert_eq!(c.violations(), ["max_abs_diff", "max_failing_fraction"]);

        let brighter = compare(&image(100), &image(160), Thresholds::default()).unwrap();
        assert!(!brighter.passed());
        let small = Rgba8Image {
            width: 4,
            ..image(100)
        };
        assert!(compare(&image(100), &small, exact).is_none());
    }
}
