//! Material extensions read by the importer: `KHR_materials_ior` and
//! `KHR_materials_pbrSpecularGlossiness` (converted to metallic-roughness).

use ashlight_scene::{LoadOptions, Scene};

/// A one-triangle file whose material carries `extensions` (a JSON object's members).
fn with_material_extensions(extensions: &str) -> Scene {
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"extensionsUsed":["KHR_materials_ior"],
"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"material":0}}]}}],
"materials":[{{"extensions":{{{extensions}}}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}}]}}"#
    );
    Scene::from_slice(json.as_bytes(), None, &LoadOptions::default()).unwrap()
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
