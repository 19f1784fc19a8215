//! Feeds arbitrary bytes to the in-memory glTF importer, and plays every animation of what
//! it accepts at a few times (posing, morphing and skinning on the CPU). Any panic, abort,
//! hang or out-of-memory is a bug: bad input must come back as a `SceneError`.

#![no_main]

use ashlight_scene::{LoadOptions, Scene};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // Tighter limits than the defaults keep each run small; no base directory, so external
    // URIs are rejected instead of touching the file system.
    let options = LoadOptions {
        max_image_dimension: 4096,
        max_image_bytes: 64 << 20,
        max_accessor_elements: 1 << 20,
        parallel_images: false,
        ..LoadOptions::default()
    };
    let Ok(scene) = Scene::from_slice(data, None, &options) else {
        return;
    };
    for animation in 0..scene.animations.len().min(4) {
        let end = scene.animations[animation].duration();
        for time in [-1.0, 0.0, end * 0.37, end, end + 1.0] {
            let _ = scene.posed(Some(animation), time);
        }
    }
    let _ = scene.posed(None, 0.0);
});
