//! glTF animation playback and skinning on the CPU (docs/animation.md §6–§7): a scene in the
//! shape of Khronos' InterpolationTest (a node per interpolation mode and property) sampled
//! at chosen times against the closed-form values, the SimpleSkin asset's expected bend, the
//! Fox's three animations, and the files the importer must refuse.

mod support;

use ashlight_scene::{LoadOptions, Scene, SceneError};
use glam::{Mat4, Quat, Vec3};
use std::path::Path;
use support::Gltf;

const MODES: [&str; 3] = ["STEP", "LINEAR", "CUBICSPLINE"];
const TIMES: [f32; 3] = [0.0, 1.0, 2.0];
const TRANSLATIONS: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 2.0, 0.0]];
const SCALES: [[f32; 3]; 3] = [[1.0, 1.0, 1.0], [2.0, 1.0, 1.0], [2.0, 3.0, 1.0]];
const ANGLES_DEG: [f32; 3] = [0.0, 90.0, 180.0];
const WEIGHTS: [f32; 3] = [0.0, 1.0, 0.5];
/// Cubic-spline tangents: in-tangent `IN · v_k`, out-tangent `OUT · v_k` per key.
const IN: f32 = 0.5;
const OUT: f32 = -0.25;

/// Key values of one property, flattened; for cubic splines with tangents around each.
fn keys(values: &[Vec<f32>], mode: &str) -> Vec<f32> {
    if mode != "CUBICSPLINE" {
        return values.concat();
    }
    values
        .iter()
        .flat_map(|v| {
            let a: Vec<f32> = v.iter().map(|x| IN * x).collect();
            let b: Vec<f32> = v.iter().map(|x| OUT * x).collect();
            [a, v.clone(), b].concat()
        })
        .collect()
}

fn rotation_keys() -> Vec<Vec<f32>> {
    ANGLES_DEG
        .iter()
        .map(|a| Quat::from_rotation_y(a.to_radians()).to_array().to_vec())
        .collect()
}

