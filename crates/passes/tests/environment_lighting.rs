//! The environment in the lighting pass (lavapipe, validation on): a mirror sphere shows the
//! environment texel the CPU reflection vector points to; image-based lighting of a constant
//! environment matches the split-sum formula; the background is drawn; the precomputed maps
//! come from the cache the second time.

mod common;

use ashlight_device::testing::with_clean_context;
use ashlight_device::Context;
use ashlight_passes::textures::{
    CacheDir, CacheStatus, EnvironmentMaps, EnvironmentOptions, EnvironmentParams, EquirectImage,
};
use ashlight_passes::{
    Camera, LightingRenderer, LightingSettings, SceneObject, ShadingModel, Tonemap,
};
use ashlight_scene::{procedural, Material};
use glam::{Mat4, Vec3};
use std::sync::Arc;

const SIZE: u32 = 64;

/// A smooth equirectangular environment: colour varies with direction, never black.
fn gradient() -> EquirectImage {
    let (w, h) = (128u32, 64u32);
    let mut rgba = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (u, v) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            rgba.extend_from_slice(&[
                0.2 + 0.6 * u,
                0.2 + 0.6 * (1.0 - v),
                0.3 + 0.4 * (u * std::f32::consts::TAU).sin().abs(),
                1.0,
            ]);
        }
    }
    EquirectImage::from_rgba_f32(w, h, rgba, "gradient").unwrap()
}

fn maps(ctx: &Context, image: &EquirectImage, cache: &std::path::Path) -> Arc<EnvironmentMaps> {
    let options = EnvironmentOptions {
        params: EnvironmentParams::small(),
        cache: CacheDir::At(cache.to_owned()),
    };
    Arc::new(EnvironmentMaps::from_equirect(ctx, image, &options).unwrap())
}

/// Renders a unit sphere seen from +z (orthographic) with `material` and the environment.
fn render_sphere(
    ctx: &Context,
    env: Arc<EnvironmentMaps>,
    material: &Material,
    model: ShadingModel,
    background: bool,
) -> common::Rendered {
    let sphere = procedural::sphere(1.0, 256, 128);
    let objects = [SceneObject {
        primitive: &sphere,
        world: Mat4::IDENTITY,
        material,
        casts_shadows: false,
        planar_receiver: None,
        deformable: None,
    }];
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).orthographic(
        (-1.2, 1.2),
        (-1.2, 1.2),
        0.1,
        20.0,
    );
    let settings = LightingSettings {
        model,
        tonemap: Tonemap::None,
        global_ambient: Vec3::ZERO,
        ..Default::default()
    };
    common::render_with(
        ctx,
        &objects,
        &[],
        common::Frame {
            camera: &camera,
            lights: &[],
            settings: &settings,
            width: SIZE,
            height: SIZE,
        },
        |r: &mut LightingRenderer| r.set_environment(Some(env.clone()), 1.0, background),
    )
}

fn pixel_to_sphere(x: u32, y: u32) -> Option<(Vec3, Vec3)> {
    let px = -1.2 + 2.4 * (x as f32 + 0.5) / SIZE as f32;
    let py = 1.2 - 2.4 * (y as f32 + 0.5) / SIZE as f32;
    let r2 = px * px + py * py;
    (r2 < 0.8).then(|| {
        let p = Vec3::new(px, py, (1.0 - r2).sqrt());
        (p, p)
    })
}

