//! The deformation pass on lavapipe (validation on): skinned and morphed vertices written by
//! `shaders/deform.wgsl` equal the CPU reference (`ashlight_scene::animate`, docs/animation.md
//! §6–§7) within 1e-5 — a procedural primitive with two morph targets on three joints with
//! non-uniform scale and a mirror, SimpleSkin bent by its animation, and the Fox walking.

use ash::vk;
use ashlight_device::testing::with_clean_context;
use ashlight_device::{Access, Context, FrameRing};
use ashlight_graph::{Executor, Graph};
use ashlight_passes::{
    Camera, Deformable, GpuScene, LightingRenderer, LightingSettings, MeshVertex, ObjectPose,
    SceneObject,
};
use ashlight_scene::animate::{joint_matrices, skin_primitive, DeformExtent};
use ashlight_scene::{
    procedural, LoadOptions, Material, MorphTarget, MorphTargets, NormalSource, Primitive, Scene,
};
use glam::{Mat4, Quat, Vec3, Vec4};
use std::path::Path;
use std::sync::Arc;

/// One frame of `prim` posed by `pose` through the deformation pass (and a debug-normals
/// pass that draws it); returns the scene's vertex buffer.
fn deform_on_gpu(
    ctx: &Context,
    prim: &Primitive,
    joint_count: u32,
    pose: &ObjectPose,
) -> Vec<MeshVertex> {
    let material = Material::default();
    let deformable = Deformable {
        joint_count,
        extent: DeformExtent::of(prim, joint_count as usize)
            .bounds(&pose.joints, &[(-1.0, 1.0); 4]),
    };
    let objects = [SceneObject {
        primitive: prim,
        world: Mat4::IDENTITY,
        material: &material,
        casts_shadows: false,
        planar_receiver: None,
        deformable: Some(deformable),
    }];
    let scene = GpuScene::upload(ctx, &objects, &[]).expect("upload");
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).orthographic(
        (-3.0, 3.0),
        (-3.0, 3.0),
        0.1,
        20.0,
    );
    let mut renderer = LightingRenderer::new(ctx, 1).expect("renderer");
    renderer.prepare_debug_normals().expect("pipeline");
    let extent = vk::Extent2D {
        width: 32,
        height: 32,
    };
    let mut frame = renderer
        .prepare_frame(
            0,
            extent,
            &scene,
            &camera,
            &[],
            &LightingSettings::default(),
        )
        .expect("prepare");
    renderer
        .prepare_deformation(&mut frame, &scene, &[Some(pose)])
        .expect("pose");
    let mut ring = FrameRing::new(ctx, 1).expect("ring");
    let mut executor = Executor::new(ctx, 1);
    let cmd = ring.begin().expect("begin");
    let mut graph = Graph::new();
    let input = renderer.add_deformation(&mut graph, &frame, &scene);
    let normals = renderer.add_debug_normals(&mut graph, &frame, input);
    graph.export(normals, Access::TransferRead);
    executor
        .execute(graph.compile().expect("compile"), cmd, 0)
        .expect("execute");
    ring.end(&[], &[]).expect("submit");
    ring.wait_all().expect("wait");
    scene.read_vertices(ctx).expect("read back")
}

/// Every vertex's position, normal and tangent within 1e-5 of the CPU's.
fn assert_matches(gpu: &[MeshVertex], cpu: &Primitive, what: &str) {
    assert!(
        gpu.len() >= cpu.positions.len(),
        "{what}: {} vertices read back",
        gpu.len()
    );
    let mut worst = 0.0f32;
    for (i, p) in cpu.positions.iter().enumerate() {
        let g = &gpu[i];
        worst = worst.max((Vec3::from(g.position) - *p).abs().max_element());
        if let Some(n) = cpu.normals.get(i) {
            worst = worst.max((Vec3::from(g.normal) - *n).abs().max_element());
        }
        if let Some(t) = cpu.tangents.get(i) {
            worst = worst.max((Vec4::from(g.tangent) - *t).abs().max_element());
        }
    }
    assert!(
        worst < 1e-5,
        "{what}: the GPU is {worst} from the CPU reference"
    );
}

