//! Every broken file in `tests/corpus/` must give its expected error kind — never a panic.

use std::path::{Path, PathBuf};

use ashlight_scene::{LoadOptions, Scene, SceneError};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

/// File → expected [`SceneError::kind`].
const EXPECTED: &[(&str, &str)] = &[
    ("empty.gltf", "Empty"),
    ("truncated_header.glb", "Truncated"),
    ("truncated_body.glb", "Truncated"),
    ("truncated_bin_chunk.glb", "Truncated"),
    ("bad_magic.glb", "BadMagic"),
    ("version1.glb", "BadContainer"),
    ("glb_missing_bin.glb", "MissingBuffer"),
    ("invalid_json.gltf", "Json"),
    ("wrong_json_type.gltf", "Json"),
    ("dangling_indices.gltf", "Invalid"),
    ("dangling_position.gltf", "Invalid"),
    ("required_extension.gltf", "UnsupportedExtension"),
    ("accessor_overrun.gltf", "AccessorOutOfBounds"),
    ("huge_accessor.gltf", "AccessorTooLarge"),
    ("huge_viewless_accessor.gltf", "AccessorTooLarge"),
    ("view_overrun.gltf", "ViewOutOfBounds"),
    ("buffer_too_short.gltf", "BufferTooShort"),
    ("missing_buffer_file.gltf", "MissingBuffer"),
    ("bad_base64.gltf", "MissingBuffer"),
    ("stride_too_small.gltf", "BadAccessor"),
    ("float_indices.gltf", "BadAccessor"),
    ("position_vec2.gltf", "BadAccessor"),
    ("sparse_index_out_of_range.gltf", "BadAccessor"),
    ("index_out_of_range.gltf", "IndexOutOfRange"),
    ("nan_position.gltf", "NonFinitePosition"),
    ("inf_position.gltf", "NonFinitePosition"),
    ("attribute_count_mismatch.gltf", "AttributeCountMismatch"),
    ("node_cycle.gltf", "BadHierarchy"),
    ("node_self_child.gltf", "BadHierarchy"),
    ("node_two_parents.gltf", "BadHierarchy"),
    ("missing_image.gltf", "MissingImage"),
    ("undecodable_image.gltf", "ImageDecode"),
    ("huge_image.gltf", "ImageDecode"),
    ("not_an_image.gltf", "ImageDecode"),
    ("override_wrong_type.gltf", "BadMaterialOverride"),
    ("override_ior_and_f0.gltf", "BadMaterialOverride"),
    ("override_unknown_key.gltf", "BadMaterialOverride"),
    ("image_no_source.gltf", "Invalid"),
    ("image_view_no_mime.gltf", "Invalid"),
];

