//! The debug-normals pass on lavapipe (validation on): a tessellated unit sphere under an
//! orthographic camera, every pixel's colour against the sphere's analytic view-space
//! normal `0.5 · n + 0.5`, from two camera placements (the encoding is in view space, so
//! both images are the same).

use ash::vk;
use ashlight_device::testing::with_clean_context;
use ashlight_device::{Access, FrameRing};
use ashlight_graph::{Executor, Graph};
use ashlight_passes::{Camera, GpuScene, LightingRenderer, LightingSettings, SceneObject};
use ashlight_scene::{procedural, Material};
use glam::{Mat4, Vec3};

const SIZE: u32 = 64;
/// Half the width of the view: the unit sphere fills most of it.
const HALF: f32 = 1.25;

/// Renders the unit sphere's debug normals from `eye` (looking at the origin).
fn render_normals(ctx: &ashlight_device::Context, eye: Vec3, up: Vec3) -> Vec<[u8; 4]> {
    let sphere = procedural::sphere(1.0, 256, 128);
    let material = Material::default();
    let objects = [SceneObject {
        primitive: &sphere,
        world: Mat4::IDENTITY,
        material: &material,
        casts_shadows: false,
        planar_receiver: None,
        deformable: None,
    }];
    let scene = GpuScene::upload(ctx, &objects, &[]).expect("upload");
    let camera =
        Camera::look_at(eye, Vec3::ZERO, up).orthographic((-HALF, HALF), (-HALF, HALF), 0.1, 20.0);
    let mut renderer = LightingRenderer::new(ctx, 1).expect("renderer");
    renderer.prepare_debug_normals().expect("pipeline");
    let extent = vk::Extent2D {
        width: SIZE,
        height: SIZE,
    };
    let settings = LightingSettings::default();
    let frame = renderer
        .prepare_frame(0, extent, &scene, &camera, &[], &settings)
        .expect("prepare");
    let mut ring = FrameRing::new(ctx, 1).expect("ring");
    let mut executor = Executor::new(ctx, 1);
    let cmd = ring.begin().expect("begin");
    let mut graph = Graph::new();
    let normals = renderer.add_debug_normals(&mut graph, &frame, &scene);
    graph.export(normals, Access::TransferRead);
    let outputs = executor
        .execute(graph.compile().expect("compile"), cmd, 0)
        .expect("execute");
    ring.end(&[], &[]).expect("submit");
    ring.wait_all().expect("wait");
    let image = outputs.image(normals).expect("exported");
    let read = ctx
        .read_image(&image, Access::TransferRead, 0, 0)
        .expect("read");
    (0..SIZE * SIZE)
        .map(|i| read.rgba8(i % SIZE, i / SIZE))
        .collect()
}

/// The view-space point of the sphere under pixel (x, y)'s centre: (u, v) in the view
/// plane, top row first.
fn view_plane(x: u32, y: u32) -> (f32, f32) {
    let to_view = |p: u32| (p as f32 + 0.5) / SIZE as f32 * 2.0 * HALF - HALF;
    (to_view(x), -to_view(y))
}

/// Every pixel well inside the silhouette shows the analytic normal to within 3/255 (the
/// tessellation's interpolated normals); every pixel well outside is clear.
fn check(pixels: &[[u8; 4]], what: &str) {
    let (mut inside, mut outside) = (0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let got = pixels[(y * SIZE + x) as usize];
            let (u, v) = view_plane(x, y);
            let r2 = u * u + v * v;
            if r2 < 0.95 * 0.95 {
                let n = Vec3::new(u, v, (1.0 - r2).sqrt());
                let want = (n * 0.5 + 0.5) * 255.0;
                for (c, w) in want.to_array().iter().enumerate() {
                    let off = (got[c] as f32 - w).abs();
                    assert!(
                        off <= 3.0,
                        "{what}: ({x}, {y}) channel {c}: {got:?}, want {want}"
                    );
                }
                assert_eq!(got[3], 255, "{what}: ({x}, {y}) alpha");
                inside += 1;
            } else if r2 > 1.05 * 1.05 {
                assert_eq!(got, [0; 4], "{what}: ({x}, {y}) is background");
                outside += 1;
            }
        }
    }
    assert!(
        inside > 1800 && outside > 1700,
        "{what}: {inside} inside, {outside} outside"
    );
}

#[test]
fn every_pixel_shows_the_view_space_normal_of_the_sphere() {
    with_clean_context(|ctx| {
        check(
            &render_normals(ctx, Vec3::new(0.0, 0.0, 5.0), Vec3::Y),
            "from +z",
        );
        // From +x with +z up: the world's axes differ, the view-space normals do not.
        check(
            &render_normals(ctx, Vec3::new(5.0, 0.0, 0.0), Vec3::Z),
            "from +x",
        );
    });
}
