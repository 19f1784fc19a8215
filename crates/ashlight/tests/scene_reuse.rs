//! A renderer uploads a scene once and renders it again and again (a host's or the viewer's
//! frames, the CLI's several cameras), and uploads again the moment anything it uploaded
//! changes; it draws shadow maps once while the scene and its lights stay, and again the
//! moment either changes (lavapipe, validation on).

use ashlight::{builtin, load_scene, Readback, RenderOptions, RenderOutput, Renderer};
use ashlight_device::{Context, ContextDesc, ValidationCounters};
use ashlight_passes::LightKind;
use glam::Mat4;
use std::path::Path;
use std::sync::Arc;

fn pixels(out: &RenderOutput) -> &[[u8; 4]] {
    out.ldr8.as_deref().expect("an 8-bit image")
}

/// A renderer on a validated test context, with the context's message counters.
fn renderer() -> (Renderer, Arc<ValidationCounters>) {
    let ctx = Context::new(ContextDesc::for_tests()).expect("a Vulkan device");
    let counters = ctx.validation();
    (Renderer::with_context(ctx).unwrap(), counters)
}

/// 64×64, the defaults otherwise.
fn small() -> RenderOptions {
    RenderOptions {
        width: 64,
        height: 64,
        ..Default::default()
    }
}

fn differing(a: &RenderOutput, b: &RenderOutput) -> usize {
    pixels(a)
        .iter()
        .zip(pixels(b))
        .filter(|(x, y)| x != y)
        .count()
}

#[test]
fn an_unchanged_scene_is_uploaded_once_and_any_change_uploads_it_again() {
    let (mut renderer, counters) = renderer();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/Fox/Fox.glb");
    let mut scene = load_scene(&file).unwrap();
    let options = small();
    let mut render = |scene: &ashlight::RenderScene, options: &RenderOptions| {
        renderer.render(scene, options, Readback::Ldr8).unwrap()
    };

    let first = render(&scene, &options);
    assert!(!first.timings.scene_reused, "nothing was uploaded before");
    let again = render(&scene, &options);
    assert!(
        again.timings.scene_reused,
        "the same scene is uploaded again"
    );
    assert_eq!(again.timings.upload_ms, 0.0);
    assert_eq!(
        differing(&first, &again),
        0,
        "the reused upload renders the same image"
    );

    // What only the frame uses (the camera) changes the image, not the upload.
    let turned = RenderOptions {
        camera: ashlight::CameraOptions {
            azimuth_deg: Some(60.0),
            ..Default::default()
        },
        ..options.clone()
    };
    let orbit = render(&scene, &turned);
    assert!(orbit.timings.scene_reused);
    assert!(differing(&first, &orbit) > 100, "the camera moved");

    // A changed texel, in a copy of the image the scene shares: uploaded again.
    let texture = &mut scene.textures[0];
    let image = Arc::make_mut(&mut texture.image);
    for p in image.pixels.chunks_exact_mut(4) {
        p[0] = 255 - p[0];
    }
    let recoloured = render(&scene, &options);
    assert!(!recoloured.timings.scene_reused, "a texture changed");
    assert!(
        differing(&first, &recoloured) > 100,
        "the new texture is used"
    );
    assert!(render(&scene, &options).timings.scene_reused);

    // A moved object: uploaded again.
    scene.objects[0].world *= Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let rotated = render(&scene, &options);
    assert!(!rotated.timings.scene_reused, "an object moved");
    assert!(
        differing(&recoloured, &rotated) > 100,
        "the object is drawn where it is now"
    );

    // Options the upload depends on (the geometry textures of deferred MSAA shading).
    let msaa = RenderOptions {
        msaa: 4,
        ..options.clone()
    };
    let multisampled = render(&scene, &msaa);
    assert!(
        !multisampled.timings.scene_reused,
        "MSAA uploads the deferred geometry"
    );
    assert!(render(&scene, &msaa).timings.scene_reused);

    // A released upload is made again.
    renderer.release_scene();
    let fresh = renderer.render(&scene, &msaa, Readback::Ldr8).unwrap();
    assert!(!fresh.timings.scene_reused, "released");
    assert_eq!(differing(&multisampled, &fresh), 0);

    drop(renderer);
    assert_eq!(counters.errors(), 0, "{:?}", counters.messages());
}

/// How many shadow-map passes the render ran.
fn shadow_passes(out: &RenderOutput) -> usize {
    let passes = &out.timings.passes;
    passes
        .iter()
        .filter(|(name, ..)| name.starts_with("shadow map"))
        .count()
}

#[test]
fn shadow_maps_are_drawn_again_only_when_the_scene_or_a_light_changes() {
    let (mut renderer, counters) = renderer();
    // A point light over a plate over the ground: six cube faces, a shadow on the ground.
    let mut scene = builtin::load("shadows-map").unwrap();
    let options = small();
    let mut render = |scene: &ashlight::RenderScene, options: &RenderOptions| {
        renderer.render(scene, options, Readback::Ldr8).unwrap()
    };

    let drawn = render(&scene, &options);
    assert_eq!(shadow_passes(&drawn), 6, "a cube map: six faces");
    let kept = render(&scene, &options);
    assert_eq!(
        shadow_passes(&kept),
        0,
        "nothing changed: the maps are kept"
    );
    assert_eq!(
        differing(&drawn, &kept),
        0,
        "kept maps shadow as drawn ones"
    );

    // The camera and the light's colour leave the maps as they are.
    let brighter = RenderOptions {
        light_scale: 1.5,
        camera: ashlight::CameraOptions {
            azimuth_deg: Some(30.0),
            ..Default::default()
        },
        ..options.clone()
    };
    let moved_camera = render(&scene, &brighter);
    assert_eq!(shadow_passes(&moved_camera), 0);
    assert!(differing(&drawn, &moved_camera) > 100);

    // A moved light draws them again, and the shadow moves with it.
    let LightKind::Point { position } = &mut scene.lights[0].kind else {
        panic!("shadows-map has a point light");
    };
    position.x += 1.5;
    let moved_light = render(&scene, &options);
    assert_eq!(shadow_passes(&moved_light), 6, "the light moved");
    // The next render keeps the new maps and must give the image drawing them gave.
    let again = render(&scene, &options);
    assert_eq!(shadow_passes(&again), 0);
    assert_eq!(differing(&moved_light, &again), 0);
    assert!(differing(&drawn, &moved_light) > 20, "the shadow moved");

    // A moved caster: a new upload, new maps.
    scene.objects[1].world = Mat4::from_translation(glam::Vec3::new(-1.0, 2.0, 0.0));
    let moved_caster = render(&scene, &options);
    assert!(!moved_caster.timings.scene_reused);
    assert_eq!(shadow_passes(&moved_caster), 6, "the caster moved");
    assert!(
        differing(&moved_light, &moved_caster) > 20,
        "its shadow moved"
    );

    // The map size: new images.
    let finer = RenderOptions {
        shadow_map_size: 512,
        ..options.clone()
    };
    assert_eq!(shadow_passes(&render(&scene, &finer)), 6);
    assert_eq!(shadow_passes(&render(&scene, &finer)), 0);

    drop(renderer);
    assert_eq!(counters.errors(), 0, "{:?}", counters.messages());
}
