//! Feeds arbitrary bytes to the image decoder textures and goldens go through (PNG straight
//! to RGBA8, JPEG by the `image` crate). Any panic, abort, hang or out-of-memory is a bug: bad
//! input must come back as an error string.

#![no_main]

use ashlight_scene::image_decode::{decode_rgba8, DecodeLimits};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let limits = DecodeLimits {
        max_dimension: 4096,
        max_bytes: 64 << 20,
    };
    if let Ok(image) = decode_rgba8(data, limits) {
        assert_eq!(
            image.pixels.len(),
            image.width as usize * image.height as usize * 4
        );
    }
});
