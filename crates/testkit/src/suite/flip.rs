//! The FLIP perceptual difference (NVIDIA's ꟻLIP through `nv-flip`): one implementation for
//! `ashlight compare` and the render-test suite.

/// FLIP statistics of a comparison and its error map.
#[derive(Clone, PartialEq)]
pub struct FlipResult {
    /// Mean error over all pixels (0 = identical, 1 = maximally different).
    pub mean: f32,
    /// The error at the requested percentile.
    pub percentile: f32,
    /// The error map as RGB8 magma colours, row-major, top row first.
    pub heat: Vec<u8>,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

impl std::fmt::Debug for FlipResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FlipResult")
            .field("mean", &self.mean)
            .field("percentile", &self.percentile)
            .field("heat", &format_args!("[{} bytes]", self.heat.len()))
            .field("width", &self.width)
            .field("height", &self.height)
            .finish()
    }
}

/// Compares two RGB8 images of `width`×`height` (row-major, 3 bytes a pixel) at the default
/// viewing conditions (67 pixels per degree); `percentile` is 0–100.
///
/// # Panics
/// When a buffer is not `width * height * 3` bytes long.
pub fn flip(width: u32, height: u32, reference: &[u8], test: &[u8], percentile: f32) -> FlipResult {
    let expected = width as usize * height as usize * 3;
    assert!(
        reference.len() == expected && test.len() == expected,
        "flip: RGB8 buffers of {width}x{height} must be {expected} bytes"
    );
    if reference == test {
        return identical(width, height);
    }
    full(width, height, reference, test, percentile)
}

/// The result for identical images without computing it: FLIP's error of a pixel against
/// itself is zero, so every statistic is zero and the map is the colour of zero. (Most tests
/// of a suite on the driver that made its goldens are byte-identical; FLIP is the most
/// expensive part of judging them.)
fn identical(width: u32, height: u32) -> FlipResult {
    let zero = nv_flip::FlipImageFloat::new(1, 1)
        .apply_color_lut(&nv_flip::magma_lut())
        .to_vec();
    FlipResult {
        mean: 0.0,
        percentile: 0.0,
        heat: zero.repeat(width as usize * height as usize),
        width,
        height,
    }
}

fn full(width: u32, height: u32, reference: &[u8], test: &[u8], percentile: f32) -> FlipResult {
    let r = nv_flip::FlipImageRgb8::with_data(width, height, reference);
    let t = nv_flip::FlipImageRgb8::with_data(width, height, test);
    let error = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&error);
    let heat = error.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    FlipResult {
        mean: pool.mean(),
        percentile: pool.get_percentile(percentile.clamp(0.0, 100.0) / 100.0, false),
        heat,
        width,
        height,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_zero_error_and_different_ones_do_not() {
        let a: Vec<u8> = (0..16 * 16 * 3).map(|i| (i % 251) as u8).collect();
        let same = flip(16, 16, &a, &a, 99.0);
        assert_eq!((same.mean, same.percentile), (0.0, 0.0));
        assert_eq!(same.heat.len(), a.len());
        assert_eq!(
            same,
            full(16, 16, &a, &a, 99.0),
            "the shortcut for identical images gives what FLIP computes"
        );
        let b: Vec<u8> = a.iter().map(|v| v.wrapping_add(60)).collect();
        let diff = flip(16, 16, &a, &b, 99.0);
        assert!(diff.mean > 0.05 && diff.percentile >= diff.mean, "{diff:?}");
    }
}
