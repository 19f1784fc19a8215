//! `EXT_texture_webp`: a texture's WebP image is decoded and preferred over its PNG fallback.

use ashlight_scene::{LoadOptions, Scene};
use base64::Engine as _;

fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!(
        "data:{mime};base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

fn encoded(format: image::ImageFormat, width: u32, height: u32, rgba: [u8; 4]) -> Vec<u8> {
    let pixels: Vec<u8> = rgba.repeat((width * height) as usize);
    let image = image::RgbaImage::from_raw(width, height, pixels).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    image.write_to(&mut out, format).unwrap();
    out.into_inner()
}

#[test]
fn the_webp_image_is_decoded_and_preferred_over_the_fallback() {
    let png = encoded(image::ImageFormat::Png, 1, 1, [255, 0, 0, 255]);
    let webp = encoded(image::ImageFormat::WebP, 2, 2, [0, 255, 0, 255]);
    assert!(webp.starts_with(b"RIFF"), "a WebP file");
    let positions: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"extensionsUsed":["EXT_texture_webp"],
"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"material":0}}]}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}}}}}}],
"textures":[{{"source":0,"extensions":{{"EXT_texture_webp":{{"source":1}}}}}}],
"images":[{{"uri":"{}"}},{{"uri":"{}"}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"buffers":[{{"byteLength":36,"uri":"{}"}}]}}"#,
        data_uri("image/png", &png),
        data_uri("image/webp", &webp),
        data_uri("application/octet-stream", &positions),
    );
    let scene = Scene::from_slice(json.as_bytes(), None, &LoadOptions::default()).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let texture = &scene.textures[0];
    assert_eq!((texture.image.width, texture.image.height), (2, 2));
    assert_eq!(&texture.image.pixels[..4], &[0, 255, 0, 255]);
    assert_eq!(
        scene.materials[0].base_color_texture.map(|t| t.texture),
        Some(0)
    );
}
