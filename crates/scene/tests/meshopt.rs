//! `EXT_meshopt_compression`: positions, octahedral-filtered normals and triangle indices
//! encoded with meshoptimizer's own encoders (the `meshopt` crate) load as the data they
//! encode, from views whose fallback buffer has no data; damaged compressed data is a
//! typed error, not garbage or a crash.

use ashlight_scene::{LoadOptions, Scene, SceneError};
use base64::Engine as _;
use glam::Vec3;
use serde_json::{json, Value};

const POSITIONS: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.5],
];
const INDICES: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// Unit normals, one a vertex, not all alike.
fn normals() -> [[f32; 3]; 4] {
    [
        Vec3::Z,
        Vec3::new(0.0, 0.6, 0.8),
        Vec3::new(-0.6, 0.0, 0.8),
        Vec3::X,
    ]
    .map(|n| n.to_array())
}

/// The three compressed streams, as EXT_meshopt_compression stores them: positions (stride
/// 12), normals as octahedral snorm8 (stride 4, filter OCTAHEDRAL) and indices (TRIANGLES).
fn encoded() -> (Vec<u8>, Vec<u8>, Vec<u8>) {
    // SAFETY: the encoder's format version is global state; version 0 is the one the
    // extension specifies. The filter writes 4 × 4 bytes from 4 × 4 floats (it reads four a
    // vector, the fourth kept as is): `oct` and `n` have exactly those sizes.
    let mut oct = [0u8; 16];
    let n = normals().map(|[x, y, z]| [x, y, z, 0.0]);
    unsafe {
        meshopt::ffi::meshopt_encodeVertexVersion(0);
        meshopt::ffi::meshopt_encodeFilterOct(
            oct.as_mut_ptr().cast(),
            4,
            4,
            8,
            n.as_flattened().as_ptr(),
        );
    }
    let oct_vertices: Vec<[u8; 4]> = oct
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    (
        meshopt::encode_vertex_buffer(&POSITIONS).unwrap(),
        meshopt::encode_vertex_buffer(&oct_vertices).unwrap(),
        meshopt::encode_index_buffer(&INDICES, POSITIONS.len()).unwrap(),
    )
}

/// A glTF file of one triangle pair whose three views are compressed `streams`.
fn gltf(streams: [&[u8]; 3]) -> Vec<u8> {
    let mut data = Vec::new();
    let mut offsets = Vec::new();
    for s in streams {
        offsets.push(data.len());
        data.extend_from_slice(s);
        data.resize(data.len().next_multiple_of(4), 0);
    }
    // (uncompressed length, stride, count, mode, filter) of each view.
    let views = [
        (48, 12, 4, "ATTRIBUTES", "NONE"),
        (16, 4, 4, "ATTRIBUTES", "OCTAHEDRAL"),
        (12, 2, 6, "TRIANGLES", "NONE"),
    ];
    let mut fallback_offset = 0;
    let views: Vec<Value> = views
        .iter()
        .enumerate()
        .map(|(i, &(length, stride, count, mode, filter))| {
            let mut view = json!({
                "buffer": 1, "byteOffset": fallback_offset, "byteLength": length,
                "extensions": {"EXT_meshopt_compression": {
                    "buffer": 0, "byteOffset": offsets[i], "byteLength": streams[i].len(),
                    "byteStride": stride, "count": count, "mode": mode, "filter": filter
                }}
            });
            if mode == "ATTRIBUTES" {
                view["byteStride"] = json!(stride);
            }
            fallback_offset += length;
            view
        })
        .collect();
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&data)
    );
    let doc = json!({
        "asset": {"version": "2.0"},
        "extensionsUsed": ["EXT_meshopt_compression", "KHR_mesh_quantization"],
        "extensionsRequired": ["EXT_meshopt_compression", "KHR_mesh_quantization"],
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "buffers": [
            {"byteLength": data.len(), "uri": uri},
            {"byteLength": fallback_offset, "extensions": {"EXT_meshopt_compression": {"fallback": true}}}
        ],
        "bufferViews": views,
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0.5]},
            {"bufferView": 1, "componentType": 5120, "normalized": true, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}
        ]
    });
    doc.to_string().into_bytes()
}

#[test]
fn compressed_views_load_as_the_data_they_encode() {
    let (positions, normals_oct, indices) = encoded();
    let file = gltf([&positions, &normals_oct, &indices]);
    let scene = Scene::from_slice(&file, None, &LoadOptions::default()).unwrap();
    let prim = &scene.meshes[0].primitives[0];
    let want: Vec<Vec3> = POSITIONS.iter().map(|p| Vec3::from_array(*p)).collect();
    assert_eq!(prim.positions, want);
    assert_eq!(prim.indices.as_ref().unwrap().values, INDICES);
    for (got, want) in prim.normals.iter().zip(normals()) {
        let want = Vec3::from_array(want);
        assert!((*got - want).length() < 0.03, "normal {got} vs {want}");
    }
}

#[test]
fn damaged_compressed_data_is_refused_with_the_view_named() {
    let (positions, normals_oct, indices) = encoded();
    // The position stream cut short, then its header byte changed.
    let cut = &positions[..positions.len() / 2];
    let mut bad_header = positions.clone();
    bad_header[0] = 0x7f;
    for damaged in [cut, &bad_header[..]] {
        let file = gltf([damaged, &normals_oct, &indices]);
        match Scene::from_slice(&file, None, &LoadOptions::default()) {
            Err(e @ SceneError::CompressedView { view: 0, .. }) => {
                assert!(e.to_string().contains("bufferView 0"), "{e}");
            }
            other => panic!("expected a CompressedView error, got {other:?}"),
        }
    }
}
