//! Long runs stay flat: a renderer that draws frame after frame — owned device or embedded in
//! a host (both synchronisation modes), a static scene or one whose light and camera move
//! every frame (shadow maps redrawn), MSAA forward and deferred, with and without an
//! environment map, every lighting model and shading mode, tone maps, supersampling and
//! AOVs — holds, after a warm-up of 50 frames, no more live Vulkan objects and device memory
//! 500 frames later, and its process at most 2 MiB more resident memory (lavapipe,
//! validation on). A loop that keeps one buffer a frame fails the same check.
//!
//! Each scenario runs in a process of its own (`alone`): it measures the whole process's
//! resident memory.

use ashlight::device::{vk, Access, Context, ContextDesc, Requirements};
use ashlight::{
    builtin, Aov, HostTarget, MsaaShading, PhongMode, Readback, RenderOptions, RenderScene,
    Renderer, ShadingModel, ShadowMode, Tonemap,
};
use ashlight_passes::{LightDesc, LightKind};
use ashlight_testkit::test_host::TestHost;
use glam::Vec3;
use std::path::Path;

#[path = "support/steady.rs"]
mod steady;

use steady::MEASURED;

const _: () = assert!(MEASURED.is_multiple_of(PERIOD));

/// Set in the child process that runs one scenario.
const SCENARIO: &str = "ASHLIGHT_STEADY_SCENARIO";

/// Runs the test `name`'s scenario in a process of its own (this binary again, filtered to
/// that test): each measures its process's resident memory, which the threads, arenas and
/// freed memory of the tests before it would blur. In the child, runs `scenario`; in the
/// parent, returns what the child printed and whether it succeeded.
fn alone(name: &str, scenario: impl FnOnce()) -> Option<(bool, String)> {
    if std::env::var_os(SCENARIO).is_some() {
        scenario();
        return None;
    }
    let exe = std::env::current_exe().expect("the test binary");
    let out = std::process::Command::new(exe)
        .args([name, "--exact", "--nocapture", "--test-threads=1"])
        .env(SCENARIO, name)
        .output()
        .expect("the test binary runs again");
    let printed = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprint!("{printed}");
    Some((out.status.success(), printed))
}

/// [`alone`], failing the test when the scenario failed.
fn steady_alone(name: &str, scenario: impl FnOnce()) {
    if let Some((passed, printed)) = alone(name, scenario) {
        assert!(passed, "{name} failed in its own process:\n{printed}");
    }
}

/// [`steady::assert_steady`] of `renderer`'s context.
fn assert_steady(what: &str, renderer: &mut Renderer, mut frame: impl FnMut(&mut Renderer, u64)) {
    let ctx = renderer.context().clone();
    steady::assert_steady(what, &ctx, |i| frame(renderer, i));
}

/// A renderer on a validated test context of its own.
fn owned_renderer() -> Renderer {
    let ctx = Context::new(ContextDesc::for_tests()).expect("a Vulkan device");
    Renderer::with_context(ctx).unwrap()
}

fn small() -> RenderOptions {
    RenderOptions {
        width: 48,
        height: 48,
        ..RenderOptions::default()
    }
}

fn assert_clean(renderer: &Renderer) {
    renderer.context().validation().assert_clean();
}

#[test]
fn rendering_one_scene_frame_after_frame_holds_steady() {
    steady_alone("rendering_one_scene_frame_after_frame_holds_steady", || {
        let mut renderer = owned_renderer();
        // Gouraud shading lights every vertex: the shader Mesa 22.3 recompiled at every bind.
        let scene = builtin::load("teapot-gouraud-specular").unwrap();
        let options = small();
        assert_steady("a static scene", &mut renderer, |r, _| {
            r.render(&scene, &options, Readback::Ldr8).unwrap();
        });
        assert_clean(&renderer);
    });
}

#[test]
fn a_walking_fox_reposed_every_frame_holds_steady() {
    steady_alone("a_walking_fox_reposed_every_frame_holds_steady", || {
        let mut renderer = owned_renderer();
        let fox = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/Fox/Fox.glb");
        let animated = ashlight::AnimatedScene::load(&fox, &Default::default()).unwrap();
        let walk = animated.scene.find_animation("Walk");
        let duration = animated.scene.animations[1].duration();
        let options = small();
        // The skinning pass poses the fox anew each frame; the shadow maps follow.
        assert_steady("a walking fox", &mut renderer, |r, i| {
            let time = (i % PERIOD) as f32 / PERIOD as f32 * duration;
            r.render(&animated.at(walk, time), &options, Readback::Ldr8)
                .unwrap();
        });
        assert_clean(&renderer);
    });
}

/// The motions repeat every this many frames, a divisor of [`MEASURED`]: both measurements
/// see the same phase (which transients a frame needs depends on where things are).
const PERIOD: u64 = 100;

/// Frame `i`'s place in the motions' period, in radians.
fn phase(i: u64) -> f32 {
    (i % PERIOD) as f32 / PERIOD as f32 * std::f32::consts::TAU
}