#[test]
fn every_broken_file_gives_its_error_kind() {
    let mut failures = Vec::new();
    for (name, kind) in EXPECTED {
        let path = corpus().join(name);
        match Scene::load(&path, &LoadOptions::default()) {
            Ok(_) => failures.push(format!("{name}: loaded, expected {kind}")),
            Err(e) if e.kind() == *kind => {
                let msg = e.to_string();
                assert!(
                    msg.contains(name),
                    "{name}: message lacks the file name: {msg}"
                );
            }
            Err(e) => failures.push(format!("{name}: got {} ({e}), expected {kind}", e.kind())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_corpus_file_is_in_the_table() {
    for entry in std::fs::read_dir(corpus()).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".gltf") || name.ends_with(".glb") {
            assert!(
                name.starts_with("valid_") || EXPECTED.iter().any(|(n, _)| *n == name),
                "{name} has no expected error"
            );
        }
    }
}

#[test]
fn errors_name_their_indices() {
    let e = Scene::load(
        corpus().join("index_out_of_range.gltf"),
        &LoadOptions::default(),
    )
    .unwrap_err();
    match e {
        SceneError::IndexOutOfRange {
            mesh,
            primitive,
            value,
            vertex_count,
            ..
        } => assert_eq!((mesh, primitive, value, vertex_count), (0, 0, 5, 3)),
        other => panic!("{other}"),
    }
    let e = Scene::load(corpus().join("huge_accessor.gltf"), &LoadOptions::default()).unwrap_err();
    assert!(
        matches!(e, SceneError::AccessorTooLarge { accessor: 0, count, .. } if count == 1 << 40)
    );
    let e = Scene::load(
        corpus().join("required_extension.gltf"),
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("KHR_draco_mesh_compression"), "{e}");
}

#[test]
fn from_slice_without_base_dir_rejects_external_uris() {
    let bytes = std::fs::read(corpus().join("missing_buffer_file.gltf")).unwrap();
    let e = Scene::from_slice(&bytes, None, &LoadOptions::default()).unwrap_err();
    assert_eq!(e.kind(), "MissingBuffer");
    assert!(e.to_string().contains("no base directory"), "{e}");
    assert!(e.to_string().contains("<memory>"), "{e}");
}

#[test]
fn every_prefix_of_a_glb_fails_cleanly() {
    let bytes =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/Box/Box.glb"))
            .unwrap();
    for len in 0..bytes.len() {
        let r = Scene::from_slice(&bytes[..len], None, &LoadOptions::default());
        assert!(r.is_err(), "prefix of {len} bytes loaded");
    }
    assert!(Scene::from_slice(&bytes, None, &LoadOptions::default()).is_ok());
}

#[test]
fn byte_flips_never_panic() {
    // A small deterministic mutation sweep over the GLB (what the fuzzer does at scale).
    let bytes =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/Box/Box.glb"))
            .unwrap();
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    for _ in 0..400 {
        let mut b = bytes.clone();
        for _ in 0..4 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let at = (state % b.len() as u64) as usize;
            b[at] = (state >> 32) as u8;
        }
        let _ = Scene::from_slice(&b, None, &LoadOptions::default());
    }
}

#[test]
fn deep_json_nesting_does_not_overflow() {
    let s = Scene::load(
        corpus().join("valid_deep_nesting.gltf"),
        &LoadOptions::default(),
    );
    assert!(s.is_ok(), "{:?}", s.err());
}

#[test]
fn no_such_scene() {
    let e = Scene::load(
        corpus().join("valid_features.gltf"),
        &LoadOptions {
            scene: Some(5),
            ..LoadOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::NoSuchScene {
                scene: 5,
                count: 2,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn every_valid_file_loads_as_the_specification_says() {
    let load = |name: &str| {
        Scene::load(corpus().join(name), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    for entry in std::fs::read_dir(corpus()).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.starts_with("valid_") && (name.ends_with(".gltf") || name.ends_with(".glb")) {
            load(&name);
        }
    }
    // An accessor without a buffer view is zeros.
    let s = load("valid_viewless_accessor.gltf");
    let prim = &s.meshes[0].primitives[0];
    assert!(
        prim.uv0.len() == 3 && prim.uv0.iter().all(|uv| *uv == glam::Vec2::ZERO),
        "{:?}",
        prim.uv0
    );
    // A texture whose image comes from an extension is not sampled, with a warning.
    let s = load("valid_sourceless_texture.gltf");
    assert_eq!(s.materials[0].base_color_texture, None);
    assert!(
        s.warnings.iter().any(|w| w.contains("no source")),
        "{:?}",
        s.warnings
    );
    // `3.0` is the integer 3; a percent-encoded data URI is the same bytes as base64.
    assert_eq!(
        load("valid_integral_floats.gltf").meshes[0].primitives[0]
            .positions
            .len(),
        3
    );
    assert_eq!(
        load("valid_percent_data_uri.gltf").meshes[0].primitives[0]
            .positions
            .len(),
        3
    );
    // Nothing to draw is a scene, not an error.
    assert_eq!(load("valid_no_meshes.gltf").draws().count(), 0);
    // Morph targets at rest: the mesh's default weight, and a node's own in a copy.
    let s = load("valid_morph_targets.gltf");
    let lifted: Vec<f32> = s
        .meshes
        .iter()
        .map(|m| m.primitives[0].positions[2].y)
        .collect();
    assert_eq!(lifted, [1.5, 2.0]);
    let drawn: Vec<Option<usize>> = s.nodes.iter().map(|n| n.mesh).collect();
    assert_eq!(drawn, [Some(0), Some(1)]);
    // KHR_materials_variants: the default material, or the one a named variant maps.
    let file = corpus().join("valid_material_variants.gltf");
    let with = |variant: Option<&str>| {
        let options = LoadOptions {
            variant: variant.map(str::to_owned),
            ..LoadOptions::default()
        };
        Scene::load(&file, &options)
            .map(|s| (s.variants.clone(), s.meshes[0].primitives[0].material))
    };
    let names = vec!["grass".to_owned(), "sky".to_owned()];
    assert_eq!(with(None).unwrap(), (names.clone(), Some(0)));
    assert_eq!(with(Some("grass")).unwrap(), (names.clone(), Some(1)));
    assert_eq!(with(Some("sky")).unwrap(), (names, Some(2)));
    let e = with(Some("mud")).unwrap_err();
    assert_eq!(e.kind(), "NoSuchVariant");
    assert!(e.to_string().contains("grass, sky"), "{e}");
    let points = load("valid_points_only.gltf");
    assert!(points.draws().all(|d| !d.primitive.topology.is_triangles()));
}
