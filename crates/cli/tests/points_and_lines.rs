//! glTF points and lines (modes 0–3) as `ashlight render` draws them: one pixel wide, in
//! their material's base colour when they have no normals to light, with strips and loops
//! expanded — a loop closes, a strip does not — and a file of nothing else renders with
//! exit 0 (lavapipe, validation on).

mod support;

use base64::Engine as _;
use std::path::Path;
use support::{ashlight, assert_success, read_png};

/// The unit square's corners, counter-clockwise in z = 0.
const SQUARE: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
];

/// Writes a glTF file of one primitive of `mode` through `positions`, in a red material.
fn write_gltf(path: &Path, positions: &[[f32; 3]], mode: u32) {
    let bytes: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let axis = |i: usize, pick: fn(f32, f32) -> f32| {
        positions.iter().map(|p| p[i]).fold(positions[0][i], pick)
    };
    let min: Vec<f32> = (0..3).map(|i| axis(i, f32::min)).collect();
    let max: Vec<f32> = (0..3).map(|i| axis(i, f32::max)).collect();
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bytes)
    );
    let gltf = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.0, 0.0, 1.0]}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": mode, "material": 0}]}],
        "buffers": [{"byteLength": bytes.len(), "uri": uri}],
        "bufferViews": [{"buffer": 0, "byteLength": bytes.len()}],
        "accessors": [{
            "bufferView": 0, "componentType": 5126, "count": positions.len(),
            "type": "VEC3", "min": min, "max": max
        }]
    });
    std::fs::write(path, gltf.to_string()).unwrap();
}

/// Renders `positions` as a primitive of `mode` at 64×64; returns the colours of the pixels
/// that are not the background (the corner pixel's colour).
fn drawn_pixels(dir: &Path, name: &str, positions: &[[f32; 3]], mode: u32) -> Vec<[u8; 4]> {
    let gltf = dir.join(format!("{name}.gltf"));
    let png = dir.join(format!("{name}.png"));
    write_gltf(&gltf, positions, mode);
    let out = ashlight()
        .arg("render")
        .arg(&gltf)
        .args(["--size", "64x64", "-o"])
        .arg(&png)
        .output()
        .unwrap();
    assert_success(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("nothing to draw"), "{stderr}");
    let (w, h, rgba) = read_png(&png);
    assert_eq!((w, h), (64, 64));
    let pixels: Vec<[u8; 4]> = rgba
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect();
    let background = pixels[0];
    pixels.into_iter().filter(|p| *p != background).collect()
}

/// Every drawn pixel is the same red (the base colour through the tone map): unlit, no
/// shading across it.
fn assert_unlit_red(pixels: &[[u8; 4]], what: &str) {
    let first = pixels[0];
    let [r, g, b, _] = first.map(u32::from);
    assert!(
        r > 200 && r > 4 * g && r > 4 * b,
        "{what}: {first:?} is not red"
    );
    assert!(pixels.iter().all(|p| *p == first), "{what}: colours vary");
}

#[test]
fn each_point_is_one_pixel_of_its_base_colour() {
    let dir = tempfile::tempdir().unwrap();
    // Sixteen points well apart inside the square, whose corners frame the view.
    let mut points: Vec<[f32; 3]> = vec![SQUARE[0], SQUARE[2]];
    for x in 1..5 {
        for y in 1..5 {
            points.push([x as f32 / 5.0, y as f32 / 5.0, 0.0]);
        }
    }
    let drawn = drawn_pixels(dir.path(), "points", &points, 0);
    assert_eq!(drawn.len(), points.len(), "one pixel a point");
    assert_unlit_red(&drawn, "points");
}

#[test]
fn lines_strips_and_loops_draw_their_segments() {
    let dir = tempfile::tempdir().unwrap();
    let lines = drawn_pixels(dir.path(), "lines", &SQUARE, 1);
    let strip = drawn_pixels(dir.path(), "strip", &SQUARE, 3);
    let closed = drawn_pixels(dir.path(), "loop", &SQUARE, 2);
    for (pixels, what) in [(&lines, "lines"), (&strip, "strip"), (&closed, "loop")] {
        assert_unlit_red(pixels, what);
        // One pixel wide: the outline of a square that fills much of a 64×64 image covers
        // a small part of it.
        assert!(
            pixels.len() > 40 && pixels.len() < 64 * 64 / 8,
            "{what}: {} pixels",
            pixels.len()
        );
    }
    // Lines: two of the four sides; the strip three; the loop all four.
    assert!(
        lines.len() < strip.len(),
        "{} vs {}",
        lines.len(),
        strip.len()
    );
    assert!(
        strip.len() < closed.len(),
        "{} vs {}",
        strip.len(),
        closed.len()
    );
}