/// `scene` with its first light moved around its position by frame `i`.
fn light_moved(scene: &RenderScene, i: u64) -> RenderScene {
    let mut moved = scene.clone();
    let angle = phase(i);
    let offset = Vec3::new(angle.cos(), 0.0, angle.sin()) * 0.3;
    let light = moved.lights.first_mut().expect("the scene has a light");
    light.kind = match light.kind {
        LightKind::Point { position } => LightKind::Point {
            position: position + offset,
        },
        LightKind::Spot {
            position,
            axis,
            cutoff,
            exponent,
        } => LightKind::Spot {
            position: position + offset,
            axis,
            cutoff,
            exponent,
        },
        LightKind::Directional { direction } => LightKind::Directional {
            direction: direction + offset,
        },
    };
    moved
}

#[test]
fn a_moving_light_and_camera_redraw_the_shadow_maps_and_hold_steady() {
    steady_alone(
        "a_moving_light_and_camera_redraw_the_shadow_maps_and_hold_steady",
        || {
            let mut renderer = owned_renderer();
            let scene = builtin::load("shadows-map").unwrap();
            assert_steady(
                "a moving light and camera, shadow maps and planar shadows",
                &mut renderer,
                |renderer, i| {
                    let mut options = small();
                    options.shadows = Some(ShadowMode::Both);
                    options.camera.azimuth_deg = Some(phase(i).to_degrees());
                    let out = renderer
                        .render(&light_moved(&scene, i), &options, Readback::Ldr8)
                        .unwrap();
                    let shadow_passes = out
                        .timings
                        .passes
                        .iter()
                        .filter(|(name, ..)| name.starts_with("shadow map"))
                        .count();
                    assert_eq!(
                        shadow_passes, 6,
                        "frame {i} moved the light: its cube shadow map is drawn again"
                    );
                },
            );
            assert_clean(&renderer);
        },
    );
}

#[test]
fn msaa_forward_and_deferred_with_and_without_an_environment_hold_steady() {
    steady_alone(
        "msaa_forward_and_deferred_with_and_without_an_environment_hold_steady",
        || {
            let mut renderer = owned_renderer();
            let scene = builtin::load("torus-textured").unwrap();
            let hdri = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../tests/assets/environment/spiaggia_di_mondello_1k.hdr");
            // Four settings in turn, every frame another. (Deferred shading needs a transparent
            // background where an environment would be drawn behind the scene.)
            let settings = [
                (MsaaShading::Forward, None),
                (MsaaShading::Deferred, None),
                (MsaaShading::Deferred, Some(hdri.clone())),
                (MsaaShading::Forward, Some(hdri)),
            ];
            assert_steady(
                "MSAA forward and deferred, with and without an environment",
                &mut renderer,
                |renderer, i| {
                    let (shading, hdri) = &settings[i as usize % settings.len()];
                    let deferred = *shading == MsaaShading::Deferred;
                    let options = RenderOptions {
                        msaa: 4,
                        msaa_shading: *shading,
                        hdri: hdri.clone(),
                        transparent: deferred && hdri.is_some(),
                        ..small()
                    };
                    let out = renderer.render(&scene, &options, Readback::Ldr8).unwrap();
                    let shaded_deferred = out
                        .timings
                        .passes
                        .iter()
                        .any(|(name, ..)| name.starts_with("deferred shading"));
                    assert_eq!(shaded_deferred, deferred, "frame {i}: {options:?}");
                },
            );
            assert_clean(&renderer);
        },
    );
}

#[test]
fn every_lighting_model_mode_and_output_holds_steady() {
    steady_alone("every_lighting_model_mode_and_output_holds_steady", || {
        let mut renderer = owned_renderer();
        // Cook-Torrance tori under five lights, and an attenuated spot light.
        let mut scene = builtin::load("tori").unwrap();
        let mut spot = LightDesc::new(
            LightKind::Spot {
                position: Vec3::new(0.0, 3.0, 3.0),
                axis: Vec3::new(0.0, -1.0, -1.0).normalize(),
                cutoff: 30f32.to_radians(),
                exponent: 4.0,
            },
            Vec3::splat(0.5),
        );
        spot.attenuation = Some(Vec3::new(1.0, 0.1, 0.01));
        scene.lights.push(spot);
        let gouraud = (Some(ShadingModel::Phong), Some(PhongMode::Gouraud));
        let flat = (Some(ShadingModel::Phong), Some(PhongMode::Flat));
        // Five settings in turn (a divisor of the measured frames), every frame another.
        let variants: [RenderOptions; 5] = [
            RenderOptions {
                tonemap: Tonemap::Aces,
                aovs: vec![Aov::Depth, Aov::Normal, Aov::Albedo, Aov::Instance],
                ..small()
            },
            RenderOptions {
                shading: gouraud.0,
                phong_mode: gouraud.1,
                tonemap: Tonemap::Reinhard,
                ..small()
            },
            RenderOptions {
                shading: flat.0,
                phong_mode: flat.1,
                transparent: true,
                tonemap: Tonemap::None,
                ..small()
            },
            RenderOptions {
                shading: Some(ShadingModel::Gltf),
                ssaa: 2,
                ..small()
            },
            RenderOptions {
                shading: Some(ShadingModel::Phong),
                wireframe: Some(true),
                ..small()
            },
        ];
        assert_steady(
            "every lighting model, shading mode, tone map, supersampling and AOVs",
            &mut renderer,
            |renderer, i| {
                let options = &variants[i as usize % variants.len()];
                renderer.render(&scene, options, Readback::Ldr8).unwrap();
            },
        );
        assert_clean(&renderer);
    });
}