/// A sphere with tangents, two morph targets (a bulge and a shear, with normal and tangent
/// displacements) and three joints blended by height and angle.
fn rigged_sphere() -> Primitive {
    let mut prim = procedural::sphere(1.0, 24, 12);
    let n = prim.positions.len();
    prim.tangents = prim
        .normals
        .iter()
        .map(|nrm| {
            nrm.cross(Vec3::Y)
                .normalize_or(Vec3::X)
                .extend(if nrm.z > 0.0 { 1.0 } else { -1.0 })
        })
        .collect();
    let bulge = MorphTarget {
        positions: prim.normals.iter().map(|n| *n * 0.3).collect(),
        normals: prim
            .positions
            .iter()
            .map(|p| Vec3::new(0.1 * p.y, 0.0, 0.0))
            .collect(),
        tangents: vec![Vec3::new(0.0, 0.05, 0.0); n],
    };
    let shear = MorphTarget {
        positions: prim
            .positions
            .iter()
            .map(|p| Vec3::new(p.y * 0.5, 0.0, 0.0))
            .collect(),
        normals: Vec::new(),
        tangents: Vec::new(),
    };
    prim.morph = Some(Arc::new(MorphTargets {
        base_positions: prim.positions.clone(),
        base_normals: prim.normals.clone(),
        base_tangents: prim.tangents.clone(),
        targets: vec![bulge, shear],
        normals: NormalSource::File,
    }));
    prim.joints = vec![[0, 1, 2, 0]; n];
    prim.weights = prim
        .positions
        .iter()
        .map(|p| {
            let up = (p.y * 0.5 + 0.5).clamp(0.0, 1.0);
            let side = (p.x * 0.5 + 0.5).clamp(0.0, 1.0) * 0.3;
            Vec4::new((1.0 - up) * (1.0 - side), up * (1.0 - side), side, 0.0)
        })
        .collect();
    prim
}

#[test]
fn a_morphed_and_skinned_sphere_matches_the_cpu() {
    with_clean_context(|ctx| {
        let prim = rigged_sphere();
        let joints = vec![
            Mat4::IDENTITY,
            Mat4::from_scale_rotation_translation(
                Vec3::new(1.5, 0.7, 1.0),
                Quat::from_rotation_z(0.8),
                Vec3::new(0.2, 0.5, 0.0),
            ),
            // A mirror: the normals must still face out.
            Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * Mat4::from_rotation_y(0.4),
        ];
        let pose = ObjectPose {
            joints: joints.clone(),
            morph_weights: vec![0.6, -0.4],
        };
        let gpu = deform_on_gpu(ctx, &prim, 3, &pose);
        let cpu = skin_primitive(&prim.morphed(&pose.morph_weights), &joints);
        assert_matches(&gpu, &cpu, "sphere");
        // Every joint a mirror: every tangent's handedness flips.
        let mirrored = ObjectPose {
            joints: vec![Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)); 3],
            morph_weights: Vec::new(),
        };
        let gpu = deform_on_gpu(ctx, &prim, 3, &mirrored);
        let cpu = skin_primitive(&prim.morphed(&[]), &mirrored.joints);
        assert!(cpu
            .tangents
            .iter()
            .zip(&prim.tangents)
            .all(|(a, b)| a.w == -b.w));
        assert_matches(&gpu, &cpu, "mirrored sphere");
    });
}

fn asset(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/assets")
        .join(name)
}

/// `file`'s skinned primitive at `time` of animation `animation`, on the GPU and the CPU.
fn check_asset(ctx: &Context, file: &str, animation: usize, time: f32) {
    let scene = Scene::load(asset(file), &LoadOptions::default()).expect("load");
    let node = scene
        .nodes
        .iter()
        .position(|n| n.skin.is_some())
        .expect("a skinned node");
    let skin = &scene.skins[scene.nodes[node].skin.unwrap()];
    let prim = &scene.meshes[scene.nodes[node].mesh.unwrap()].primitives[0];
    let pose = scene.pose(animation, time);
    let joints = joint_matrices(skin, &pose.worlds, pose.worlds[node]);
    let object_pose = ObjectPose {
        joints: joints.clone(),
        morph_weights: Vec::new(),
    };
    let gpu = deform_on_gpu(ctx, prim, skin.joints.len() as u32, &object_pose);
    assert_matches(
        &gpu,
        &skin_primitive(prim, &joints),
        &format!("{file} at {time} s"),
    );
}

#[test]
fn simple_skin_and_the_fox_match_the_cpu() {
    with_clean_context(|ctx| {
        check_asset(ctx, "SimpleSkin/SimpleSkin.gltf", 0, 1.25);
        check_asset(ctx, "Fox/Fox.glb", 1, 0.3);
    });
}
