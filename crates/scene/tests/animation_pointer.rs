//! `KHR_animation_pointer` (docs/animation.md §6): channels that drive material, light,
//! camera and node properties by JSON pointer, sampled at chosen times; pointers ashlight
//! does not animate are ignored with a warning; broken ones are refused.

mod support;

use ashlight_scene::{LightKind, LoadOptions, PointerTarget, Projection, Scene, SceneError};
use glam::{Vec3, Vec4};
use support::Gltf;

/// A triangle with a material, a spot light and a camera, and one LINEAR animation over
/// 0–2 s of a channel per `(pointer, values per key, first key, last key)`.
fn with_pointers(channels: &[(&str, &str, Vec<f32>, Vec<f32>)]) -> Result<Scene, SceneError> {
    let mut g = Gltf::default();
    let position = g.floats(
        "VEC3",
        &[0., 0., 0., 1., 0., 0., 0., 1., 0.],
        Some(("[0,0,0]", "[1,1,0]")),
    );
    let input = g.floats("SCALAR", &[0.0, 2.0], Some(("[0]", "[2]")));
    let (mut samplers, mut list) = (Vec::new(), Vec::new());
    for (i, (pointer, kind, first, last)) in channels.iter().enumerate() {
        let output = g.floats(kind, &[first.clone(), last.clone()].concat(), None);
        samplers.push(format!(r#"{{"input":{input},"output":{output}}}"#));
        let target = if pointer.is_empty() {
            r#"{"path":"pointer"}"#.to_owned()
        } else {
            format!(
                r#"{{"path":"pointer","extensions":{{"KHR_animation_pointer":{{"pointer":"{pointer}"}}}}}}"#
            )
        };
        list.push(format!(r#"{{"sampler":{i},"target":{target}}}"#));
    }
    let body = format!(
        r#""extensionsUsed":["KHR_animation_pointer","KHR_lights_punctual"],
"extensionsRequired":["KHR_animation_pointer"],
"extensions":{{"KHR_lights_punctual":{{"lights":[{{"type":"spot","intensity":5,"spot":{{"innerConeAngle":0.1,"outerConeAngle":0.5}}}}]}}}},
"scene":0,"scenes":[{{"nodes":[0,1,2]}}],
"nodes":[{{"mesh":0}},{{"camera":0,"translation":[0,0,5]}},{{"extensions":{{"KHR_lights_punctual":{{"light":0}}}}}}],
"cameras":[{{"type":"perspective","perspective":{{"yfov":0.8,"znear":0.1}}}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[1,0,0,1]}}}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{position}}},"material":0}}]}}],
"animations":[{{"samplers":[{}],"channels":[{}]}}],"#,
        samplers.join(","),
        list.join(",")
    );
    Scene::from_slice(&g.file(&body), None, &LoadOptions::default())
}

#[test]
fn materials_lights_cameras_and_nodes_follow_their_pointers() {
    let scene = with_pointers(&[
        (
            "/materials/0/pbrMetallicRoughness/baseColorFactor",
            "VEC4",
            vec![1., 0., 0., 1.],
            vec![0., 0., 1., 1.],
        ),
        (
            "/materials/0/pbrMetallicRoughness/roughnessFactor",
            "SCALAR",
            vec![1.0],
            vec![0.2],
        ),
        (
            "/extensions/KHR_lights_punctual/lights/0/intensity",
            "SCALAR",
            vec![5.0],
            vec![1.0],
        ),
        (
            "/extensions/KHR_lights_punctual/lights/0/spot/outerConeAngle",
            "SCALAR",
            vec![0.5],
            vec![0.7],
        ),
        (
            "/cameras/0/perspective/yfov",
            "SCALAR",
            vec![0.8],
            vec![0.4],
        ),
        (
            "/nodes/0/translation",
            "VEC3",
            vec![0., 0., 0.],
            vec![2., 0., 0.],
        ),
    ])
    .unwrap();
    let anim = &scene.animations[0];
    assert_eq!(anim.pointers.len(), 5);
    assert_eq!(
        anim.channels.len(),
        1,
        "the node pointer is an ordinary channel"
    );
    assert!(matches!(
        anim.pointers[0].target,
        PointerTarget::Material(0, _)
    ));
    let posed = scene.posed(Some(0), 0.5);
    let m = &posed.materials[0];
    assert!(
        (m.base_color_factor - Vec4::new(0.75, 0.0, 0.25, 1.0))
            .abs()
            .max_element()
            < 1e-6
    );
    assert!((m.roughness_factor - 0.8).abs() < 1e-6);
    // The lighting parameters are derived again from the moved factors (a metal, glTF's
    // default: its specular colour is its base colour).
    assert!(
        (m.phong.specular - Vec3::new(0.75, 0.0, 0.25))
            .abs()
            .max_element()
            < 1e-6
    );
    let light = &posed.lights[0];
    assert!((light.intensity - 4.0).abs() < 1e-6);
    assert!(
        matches!(light.kind, LightKind::Spot { outer_cone_angle, .. } if (outer_cone_angle - 0.55).abs() < 1e-6)
    );
    let Projection::Perspective { yfov, .. } = posed.cameras[0].projection else {
        panic!("a perspective camera");
    };
    assert!((yfov - 0.7).abs() < 1e-6);
    assert!((posed.nodes[0].world.w_axis.x - 0.5).abs() < 1e-6);
    // The scene itself stays as the file has it.
    assert_eq!(
        scene.materials[0].base_color_factor,
        Vec4::new(1.0, 0.0, 0.0, 1.0)
    );
}

#[test]
fn pointers_ashlight_does_not_animate_are_warned_about_and_broken_ones_refused() {
    let texture = "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset";
    let scene = with_pointers(&[(texture, "SCALAR", vec![0.0], vec![1.0])]).unwrap();
    assert!(scene.animations[0].pointers.is_empty());
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("is not a property ashlight animates")),
        "{:?}",
        scene.warnings
    );
    // A pointer to a property the camera lacks (it is perspective).
    let scene = with_pointers(&[(
        "/cameras/0/orthographic/xmag",
        "SCALAR",
        vec![1.0],
        vec![2.0],
    )])
    .unwrap();
    assert!(scene.animations[0].pointers.is_empty());
    assert!(scene
        .warnings
        .iter()
        .any(|w| w.contains("does not apply to what it names")));
    let message = |r: Result<Scene, SceneError>| r.err().map(|e| e.to_string()).unwrap_or_default();
    let out_of_range = message(with_pointers(&[(
        "/materials/3/emissiveFactor",
        "VEC3",
        vec![0.; 3],
        vec![1.; 3],
    )]));
    assert!(
        out_of_range.contains("names material 3, but the file has 1"),
        "{out_of_range}"
    );
    let missing = message(with_pointers(&[("", "SCALAR", vec![0.0], vec![1.0])]));
    assert!(
        missing.contains("has no KHR_animation_pointer pointer"),
        "{missing}"
    );
    let wrong = message(with_pointers(&[(
        "/materials/0/emissiveFactor",
        "SCALAR",
        vec![0.0],
        vec![1.0],
    )]));
    assert!(
        wrong.contains("takes 3 values per key, its sampler has 1"),
        "{wrong}"
    );
}