/// InterpolationTest's shape: nodes 0–8 animate translation, rotation and scale with STEP,
/// LINEAR and CUBICSPLINE (node `3·mode + property`); nodes 9–11 the morph weight of a
/// one-target triangle by each mode.
fn interpolation_test() -> Scene {
    let mut g = Gltf::default();
    let position = g.floats(
        "VEC3",
        &[0., 0., 0., 1., 0., 0., 0., 1., 0.],
        Some(("[0,0,0]", "[1,1,0]")),
    );
    let target = g.floats(
        "VEC3",
        &[0., 0., 1., 0., 0., 1., 0., 0., 1.],
        Some(("[0,0,1]", "[0,0,1]")),
    );
    let input = g.floats("SCALAR", &TIMES, Some(("[0]", "[2]")));
    let props: [(&str, Vec<Vec<f32>>, &str); 4] = [
        (
            "translation",
            TRANSLATIONS.iter().map(|v| v.to_vec()).collect(),
            "VEC3",
        ),
        ("rotation", rotation_keys(), "VEC4"),
        ("scale", SCALES.iter().map(|v| v.to_vec()).collect(), "VEC3"),
        (
            "weights",
            WEIGHTS.iter().map(|w| vec![*w]).collect(),
            "SCALAR",
        ),
    ];
    let (mut samplers, mut channels) = (Vec::new(), Vec::new());
    for (p, (path, values, kind)) in props.iter().enumerate() {
        for (m, mode) in MODES.iter().enumerate() {
            let output = g.floats(kind, &keys(values, mode), None);
            samplers.push(format!(
                r#"{{"input":{input},"output":{output},"interpolation":"{mode}"}}"#
            ));
            let node = if p == 3 { 9 + m } else { 3 * m + p };
            channels.push(format!(
                r#"{{"sampler":{},"target":{{"node":{node},"path":"{path}"}}}}"#,
                samplers.len() - 1
            ));
        }
    }
    let nodes = [r#"{"mesh":0}"#; 12].join(",");
    let body = format!(
        r#""scene":0,"scenes":[{{"nodes":[0,1,2,3,4,5,6,7,8,9,10,11]}}],"nodes":[{nodes}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{position}}},"targets":[{{"POSITION":{target}}}]}}],"weights":[0]}}],
"animations":[{{"name":"all","samplers":[{}],"channels":[{}]}}],"#,
        samplers.join(","),
        channels.join(",")
    );
    Scene::from_slice(&g.file(&body), None, &LoadOptions::default()).unwrap()
}

/// The key `k` and fraction `t` of time `tc`, clamped.
fn locate(tc: f32) -> (usize, f32) {
    let tc = tc.clamp(TIMES[0], TIMES[2]);
    let k = if tc >= TIMES[1] { 1 } else { 0 };
    if tc >= TIMES[2] {
        return (2, 0.0);
    }
    (k, (tc - TIMES[k]) / (TIMES[k + 1] - TIMES[k]))
}

/// The value the glTF specification gives for keys `v` (each `n` floats) at `tc`.
fn expected(v: &[Vec<f32>], mode: &str, tc: f32) -> Vec<f32> {
    let (k, t) = locate(tc);
    if t == 0.0 || mode == "STEP" {
        return v[k].clone();
    }
    let (a, b) = (&v[k], &v[k + 1]);
    match mode {
        "LINEAR" => a.iter().zip(b).map(|(a, b)| a + t * (b - a)).collect(),
        _ => {
            let td = TIMES[k + 1] - TIMES[k];
            let (t2, t3) = (t * t, t * t * t);
            (0..a.len())
                .map(|i| {
                    (2. * t3 - 3. * t2 + 1.) * a[i]
                        + td * (t3 - 2. * t2 + t) * OUT * a[i]
                        + (-2. * t3 + 3. * t2) * b[i]
                        + td * (t3 - t2) * IN * b[i]
                })
                .collect()
        }
    }
}

/// The rotation the specification gives at `tc`: keys about one axis slerp as angles do.
fn expected_rotation(mode: &str, tc: f32) -> Quat {
    let (k, t) = locate(tc);
    match mode {
        "LINEAR" if t > 0.0 => {
            let angle = ANGLES_DEG[k] + t * (ANGLES_DEG[k + 1] - ANGLES_DEG[k]);
            Quat::from_rotation_y(angle.to_radians())
        }
        "CUBICSPLINE" => Quat::from_slice(&expected(&rotation_keys(), mode, tc)).normalize(),
        _ => Quat::from_rotation_y(ANGLES_DEG[k].to_radians()),
    }
}

fn close(a: Mat4, b: Mat4) -> bool {
    (a - b).to_cols_array().iter().all(|d| d.abs() < 1e-6)
}

#[test]
fn every_mode_and_property_matches_the_specification_at_chosen_times() {
    let scene = interpolation_test();
    assert_eq!(scene.animations.len(), 1);
    assert_eq!(scene.animations[0].duration(), 2.0);
    let translations: Vec<Vec<f32>> = TRANSLATIONS.iter().map(|v| v.to_vec()).collect();
    let scales: Vec<Vec<f32>> = SCALES.iter().map(|v| v.to_vec()).collect();
    for tc in [-0.5, 0.0, 0.25, 0.5, 1.0, 1.3, 1.75, 2.0, 3.0] {
        let pose = scene.pose(0, tc);
        for (m, mode) in MODES.iter().enumerate() {
            let t = Vec3::from_slice(&expected(&translations, mode, tc));
            let s = Vec3::from_slice(&expected(&scales, mode, tc));
            let r = expected_rotation(mode, tc);
            assert!(
                close(pose.locals[3 * m], Mat4::from_translation(t)),
                "{mode} translation at {tc}"
            );
            assert!(
                close(pose.locals[3 * m + 1], Mat4::from_quat(r)),
                "{mode} rotation at {tc}"
            );
            assert!(
                close(pose.locals[3 * m + 2], Mat4::from_scale(s)),
                "{mode} scale at {tc}"
            );
            let w = expected(
                &WEIGHTS.iter().map(|w| vec![*w]).collect::<Vec<_>>(),
                mode,
                tc,
            )[0];
            let got = pose.morph_weights[9 + m].as_ref().unwrap()[0];
            assert!(
                (got - w).abs() < 1e-6,
                "{mode} weight at {tc}: {got} vs {w}"
            );
            // The posed mesh moves by the weight along the target's +z.
            let posed = scene.posed(Some(0), tc);
            let mesh = &posed.meshes[posed.nodes[9 + m].mesh.unwrap()];
            let z = mesh.primitives[0].positions[0].z;
            assert!((z - w).abs() < 1e-6, "{mode} morphed z at {tc}: {z} vs {w}");
        }
    }
}

fn asset(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/assets")
        .join(name)
}

/// Vertex `v` of the posed SimpleSkin in world space.
fn simple_skin_vertex(scene: &Scene, v: usize) -> Vec3 {
    let node = &scene.nodes[0];
    let prim = &scene.meshes[node.mesh.unwrap()].primitives[0];
    node.world.transform_point3(prim.positions[v])
}

/// SimpleSkin with its vertices in the file's order (flat normals would split them).
fn simple_skin() -> Scene {
    let options = LoadOptions {
        flat_normals: false,
        ..LoadOptions::default()
    };
    Scene::load(asset("SimpleSkin/SimpleSkin.gltf"), &options).unwrap()
}

#[test]
fn simple_skin_bends_as_expected() {
    let scene = simple_skin();
    let check = |t: f32, cases: &[(usize, [f32; 3])]| {
        let posed = scene.posed(Some(0), t);
        for &(v, want) in cases {
            let got = simple_skin_vertex(&posed, v);
            assert!(
                (got - Vec3::from(want)).abs().max_element() < 1e-5,
                "t = {t}, vertex {v}: {got}"
            );
        }
    };
    check(0.0, &[(9, [0.5, 2.0, 0.0])]);
    check(
        1.0,
        &[
            (9, [-1.0, 1.5, 0.0]),
            (8, [-1.0, 0.5, 0.0]),
            (4, [-0.25, 0.75, 0.0]),
            (5, [0.25, 1.25, 0.0]),
        ],
    );
    check(
        0.25,
        &[
            (9, [0.078982, 2.115241, 0.0]),
            (4, [-0.480946, 0.904272, 0.0]),
        ],
    );
    // Even without an animation the skin places the mesh (its bind pose is not the rest
    // mesh): vertex 9 sits where the joints put it.
    let rest = scene.posed(None, 0.0);
    assert!(
        (simple_skin_vertex(&rest, 9) - Vec3::new(0.5, 2.0, 0.0))
            .abs()
            .max_element()
            < 1e-6
    );
}

#[test]
fn the_fox_has_three_animations_that_move_it() {
    let scene = Scene::load(asset("Fox/Fox.glb"), &LoadOptions::default()).unwrap();
    let names: Vec<_> = scene
        .animations
        .iter()
        .map(|a| a.name.clone().unwrap_or_default())
        .collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    assert_eq!(scene.find_animation("Walk"), Some(1));
    assert_eq!(scene.find_animation("2"), Some(2));
    assert_eq!(scene.find_animation("Fly"), None);
    assert_eq!(scene.find_animation("3"), None);
    let walk = scene.animations[1].duration();
    assert!(walk > 0.5, "{walk}");
    let a = scene.posed(Some(1), 0.0);
    let b = scene.posed(Some(1), walk / 2.0);
    let (pa, pb) = (
        &a.meshes.last().unwrap().primitives[0],
        &b.meshes.last().unwrap().primitives[0],
    );
    let moved = pa
        .positions
        .iter()
        .zip(&pb.positions)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f32::max);
    assert!(moved > 1.0, "the fox's vertices moved at most {moved}");
    assert!(pb.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
    assert!(!b.bounds.is_empty() && b.bounds.size().is_finite());
}

/// A one-node file (the node's JSON is `node`) whose translation is animated by one sampler
/// of `times` and `values` with `interpolation`.
fn animated(
    times: &[f32],
    values: &[f32],
    interpolation: &str,
    node: &str,
) -> Result<Scene, SceneError> {
    let mut g = Gltf::default();
    let position = g.floats(
        "VEC3",
        &[0., 0., 0., 1., 0., 0., 0., 1., 0.],
        Some(("[0,0,0]", "[1,1,0]")),
    );
    let input = g.floats("SCALAR", times, None);
    let output = g.floats("VEC3", values, None);
    let body = format!(
        r#""scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{node}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{position}}}}}]}}],
"animations":[{{"samplers":[{{"input":{input},"output":{output},"interpolation":"{interpolation}"}}],
"channels":[{{"sampler":0,"target":{{"node":0,"path":"translation"}}}}]}}],"#
    );
    Scene::from_slice(&g.file(&body), None, &LoadOptions::default())
}

#[test]
fn broken_animations_are_refused_with_the_rule_they_break() {
    let message = |r: Result<Scene, SceneError>| r.err().map(|e| e.to_string()).unwrap_or_default();
    let six = [0.0; 6];
    let decreasing = message(animated(
        &[0.0, 2.0, 1.0],
        &[0.0; 9],
        "LINEAR",
        r#"{"mesh":0}"#,
    ));
    assert!(
        decreasing.contains("animation 0: sampler 0: key times must increase"),
        "{decreasing}"
    );
    let repeated = message(animated(&[1.0, 1.0], &six, "LINEAR", r#"{"mesh":0}"#));
    assert!(repeated.contains("key times must increase"), "{repeated}");
    let short = message(animated(&[0.0, 1.0], &six, "CUBICSPLINE", r#"{"mesh":0}"#));
    assert!(short.contains("output values do not match"), "{short}");
    let matrix = r#"{"mesh":0,"matrix":[1,0,0,0,0,1,0,0,0,0,1,0,1,2,3,1]}"#;
    let on_matrix = message(animated(&[0.0, 1.0], &six, "LINEAR", matrix));
    assert!(on_matrix.contains("given by a matrix"), "{on_matrix}");
    assert!(animated(&[0.0, 1.0], &six, "LINEAR", r#"{"mesh":0}"#).is_ok());
}

/// SimpleSkin with its JSON changed by `edit`.
fn simple_skin_edited(edit: impl Fn(&mut serde_json::Value)) -> Result<Scene, SceneError> {
    let path = asset("SimpleSkin/SimpleSkin.gltf");
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    edit(&mut json);
    Scene::from_slice(
        &serde_json::to_vec(&json).unwrap(),
        None,
        &LoadOptions::default(),
    )
}

#[test]
fn skins_naming_missing_joints_or_nodes_are_refused() {
    // One joint instead of two: vertices on joint 1 name a joint the skin lacks.
    let one_joint = simple_skin_edited(|j| j["skins"][0]["joints"] = serde_json::json!([1]));
    let e = one_joint.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(
        e.contains("skin 0: mesh 0 primitive 0 names joint 1, but the skin has 1 joints"),
        "{e}"
    );
    // A joint that is not a node.
    let no_node = simple_skin_edited(|j| j["skins"][0]["joints"] = serde_json::json!([1, 7]));
    let e = no_node.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("skins[0].joints[1]"), "{e}");
}

#[test]
fn skin_weights_that_do_not_sum_to_one_are_normalised_with_a_warning() {
    let mut g = Gltf::default();
    let position = g.floats(
        "VEC3",
        &[0., 0., 0., 1., 0., 0., 0., 1., 0.],
        Some(("[0,0,0]", "[1,1,0]")),
    );
    // Vertex 0 sums to 2, vertex 1 has a negative weight, vertex 2 is fine.
    let weights = g.floats(
        "VEC4",
        &[1., 1., 0., 0., 1.5, -0.5, 0., 0., 0.25, 0.75, 0., 0.],
        None,
    );
    let ibm = g.floats(
        "MAT4",
        &[
            Mat4::IDENTITY.to_cols_array(),
            Mat4::IDENTITY.to_cols_array(),
        ]
        .concat(),
        None,
    );
    // JOINTS_0 as unsigned shorts: (0, 1, 0, 0) for every vertex.
    let offset = g.bytes.len();
    g.bytes.extend(
        [0u16, 1, 0, 0]
            .repeat(3)
            .iter()
            .flat_map(|v| v.to_le_bytes()),
    );
    g.views.push(format!(
        r#"{{"buffer":0,"byteOffset":{offset},"byteLength":24}}"#
    ));
    g.accessors.push(format!(
        r#"{{"bufferView":{},"componentType":5123,"count":3,"type":"VEC4"}}"#,
        g.views.len() - 1
    ));
    let joints = g.accessors.len() - 1;
    let body = format!(
        r#""scene":0,"scenes":[{{"nodes":[0,1,2]}}],"nodes":[{{"mesh":0,"skin":0}},{{}},{{"translation":[1,0,0]}}],
"skins":[{{"joints":[1,2],"inverseBindMatrices":{ibm}}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{position},"JOINTS_0":{joints},"WEIGHTS_0":{weights}}}}}]}}],"#
    );
    let options = LoadOptions {
        flat_normals: false,
        ..LoadOptions::default()
    };
    let scene = Scene::from_slice(&g.file(&body), None, &options).unwrap();
    let w = &scene.meshes[0].primitives[0].weights;
    assert_eq!(w[0].to_array(), [0.5, 0.5, 0.0, 0.0]);
    assert_eq!(w[1].to_array(), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(w[2].to_array(), [0.25, 0.75, 0.0, 0.0]);
    assert!(
        scene
            .warnings
            .iter()
            .any(|m| m.contains("2 vertices' skin weights did not sum to 1")),
        "{:?}",
        scene.warnings
    );
    // Joint 1 (node 2) is one to the right: vertex 0, half on it, moves half of that.
    let posed = scene.posed(None, 0.0);
    let p = posed.meshes[posed.nodes[0].mesh.unwrap()].primitives[0].positions[0];
    assert!((p - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6, "{p}");
}

#[test]
fn every_valid_corpus_file_and_asset_poses_at_any_time() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut files: Vec<_> = std::fs::read_dir(&corpus)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("valid_")
        })
        .collect();
    files.extend(["Fox/Fox.glb", "SimpleSkin/SimpleSkin.gltf", "Box/Box.glb"].map(asset));
    for file in files {
        let Ok(scene) = Scene::load(&file, &LoadOptions::default()) else {
            continue; // some need their folder's files; corpus.rs checks every one loads
        };
        for a in 0..scene.animations.len() {
            let end = scene.animations[a].duration();
            for t in [-1.0, 0.0, end * 0.5, end, end + 2.0, f32::NAN] {
                let posed = scene.posed(Some(a), t);
                assert!(
                    !posed.bounds.size().is_nan(),
                    "{}: bounds at {t}",
                    file.display()
                );
            }
        }
        scene.posed(None, 0.0);
    }
}
