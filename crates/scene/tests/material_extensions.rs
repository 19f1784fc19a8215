//! Material extensions read by the importer: `KHR_materials_ior` and
//! `KHR_materials_pbrSpecularGlossiness` (converted to metallic-roughness, by its factors and
//! texel by texel).

use ashlight_scene::{ColorSpace, LoadOptions, Scene};
use base64::Engine as _;

/// A one-triangle file whose material carries `extensions` (a JSON object's members), with
/// `more` top-level members after them (each starting with a comma).
fn triangle_with_material(extensions: &str, more: &str) -> Scene {
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},
"extensionsUsed":["KHR_materials_ior","KHR_materials_pbrSpecularGlossiness"],
"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"material":0}}]}}],
"materials":[{{"extensions":{{{extensions}}}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}}]{more}}}"#
    );
    Scene::from_slice(json.as_bytes(), None, &LoadOptions::default()).unwrap()
}

/// A one-triangle file whose material carries `extensions` (a JSON object's members).
fn with_material_extensions(extensions: &str) -> Scene {
    triangle_with_material(extensions, "")
}

#[test]
fn the_index_of_refraction_sets_the_dielectric_f0() {
    let default = with_material_extensions("");
    assert_eq!(default.materials[0].ior, 1.5);
    assert!((default.materials[0].dielectric_f0() - 0.04).abs() < 1e-7);
    let dense = with_material_extensions(r#""KHR_materials_ior":{"ior":2.0}"#);
    assert_eq!(dense.materials[0].ior, 2.0);
    assert!((dense.materials[0].dielectric_f0() - 1.0 / 9.0).abs() < 1e-6);
    // 0 stands for infinity: F0 = 1.
    let infinite = with_material_extensions(r#""KHR_materials_ior":{"ior":0.0}"#);
    assert_eq!(infinite.materials[0].dielectric_f0(), 1.0);
    // The Phong parameters derived from the glTF factors follow it: F0 between the
    // dielectric's and the base colour, by metalness.
    let m = &dense.materials[0];
    let want = 1.0 / 9.0 + (m.base_color_factor.x - 1.0 / 9.0) * m.metallic_factor;
    assert!(
        (m.phong.specular.x - want).abs() < 1e-6,
        "{} vs {want}",
        m.phong.specular.x
    );
}

#[test]
fn specular_glossiness_materials_are_converted_to_metallic_roughness() {
    let gold = with_material_extensions(
        r#""KHR_materials_pbrSpecularGlossiness":{"diffuseFactor":[0,0,0,1],"specularFactor":[1.0,0.766,0.336],"glossinessFactor":0.8}"#,
    );
    let m = &gold.materials[0];
    assert!(m.metallic_factor > 0.99, "{}", m.metallic_factor);
    assert!((m.roughness_factor - 0.2).abs() < 1e-6);
    assert!(
        (m.base_color_factor.truncate() - glam::Vec3::new(1.0, 0.766, 0.336))
            .abs()
            .max_element()
            < 2e-2
    );
    let plastic = with_material_extensions(
        r#""KHR_materials_pbrSpecularGlossiness":{"diffuseFactor":[0.8,0.2,0.2,1],"specularFactor":[0.04,0.04,0.04],"glossinessFactor":0.5}"#,
    );
    let m = &plastic.materials[0];
    assert!(m.metallic_factor < 1e-3, "{}", m.metallic_factor);
    assert!((m.roughness_factor - 0.5).abs() < 1e-6);
    assert!(
        (m.base_color_factor.truncate() - glam::Vec3::new(0.8, 0.2, 0.2))
            .abs()
            .max_element()
            < 1e-3
    );
}

/// A 2×1 PNG of `texels`, as a data URI.
fn png_uri(texels: [[u8; 4]; 2]) -> String {
    let image = image::RgbaImage::from_raw(2, 1, texels.concat()).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    image.write_to(&mut out, image::ImageFormat::Png).unwrap();
    format!(
        "data:image/png;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(out.into_inner())
    )
}

/// A one-triangle file whose material is `KHR_materials_pbrSpecularGlossiness` with
/// `members`, texture 0 sampling the image at `image_uri`.
fn spec_gloss_scene(image_uri: &str, members: &str) -> Scene {
    triangle_with_material(
        &format!(r#""KHR_materials_pbrSpecularGlossiness":{{{members}}}"#),
        &format!(r#","textures":[{{"source":0}}],"images":[{{"uri":"{image_uri}"}}]"#),
    )
}

#[test]
fn a_specular_glossiness_texture_is_converted_texel_by_texel() {
    // Texel 0: gold's specular colour (sRGB-encoded), glossiness 0.8; texel 1: a dielectric's
    // specular just under 0.04 (sRGB 56), glossiness 0.5 — under one diffuse factor.
    let texture = png_uri([[255, 226, 156, 204], [56, 56, 56, 128]]);
    let scene = spec_gloss_scene(
        &texture,
        r#""diffuseFactor":[0.8,0.2,0.2,1],"specularGlossinessTexture":{"index":0}"#,
    );
    let m = &scene.materials[0];
    assert_eq!((m.metallic_factor, m.roughness_factor), (1.0, 1.0));
    assert_eq!(m.base_color_factor, glam::Vec4::ONE);
    let base = &scene.textures[m.base_color_texture.expect("a baked base colour").texture];
    let mr = &scene.textures[m.metallic_roughness_texture.expect("a baked one").texture];
    assert_eq!(base.color_space, ColorSpace::Srgb);
    assert_eq!(mr.color_space, ColorSpace::Linear);
    assert_eq!((mr.image.width, mr.image.height), (2, 1));
    let texel = |t: &ashlight_scene::Texture, i: usize| -> [u8; 4] {
        t.image.pixels[4 * i..4 * i + 4].try_into().unwrap()
    };
    // Roughness 1 − glossiness in G, metalness in B.
    assert_eq!(texel(mr, 0)[1], 51, "roughness 0.2");
    assert!(texel(mr, 0)[2] > 200, "gold is a metal: {:?}", texel(mr, 0));
    assert!(
        (i32::from(texel(mr, 1)[1]) - 127).abs() <= 1,
        "roughness 0.5"
    );
    assert_eq!(texel(mr, 1)[2], 0, "the dielectric is not metallic");
    // The dielectric keeps the diffuse factor as its base colour (sRGB 0.8 → 231, 0.2 → 124);
    // the metal takes gold's colour.
    let plastic = texel(base, 1);
    assert!(
        (i32::from(plastic[0]) - 231).abs() <= 1 && (i32::from(plastic[1]) - 124).abs() <= 1,
        "{plastic:?}"
    );
    let gold = texel(base, 0);
    assert!(gold[0] > 240 && gold[1] > 200 && gold[2] < 190, "{gold:?}");
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
}

#[test]
fn textures_read_through_different_coordinates_keep_the_factor_conversion_with_a_warning() {
    let texture = png_uri([[255, 226, 156, 204], [56, 56, 56, 128]]);
    let scene = spec_gloss_scene(
        &texture,
        r#""diffuseTexture":{"index":0,"texCoord":1},"specularGlossinessTexture":{"index":0}"#,
    );
    let m = &scene.materials[0];
    assert!(m.metallic_roughness_texture.is_none());
    assert_eq!(m.base_color_texture.map(|t| t.tex_coord), Some(1));
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("different texture coordinates")),
        "{:?}",
        scene.warnings
    );
}