#[test]
fn a_mirror_sphere_shows_the_environment_where_the_reflection_vector_points() {
    with_clean_context(|ctx| {
        let dir = tempfile_dir("mirror");
        let image = gradient();
        let env = maps(ctx, &image, &dir);
        let mut mirror = Material {
            double_sided: true,
            ..Material::default()
        };
        mirror.phong.ambient = Vec3::ZERO;
        mirror.phong.diffuse = Vec3::ZERO;
        mirror.phong.specular = Vec3::ZERO;
        mirror.mirror = Vec3::ONE;
        let r = render_sphere(ctx, env, &mirror, ShadingModel::Phong, true);
        r.save("mirror_sphere");
        let mut checked = 0;
        let mut worst = 0.0f32;
        for y in (0..SIZE).step_by(3) {
            for x in (0..SIZE).step_by(3) {
                let Some((_, n)) = pixel_to_sphere(x, y) else {
                    continue;
                };
                // An orthographic camera looking down −z: the viewer at infinity, v = +z at
                // every pixel (docs/equations.md S3.1), r = 2(v·n)n − v.
                let v = Vec3::Z;
                let refl = 2.0 * v.dot(n) * n - v;
                let want = image.radiance(refl);
                let got = r.hdr_at(x, y);
                let err = (0..3).map(|c| (got[c] - want[c]).abs()).fold(0.0, f32::max);
                worst = worst.max(err);
                checked += 1;
            }
        }
        println!("mirror sphere: {checked} pixels, worst error {worst}");
        assert!(checked > 100);
        // The cube conversion filters the equirect once more; the gradient is smooth.
        assert!(worst < 0.03, "worst {worst}");
        // The background shows the environment along the view axis (−z).
        let back = r.hdr_at(1, 1);
        let want = image.radiance(Vec3::NEG_Z);
        assert!(
            (0..3).all(|c| (back[c] - want[c]).abs() < 0.03),
            "background {back:?} vs {want}"
        );
    });
}

#[test]
fn image_based_lighting_of_a_constant_environment_matches_the_split_sum() {
    with_clean_context(|ctx| {
        let dir = tempfile_dir("ibl");
        let constant =
            EquirectImage::from_rgba_f32(16, 8, [0.5f32, 0.5, 0.5, 1.0].repeat(128), "grey")
                .unwrap();
        let env = maps(ctx, &constant, &dir);
        let lut = env.brdf_lut_texels(ctx).unwrap();
        let size = env.params().brdf_lut_size as usize;
        let mut m = Material {
            double_sided: true,
            ..Material::default()
        };
        m.base_color_factor = glam::Vec4::new(0.8, 0.6, 0.4, 1.0);
        m.metallic_factor = 0.0;
        m.roughness_factor = 1.0;
        m.phong.emissive = Vec3::ZERO;
        let r = render_sphere(ctx, env, &m, ShadingModel::Gltf, false);
        // The sphere's centre faces the viewer: n·v = 1, roughness 1 → the table's last row,
        // last column. E/π of a constant environment is the constant itself.
        let [a, b] = lut[(size - 1) * size + size - 1];
        let got = r.hdr_at(SIZE / 2, SIZE / 2);
        for (c, base) in [0.8f32, 0.6, 0.4].iter().enumerate() {
            let want = base * 0.5 + 0.5 * (0.04 * a + b);
            assert!(
                (got[c] - want).abs() < 0.02,
                "channel {c}: {} vs {want}",
                got[c]
            );
        }
        // No background: outside the sphere stays the clear colour.
        assert_eq!(r.ldr_at(0, 0)[..3], [0, 0, 0]);
    });
}

#[test]
fn the_second_load_of_an_environment_comes_from_the_cache() {
    with_clean_context(|ctx| {
        let dir = tempfile_dir("cache");
        let image = gradient();
        let first = maps(ctx, &image, &dir);
        assert!(
            matches!(first.stats().cache, CacheStatus::Miss),
            "{:?}",
            first.stats().cache
        );
        assert!(first.stats().compute_dispatches > 0);
        let second = maps(ctx, &image, &dir);
        assert!(
            matches!(second.stats().cache, CacheStatus::Hit),
            "{:?}",
            second.stats().cache
        );
        assert_eq!(second.stats().compute_dispatches, 0, "no compute pass ran");
        // The cached maps light a frame like the computed ones.
        let mut mirror = Material {
            double_sided: true,
            ..Material::default()
        };
        mirror.phong.diffuse = Vec3::ZERO;
        mirror.phong.ambient = Vec3::ZERO;
        mirror.phong.specular = Vec3::ZERO;
        mirror.mirror = Vec3::ONE;
        let a = render_sphere(ctx, first, &mirror, ShadingModel::Phong, false);
        let b = render_sphere(ctx, second, &mirror, ShadingModel::Phong, false);
        assert_eq!(a.ldr, b.ldr);
    });
}

fn tempfile_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlight-env-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
