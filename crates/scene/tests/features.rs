//! `tests/corpus/valid_features.gltf` exercises strides, normalised and quantised attributes,
//! sparse accessors, u8 indices, TRS and matrix nodes, a non-default scene, cameras, lights,
//! texture transforms, unlit, emissive strength, an `extras` override, samplers and an unknown
//! optional extension.

use std::path::Path;

use ashlight_scene::*;
use glam::{Mat4, Vec2, Vec3, Vec4};

fn load(options: &LoadOptions) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/valid_features.gltf");
    Scene::load(path, options).unwrap()
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn geometry() {
    let s = load(&LoadOptions::default());
    let p = &s.meshes[0].primitives[0];
    // Sparse substitution replaced vertex 3 (1,1,0) by (2,2,0).
    assert_eq!(
        p.positions,
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 2.0, 0.0)]
    );
    // Strided, normalised u16 texture coordinates.
    assert_eq!(p.uv0[1], Vec2::new(1.0, 0.0));
    assert_eq!(p.uv0[3], Vec2::new(1.0, 1.0));
    // Normalised i16 normals.
    assert!(p.normals.iter().all(|n| close(*n, Vec3::Z)));
    let idx = p.indices.as_ref().unwrap();
    assert_eq!(idx.source_type, IndexType::U8);
    assert_eq!(idx.values, vec![0, 1, 2, 2, 1, 3]);
    // Normal-mapped without tangents: MikkTSpace generated them.
    assert_eq!(p.tangents.len(), 4);
    assert!(p.tangents.iter().all(|t| t.is_finite() && t.w.abs() == 1.0));
    assert_eq!(p.bounds.max, Vec3::new(2.0, 2.0, 0.0));
}

#[test]
fn hierarchy_scene_and_bounds() {
    let s = load(&LoadOptions::default());
    assert_eq!(s.roots, vec![0], "default scene is scene 1");
    assert_eq!(s.nodes[1].parent, Some(0));
    let expected = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
        * Mat4::from_cols_array(&[
            2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 10.0, 1.0,
        ]);
    assert_eq!(s.nodes[1].world, expected);
    let draws: Vec<_> = s.draws().collect();
    assert_eq!(draws.len(), 1);
    assert!(close(draws[0].world_bounds.min, Vec3::new(1.0, 2.0, 13.0)));
    assert!(close(s.bounds.max, Vec3::new(5.0, 6.0, 13.0)));
    // Scene 0 holds only the orthographic camera node.
    let s0 = load(&LoadOptions {
        scene: Some(0),
        ..LoadOptions::default()
    });
    assert_eq!(s0.roots, vec![3]);
    assert_eq!(s0.draws().count(), 0);
    assert!(s0.bounds.is_empty());
}

#[test]
fn cameras_and_lights() {
    let s = load(&LoadOptions::default());
    assert_eq!(s.cameras.len(), 2);
    assert_eq!(
        s.cameras[0].projection,
        Projection::Perspective {
            yfov: 0.8,
            znear: 0.1,
            zfar: Some(100.0),
            aspect_ratio: Some(1.5)
        }
    );
    assert!(matches!(
        s.cameras[1].projection,
        Projection::Orthographic { xmag, ymag, .. } if xmag == 2.0 && ymag == 1.0
    ));
    assert_eq!(s.lights.len(), 3);
    assert_eq!(s.lights[0].kind, LightKind::Directional);
    assert_eq!(s.lights[0].color, Vec3::new(1.0, 0.9, 0.8));
    assert_eq!(s.lights[1].range, Some(5.0));
    assert_eq!(
        s.lights[2].kind,
        LightKind::Spot {
            inner_cone_angle: 0.1,
            outer_cone_angle: 0.5
        }
    );
    let lights: Vec<_> = s.light_instances().collect();
    assert_eq!(lights.len(), 2);
    assert_eq!(s.camera_instances().count(), 1);
}

#[test]
fn material_textures_and_override() {
    let s = load(&LoadOptions::default());
    let m = &s.materials[0];
    assert_eq!(m.name.as_deref(), Some("featured"));
    assert!(m.unlit && m.double_sided);
    assert_eq!(m.alpha_mode, AlphaMode::Mask { cutoff: 0.25 });
    assert_eq!(m.emissive_strength, 4.0);
    assert_eq!(m.emission(), Vec3::new(4.0, 2.0, 0.0));
    assert_eq!(m.normal_scale, 0.5);
    let t = m.base_color_texture.unwrap().transform.unwrap();
    assert_eq!(
        (t.offset, t.rotation, t.scale),
        (Vec2::new(0.5, 0.0), 0.25, Vec2::splat(2.0))
    );
    let nt = m.normal_texture.unwrap().transform.unwrap();
    assert_eq!(nt.scale, Vec2::splat(3.0));
    // extras.ashlight overrides...
    assert_eq!(m.phong.shininess, 32.0);
    assert_eq!(m.phong.diffuse, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(m.cook_torrance.m, 0.3);
    assert!(close(m.cook_torrance.ior, Vec3::splat(1.5)));
    assert!(close(m.cook_torrance.f0, Vec3::splat(0.04)));
    // ... while the rest follows the documented mapping.
    assert!(close(m.phong.specular, Vec3::splat(0.04)));
    assert!(close(m.phong.ambient, Vec3::new(0.5, 0.25, 1.0)));
    // Textures: 0 is base colour + emissive (sRGB), 1 is the normal map (linear).
    assert_eq!(s.textures[0].color_space, ColorSpace::Srgb);
    assert_eq!(s.textures[1].color_space, ColorSpace::Linear);
    let img = &s.textures[0].image;
    assert_eq!((img.width, img.height), (2, 2));
    assert_eq!(&img.pixels[..8], &[255, 0, 0, 255, 0, 255, 0, 255]);
    let smp = s.textures[0].sampler;
    assert_eq!(smp.mag_filter, Filter::Nearest);
    assert_eq!(smp.min_filter, Filter::Nearest);
    assert_eq!(smp.mipmap_filter, MipmapFilter::Nearest);
    assert_eq!(
        (smp.wrap_s, smp.wrap_t),
        (Wrap::ClampToEdge, Wrap::MirroredRepeat)
    );
    assert_eq!(s.textures[1].sampler, Sampler::default());
}

#[test]
fn extensions_and_warnings() {
    let s = load(&LoadOptions::default());
    assert_eq!(
        s.extensions_required,
        vec!["KHR_mesh_quantization".to_owned()]
    );
    assert!(s
        .extensions_used
        .contains(&"EXT_ashlight_unknown".to_owned()));
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("EXT_ashlight_unknown")),
        "{:?}",
        s.warnings
    );
    assert!(
        !s.warnings.iter().any(|w| w.contains("KHR_")),
        "{:?}",
        s.warnings
    );
}

#[test]
fn texture_transform_matrix() {
    let t = TextureTransform {
        offset: Vec2::new(0.5, 0.0),
        rotation: std::f32::consts::FRAC_PI_2,
        scale: Vec2::splat(2.0),
        tex_coord: None,
    };
    // KHR_texture_transform: rotation matrix [[c, s], [-s, c]] applied to uv.
    let uv = t.matrix() * glam::Vec3::new(1.0, 0.0, 1.0);
    assert!(
        (uv - glam::Vec3::new(0.5, -2.0, 1.0)).length() < 1e-5,
        "{uv}"
    );
    let _ = Vec4::ZERO;
}
