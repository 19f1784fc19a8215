//! The real textured models render with all their textures (lavapipe, validation on):
//! FlightHelmet (base colour, normal, occlusion-roughness-metal maps) and Fox (base colour).

use ashlight::{load_scene, Readback, RenderOptions, Renderer};
use ashlight_device::{Context, ContextDesc};
use std::path::Path;

fn assets() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets")
}

/// (coverage fraction, mean linear RGB of covered pixels).
fn stats(out: &ashlight::RenderOutput, background: [f32; 4]) -> (f32, [f32; 3]) {
    let hdr = out.hdr.as_ref().expect("the HDR image was read back");
    let covered: Vec<&[f32; 4]> = hdr
        .iter()
        .filter(|p| (0..3).any(|c| (p[c] - background[c]).abs() > 1e-3))
        .collect();
    let n = covered.len().max(1) as f32;
    let mean = [0, 1, 2].map(|c| covered.iter().map(|p| p[c]).sum::<f32>() / n);
    (covered.len() as f32 / hdr.len() as f32, mean)
}

#[test]
fn flight_helmet_and_fox_render_with_every_texture() {
    let ctx = Context::new(ContextDesc::for_tests()).expect("a Vulkan device");
    let counters = ctx.validation();
    let mut renderer = Renderer::with_context(ctx).unwrap();
    let options = RenderOptions {
        width: 96,
        height: 96,
        background: [0.0, 0.0, 0.0, 1.0],
        ..Default::default()
    };
    for (file, min_coverage) in [
        ("FlightHelmet/FlightHelmet.gltf", 0.15),
        ("Fox/Fox.glb", 0.05),
    ] {
        let scene = load_scene(&assets().join(file)).unwrap();
        assert!(!scene.textures.is_empty(), "{file} has textures");
        // Every texture reference of every material points at a loaded texture.
        for m in &scene.materials {
            for r in [
                &m.base_color_texture,
                &m.normal_texture,
                &m.metallic_roughness_texture,
                &m.occlusion_texture,
                &m.emissive_texture,
            ]
            .into_iter()
            .flatten()
            {
                assert!(
                    r.texture < scene.textures.len(),
                    "{file}: texture {} missing",
                    r.texture
                );
            }
        }
        let textured = renderer.render(&scene, &options, Readback::Hdr).unwrap();
        let (coverage, mean) = stats(&textured, options.background);
        println!("{file}: coverage {coverage:.3}, mean {mean:?}");
        assert!(coverage > min_coverage, "{file}: coverage {coverage}");
        assert!(
            mean.iter().all(|c| c.is_finite() && *c > 0.01 && *c < 4.0),
            "{file}: mean {mean:?}"
        );
        // Not a flat fallback: the same model without textures looks different.
        let mut plain = scene.clone();
        plain.textures.clear();
        for m in &mut plain.materials {
            m.base_color_texture = None;
            m.normal_texture = None;
            m.metallic_roughness_texture = None;
            m.occlusion_texture = None;
            m.emissive_texture = None;
        }
        let untextured = renderer.render(&plain, &options, Readback::Hdr).unwrap();
        let (textured_hdr, untextured_hdr) = (textured.hdr.unwrap(), untextured.hdr.unwrap());
        let differing = textured_hdr
            .iter()
            .zip(&untextured_hdr)
            .filter(|(a, b)| (0..3).any(|c| (a[c] - b[c]).abs() > 0.02))
            .count();
        assert!(
            differing as f32 > 0.5 * coverage * textured_hdr.len() as f32,
            "{file}: textures change only {differing} pixels"
        );
        // No magenta anywhere (the classic missing-texture colour).
        assert!(
            !textured
                .ldr8
                .as_ref()
                .unwrap()
                .iter()
                .any(|p| p[0] > 240 && p[1] < 16 && p[2] > 240),
            "{file}: magenta pixels"
        );
    }
    drop(renderer);
    assert_eq!(counters.errors(), 0, "{:?}", counters.messages());
}
