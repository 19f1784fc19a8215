//! Animated glTF scenes rendered frame after frame (lavapipe, validation on): the frames of
//! one animation share one upload — only the deformation pass and the uniforms change — and
//! each looks as the CPU-posed scene does (docs/animation.md §6–§7).

use ashlight::device::{Context, ContextDesc};
use ashlight::{AnimatedScene, Readback, RenderOptions, RenderScene, Renderer};
use std::path::Path;

fn fox() -> AnimatedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/Fox/Fox.glb");
    AnimatedScene::load(&path, &Default::default()).unwrap()
}

/// Without shadow maps: they are fitted to the scene's bounds, which differ between the
/// two scenes compared (every pose's, and this pose's).
fn options() -> RenderOptions {
    RenderOptions {
        width: 96,
        height: 96,
        shadows: Some(ashlight::ShadowMode::Off),
        ..RenderOptions::default()
    }
}

/// [`options`] with the camera `out` was rendered with: the same view of another scene,
/// whatever its bounds.
fn framed_as(out: &ashlight::RenderOutput) -> RenderOptions {
    let mut camera = options();
    let world_from_camera = ashlight::camera::world_from_camera(&out.camera);
    camera.camera.position = Some(out.camera.eye);
    camera.camera.target = Some(world_from_camera.transform_point3(glam::Vec3::NEG_Z));
    camera.camera.up = Some(ashlight::UpAxis(
        world_from_camera.transform_vector3(glam::Vec3::Y),
    ));
    camera.camera.fov_deg = out.camera.fov_y.map(f32::to_degrees);
    camera
}

/// The largest channel difference between two images, and how many pixels differ at all.
fn difference(a: &[[u8; 4]], b: &[[u8; 4]]) -> (u8, usize) {
    let mut worst = 0;
    let mut differing = 0;
    for (p, q) in a.iter().zip(b) {
        let d = p
            .iter()
            .zip(q)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        worst = worst.max(d);
        differing += usize::from(d > 0);
    }
    (worst, differing)
}

#[test]
fn frames_of_one_animation_share_one_upload_and_match_the_cpu_pose() {
    let ctx = Context::new(ContextDesc::for_tests()).expect("a Vulkan device");
    let mut gpu = Renderer::with_context(ctx.clone()).unwrap();
    let mut cpu = Renderer::with_context(ctx.clone()).unwrap();
    let animated = fox();
    let walk = animated.scene.find_animation("Walk");
    let mut previous: Option<Vec<[u8; 4]>> = None;
    for (n, time) in [0.0f32, 0.15, 0.3, 0.45, 0.6].into_iter().enumerate() {
        let scene = animated.at(walk, time);
        assert!(scene.objects.iter().any(|o| o.deforming.is_some()));
        let out = gpu.render(&scene, &options(), Readback::Ldr8).unwrap();
        assert_eq!(
            out.timings.scene_reused,
            n > 0,
            "frame {n}: reused the upload"
        );
        let image = out.ldr8.clone().unwrap();
        // The same moment skinned on the CPU and drawn as a static scene, framed alike.
        let mut posed = RenderScene::from_gltf(&animated.scene.posed(walk, time), "fox");
        for (o, g) in posed.objects.iter_mut().zip(&scene.objects) {
            o.planar_receiver = g.planar_receiver;
        }
        let camera = framed_as(&out);
        let ref_out = cpu.render(&posed, &camera, Readback::Ldr8).unwrap();
        let reference = ref_out.ldr8.unwrap();
        // Vertices a few ulps apart (GPU and CPU arithmetic) flip single pixels on edges:
        // at most half a percent of them may differ, by any amount.
        let (worst, differing) = difference(&image, &reference);
        assert!(
            differing * 200 < image.len(),
            "frame {n}: {differing} pixels differ, by up to {worst}"
        );
        if let Some(p) = &previous {
            let (_, moved) = difference(p, &image);
            assert!(
                moved > 20,
                "frame {n} looks like the one before ({moved} pixels differ)"
            );
        }
        previous = Some(image);
    }
    ctx.validation().assert_clean();
}

#[test]
fn a_host_poses_a_playing_scene_by_the_time_in_its_options() {
    let ctx = Context::new(ContextDesc::for_tests()).expect("a Vulkan device");
    let mut renderer = Renderer::with_context(ctx.clone()).unwrap();
    let animated = std::sync::Arc::new(fox());
    let run = animated.scene.find_animation("Run");
    let playing = animated.playing(run);
    for (n, time) in [0.2f32, 0.7].into_iter().enumerate() {
        let timed = RenderOptions {
            time: Some(time),
            ..options()
        };
        let out = renderer.render(&playing, &timed, Readback::Ldr8).unwrap();
        assert_eq!(
            out.timings.scene_reused,
            n > 0,
            "the second moment reuses the upload"
        );
        let at = renderer
            .render(&animated.at(run, time), &options(), Readback::Ldr8)
            .unwrap();
        assert!(
            out.ldr8 == at.ldr8,
            "the moment {time} s drawn by its time and by at()"
        );
    }
    let bad = RenderOptions {
        time: Some(f32::NAN),
        ..options()
    };
    assert!(renderer.render(&playing, &bad, Readback::Ldr8).is_err());
    ctx.validation().assert_clean();
}

/// SimpleSkin with a morph target on its mesh that the file weights 1 (moving every vertex
/// 0.3 along x) and no animation of the weights.
fn simple_skin_with_default_morph() -> AnimatedScene {
    use ashlight::scene::{MorphTarget, MorphTargets, NormalSource};
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/SimpleSkin/SimpleSkin.gltf");
    let mut scene = ashlight::scene::Scene::load(&path, &Default::default()).unwrap();
    let mesh = &mut scene.meshes[0];
    let prim = &mut mesh.primitives[0];
    let shift = glam::Vec3::new(0.3, 0.0, 0.0);
    prim.morph = Some(std::sync::Arc::new(MorphTargets {
        base_positions: prim.positions.clone(),
        base_normals: prim.normals.clone(),
        base_tangents: Vec::new(),
        targets: vec![MorphTarget {
            positions: vec![shift; prim.positions.len()],
            ..MorphTarget::default()
        }],
        normals: NormalSource::File,
    }));
    prim.positions.iter_mut().for_each(|p| *p += shift);
    prim.update_bounds();
    mesh.morph_weights = vec![1.0];
    AnimatedScene::new(scene, "simple skin".into())
}

#[test]
fn a_skinned_mesh_keeps_the_morph_weights_its_file_gives_it() {
    let animated = simple_skin_with_default_morph();
    let scene = animated.at(None, 0.0);
    let object = &scene.objects[0];
    assert!(object.deforming.is_some(), "skinned: posed by the GPU");
    assert!(
        object.primitive.morph.is_none(),
        "its vertices stay displaced as weighted"
    );
    let ctx = Context::new(ContextDesc::for_tests()).expect("a Vulkan device");
    let mut renderer = Renderer::with_context(ctx.clone()).unwrap();
    let out = renderer.render(&scene, &options(), Readback::Ldr8).unwrap();
    let camera = framed_as(&out);
    let cpu = RenderScene::from_gltf(&animated.scene.posed(None, 0.0), "cpu");
    let reference = renderer
        .render(&cpu, &camera, Readback::Ldr8)
        .unwrap()
        .ldr8
        .unwrap();
    let image = out.ldr8.unwrap();
    let (worst, differing) = difference(&image, &reference);
    assert!(
        differing * 200 < image.len(),
        "{differing} pixels differ, by up to {worst}"
    );
    ctx.validation().assert_clean();
}