#[test]
fn a_loop_that_keeps_an_object_a_frame_fails_the_check() {
    let outcome = alone(
        "a_loop_that_keeps_an_object_a_frame_fails_the_check",
        || {
            let mut renderer = owned_renderer();
            let scene = builtin::load("teapot-unlit").unwrap();
            let mut kept = Vec::new();
            assert_steady("a leaking loop", &mut renderer, |renderer, _| {
                renderer.render(&scene, &small(), Readback::Ldr8).unwrap();
                let desc = ashlight::device::BufferDesc {
                    name: "leaked",
                    size: 256,
                    usage: vk::BufferUsageFlags::STORAGE_BUFFER,
                    location: ashlight::device::MemoryLocation::GpuOnly,
                };
                kept.push(ashlight::device::Buffer::new(renderer.context(), &desc).unwrap());
            });
        },
    );
    if let Some((passed, printed)) = outcome {
        assert!(
            !passed && printed.contains("frames later"),
            "a loop keeping a buffer a frame passed the check:\n{printed}"
        );
    }
}

/// A host with its own device and a 48×48 image, and ashlight embedded in it.
fn embedded() -> (TestHost, ashlight_testkit::test_host::HostImage, Renderer) {
    let requirements = Requirements::get();
    let host = TestHost::new(&requirements.renderer_extensions, None)
        .unwrap_or_else(|e| panic!("GPU tests need a Vulkan 1.3 device with validation: {e}"));
    let image = host
        .create_image(
            vk::Format::R8G8B8A8_UNORM,
            vk::Extent2D {
                width: 48,
                height: 48,
            },
            vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
        )
        .unwrap();
    // SAFETY: the host's handles are live and outlive the renderer (dropped first).
    let renderer = unsafe { Renderer::from_external(host.external()) }.unwrap();
    (host, image, renderer)
}

fn target(host: &TestHost, image: &ashlight_testkit::test_host::HostImage) -> HostTarget {
    HostTarget {
        image: image.image,
        view: image.view,
        format: image.format,
        extent: image.extent,
        before: Access::Nothing,
        after: Access::TransferRead,
        queue_family: host.queue_family,
    }
}

/// Drops the renderer, then checks the host's messages (leaks at device destruction too).
fn finish(host: TestHost, image: ashlight_testkit::test_host::HostImage, renderer: Renderer) {
    assert_clean(&renderer);
    drop(renderer);
    host.destroy_image(image);
    let messages = host.destroy();
    assert_eq!(messages.errors(), 0, "{:?}", messages.messages());
}

#[test]
fn a_host_recording_ashlight_into_its_command_buffers_holds_steady() {
    steady_alone(
        "a_host_recording_ashlight_into_its_command_buffers_holds_steady",
        || {
            let (host, image, mut renderer) = embedded();
            let scene = builtin::load("teapot-gouraud-specular").unwrap();
            let t = target(&host, &image);
            assert_steady("record_into", &mut renderer, |renderer, _| {
                let cmd = host.begin().unwrap();
                // SAFETY: `cmd` is the host's, recording; the image is the host's and unused
                // elsewhere; the host submits `cmd` once and releases the frame after its fence.
                let token = unsafe { renderer.record_into(cmd, &scene, &small(), &t) }.unwrap();
                host.submit_and_wait(cmd, &[], &[]).unwrap();
                renderer.frame_finished(token).unwrap();
            });
            finish(host, image, renderer);
        },
    );
}

#[test]
fn ashlight_submitting_into_a_hosts_images_holds_steady() {
    steady_alone(
        "ashlight_submitting_into_a_hosts_images_holds_steady",
        || {
            let (host, image, mut renderer) = embedded();
            let scene = builtin::load("teapot-gouraud-specular").unwrap();
            let t = target(&host, &image);
            assert_steady("submit_into", &mut renderer, |renderer, _| {
                // SAFETY: the image is the host's, unused elsewhere; no semaphores.
                let value =
                    unsafe { renderer.submit_into(&scene, &small(), &t, &[], &[]) }.unwrap();
                renderer.wait(value).unwrap();
            });
            finish(host, image, renderer);
        },
    );
}
