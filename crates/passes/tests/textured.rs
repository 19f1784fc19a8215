//! Textured materials through the lighting pass (lavapipe, validation on): sampled colours
//! and the sRGB decode, mip selection, normal maps against a CPU Lambert reference, bump
//! maps, alpha mask and back-to-front blending, and vertex colours.

mod common;

use ashlight_device::testing::with_clean_context;
use ashlight_passes::{
    Camera, LightDesc, LightKind, LightingSettings, SceneObject, ShadingModel, Tonemap,
};
use ashlight_scene::{
    procedural, AlphaMode, ColorSpace, Filter, Material, MipmapFilter, Sampler, Texture,
    TextureRef, Wrap,
};
use glam::{Mat4, Vec3, Vec4};

const SIZE: u32 = 64;

fn texture(
    width: u32,
    height: u32,
    pixels: Vec<u8>,
    color_space: ColorSpace,
    nearest: bool,
) -> Texture {
    let filter = if nearest {
        Filter::Nearest
    } else {
        Filter::Linear
    };
    Texture {
        sampler: Sampler {
            mag_filter: filter,
            min_filter: filter,
            mipmap_filter: if nearest {
                MipmapFilter::None
            } else {
                MipmapFilter::Linear
            },
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
        },
        ..Texture::from_rgba8("test", (width, height), pixels, color_space)
    }
}

fn texref(index: usize) -> Option<TextureRef> {
    Some(TextureRef {
        texture: index,
        tex_coord: 0,
        transform: None,
    })
}

/// A material that shows its colour texture exactly: emissive 1, nothing else lit.
fn unlit_textured(index: usize) -> Material {
    let mut m = Material {
        base_color_texture: texref(index),
        double_sided: true,
        ..Material::default()
    };
    m.phong.emissive = Vec3::ONE;
    m.phong.ambient = Vec3::ZERO;
    m.phong.diffuse = Vec3::ZERO;
    m.phong.specular = Vec3::ZERO;
    m
}

/// Looking straight down at the unit plane y = 0 ([−1, 1]²), orthographic, texture u along
/// +x and v along +z as the procedural plane maps them.
fn top_camera(half: f32) -> Camera {
    Camera::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, Vec3::NEG_Z).orthographic(
        (-half, half),
        (-half, half),
        0.1,
        20.0,
    )
}

/// `objects` with `textures`, unlit, seen from above by `top_camera(1.0)` at SIZE².
fn render_from_above(
    ctx: &ashlight_device::Context,
    objects: &[SceneObject<'_>],
    textures: &[ashlight_scene::Texture],
) -> common::Rendered {
    render_lit_from_above(ctx, objects, textures, &[], &settings())
}

/// [`render_from_above`] lit by `lights` with `settings`.
fn render_lit_from_above(
    ctx: &ashlight_device::Context,
    objects: &[SceneObject<'_>],
    textures: &[ashlight_scene::Texture],
    lights: &[LightDesc],
    settings: &LightingSettings,
) -> common::Rendered {
    let frame = common::Frame {
        camera: &top_camera(1.0),
        lights,
        settings,
        width: SIZE,
        height: SIZE,
    };
    common::render_textured(ctx, objects, textures, frame)
}

/// `primitive` with `material` where it stands, casting no shadow.
fn object<'a>(primitive: &'a ashlight_scene::Primitive, material: &'a Material) -> SceneObject<'a> {
    SceneObject {
        primitive,
        world: Mat4::IDENTITY,
        material,
        casts_shadows: false,
        planar_receiver: None,
        deformable: None,
    }
}

/// One white directional light shining along `direction`.
fn sun(direction: Vec3) -> [LightDesc; 1] {
    [LightDesc::new(
        LightKind::Directional { direction },
        Vec3::ONE,
    )]
}

fn settings() -> LightingSettings {
    LightingSettings {
        tonemap: Tonemap::None,
        global_ambient: Vec3::ZERO,
        background: [0.0, 0.0, 0.0, 1.0],
        ..Default::default()
    }
}

fn srgb_to_linear(u: u8) -> f32 {
    let c = u as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn a_checkerboard_reads_back_exactly_and_srgb_texels_are_decoded() {
    with_clean_context(|ctx| {
        // 4×4 checker: texels alternate mid-grey sRGB 128 and a colour.
        let colour = [200u8, 60, 20, 255];
        let grey = [128u8, 128, 128, 255];
        let pixels: Vec<u8> = (0..16)
            .flat_map(|i| {
                if (i % 4 + i / 4) % 2 == 0 {
                    grey
                } else {
                    colour
                }
            })
            .collect();
        let tex = texture(4, 4, pixels, ColorSpace::Srgb, true);
        let plane = procedural::plane(2.0, 2.0, 1);
        let material = unlit_textured(0);
        let objects = [object(&plane, &material)];
        let r = render_from_above(ctx, &objects, &[tex]);
        r.save("checker");
        // Each texel covers 16×16 pixels; sample texel centres and compare linear values.
        let mut checked = 0;
        for ty in 0..4u32 {
            for tx in 0..4u32 {
                let want = if (tx + ty) % 2 == 0 { grey } else { colour };
                let hdr = r.hdr_at(tx * 16 + 8, ty * 16 + 8);
                for c in 0..3 {
                    let w = srgb_to_linear(want[c]);
                    assert!(
                        (hdr[c] - w).abs() < 2e-3,
                        "texel ({tx},{ty}) channel {c}: {} vs {w}",
                        hdr[c]
                    );
                }
                checked += 1;
            }
        }
        assert_eq!(checked, 16);
        // Mid-grey sRGB 128 is linear 0.2158605, not 0.5.
        let g = r.hdr_at(8, 8)[0];
        assert!((g - 0.215_860_5).abs() < 1e-3, "{g}");
    });
}

#[test]
fn minified_textures_read_the_averaged_mip_levels() {
    with_clean_context(|ctx| {
        // 64×64 one-texel checker of black and white (linear): level 0 alternates, every
        // coarser level is 0.5 grey.
        let pixels: Vec<u8> = (0..64 * 64)
            .flat_map(|i| {
                if (i % 64 + i / 64) % 2 == 0 {
                    [0u8, 0, 0, 255]
                } else {
                    [255, 255, 255, 255]
                }
            })
            .collect();
        let tex = texture(64, 64, pixels, ColorSpace::Linear, false);
        let plane = procedural::plane(2.0, 2.0, 1);
        let material = unlit_textured(0);
        let objects = [object(&plane, &material)];
        // Magnified 4× (λ = −2): level 0 with the magnification filter — texel centres are
        // pure black and white. (lavapipe approximates ρ by the sum of the derivatives, as
        // Vulkan allows, so exactly 1:1 already leans toward level 1.)
        let near = common::render_textured(
            ctx,
            &objects,
            std::slice::from_ref(&tex),
            common::Frame {
                camera: &top_camera(0.25),
                lights: &[],
                settings: &settings(),
                width: SIZE,
                height: SIZE,
            },
        );
        // Level 0 is sharp: pixel centres fall 1/8 texel from texel centres at best, where
        // bilinear filtering of the checker gives 0.22 and 0.78; any coarser level is 0.5.
        let row: Vec<f32> = (0..SIZE).map(|x| near.hdr_at(x, 30)[0]).collect();
        let (lo, hi) = row
            .iter()
            .fold((f32::MAX, f32::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
        assert!(lo < 0.25 && hi > 0.75, "magnified level 0 spans {lo}..{hi}");
        // 4:1 — the plane fills a quarter of the width: λ = 2, the averaged grey.
        let far = common::render_textured(
            ctx,
            &objects,
            &[tex],
            common::Frame {
                camera: &top_camera(4.0),
                lights: &[],
                settings: &settings(),
                width: SIZE,
                height: SIZE,
            },
        );
        far.save("mip_far");
        for (x, y) in [(26, 26), (32, 32), (37, 30)] {
            let v = far.hdr_at(x, y)[0];
            assert!(
                (v - 0.5).abs() < 0.02,
                "minified texel ({x},{y}) = {v}, expected the 0.5 mip average"
            );
        }
    });
}

fn lambert_setup(material: &Material, normal_map: Option<Texture>) -> (Vec<Texture>, Material) {
    let mut m = material.clone();
    let mut textures = Vec::new();
    if let Some(t) = normal_map {
        textures.push(t);
        m.normal_texture = texref(0);
    }
    (textures, m)
}

fn diffuse_material() -> Material {
    let mut m = Material {
        double_sided: true,
        ..Material::default()
    };
    m.phong.ambient = Vec3::ZERO;
    m.phong.diffuse = Vec3::splat(0.8);
    m.phong.specular = Vec3::ZERO;
    m
}

#[test]
fn a_constant_tilted_normal_map_lights_a_flat_quad_like_a_tilted_one() {
    with_clean_context(|ctx| {
        // Tangent-space normal normalize(0.5, 0, 1) → stored (0.5·n + 0.5)·255.
        let n_ts = Vec3::new(0.5, 0.0, 1.0).normalize();
        let enc = |v: f32| ((v * 0.5 + 0.5) * 255.0).round() as u8;
        let px = [enc(n_ts.x), enc(n_ts.y), enc(n_ts.z), 255];
        let decoded = Vec3::new(px[0] as f32, px[1] as f32, px[2] as f32) / 255.0 * 2.0 - Vec3::ONE;
        let normal_map = texture(2, 2, px.repeat(4), ColorSpace::Linear, true);
        let mut plane = procedural::plane(2.0, 2.0, 1);
        let _ = ashlight_scene::generate_tangents(&mut plane, 0);
        let tangent = plane.tangents.first().copied().expect("tangents");
        let (textures, material) = lambert_setup(&diffuse_material(), Some(normal_map));
        let light_dir = Vec3::new(-0.6, -1.0, 0.3).normalize();
        let objects = [object(&plane, &material)];
        let r = render_lit_from_above(ctx, &objects, &textures, &sun(light_dir), &settings());
        // CPU reference: the tilted normal in world space, Lambert.
        let n = Vec3::Y;
        let t = (tangent.truncate() - n * n.dot(tangent.truncate())).normalize();
        let b = n.cross(t) * tangent.w.signum();
        let tilted = (t * decoded.x + b * decoded.y + n * decoded.z).normalize();
        let expected = 0.8 * tilted.dot(-light_dir).max(0.0);
        let flat = 0.8 * n.dot(-light_dir);
        let got = r.hdr_at(32, 32)[0];
        assert!(
            (got - expected).abs() < 3e-3,
            "normal-mapped {got} vs tilted reference {expected} (untilted {flat})"
        );
        assert!(
            (expected - flat).abs() > 0.05,
            "the tilt must matter for the test to mean anything"
        );
    });
}

#[test]
fn bump_mapping_tilts_the_normal_by_the_height_slope() {
    with_clean_context(|ctx| {
        // A height ramp along u: d = scale · u, slope d_u = scale (texture space), the
        // plane's p_u has length 2 (u spans 2 units): n* ∝ n − (d_u/|p_u|)·T (docs/textures.md §5).
        let ramp: Vec<u8> = (0..64 * 64)
            .flat_map(|i| {
                let v = ((i % 64) as f32 / 63.0 * 255.0).round() as u8;
                [v, v, v, 255]
            })
            .collect();
        let height = texture(64, 64, ramp, ColorSpace::Linear, false);
        let mut material = diffuse_material();
        material.height_texture = texref(0);
        material.height_scale = 0.5;
        let plane = procedural::plane(2.0, 2.0, 1);
        let light_dir = Vec3::new(-1.0, -1.0, 0.0).normalize();
        let objects = [object(&plane, &material)];
        let r = render_lit_from_above(ctx, &objects, &[height], &sun(light_dir), &settings());
        r.save("bump_ramp");
        let flat = 0.8 * Vec3::Y.dot(-light_dir);
        let got = r.hdr_at(32, 32)[0];
        // u grows along +x: the slope tilts n toward −x.
        let p_u = plane.positions.iter().map(|p| p.x).fold(f32::MIN, f32::max)
            - plane.positions.iter().map(|p| p.x).fold(f32::MAX, f32::min);
        let d_u = 0.5 * (255.0 / 255.0) * (64.0 / 63.0);
        let expected_n = (Vec3::Y - Vec3::X * (d_u / p_u)).normalize();
        let expected = 0.8 * expected_n.dot(-light_dir);
        // The slope comes from an 8-bit height map through the driver's bilinear filter (one
        // texel apart): allow for its quantisation, but the tilt must be the formula's.
        assert!(
            flat - got > 0.08,
            "the bump must tilt the normal away from the light: {got} vs flat {flat}"
        );
        assert!(
            (got - expected).abs() < 0.05,
            "bumped {got} vs reference {expected} (flat {flat})"
        );
    });
}

#[test]
fn alpha_mask_cuts_and_blending_composites_back_to_front() {
    with_clean_context(|ctx| {
        // Left half of the texture transparent.
        let pixels: Vec<u8> = (0..16)
            .flat_map(|i| {
                if i % 4 < 2 {
                    [255u8, 255, 255, 0]
                } else {
                    [255, 255, 255, 255]
                }
            })
            .collect();
        let tex = texture(4, 4, pixels, ColorSpace::Srgb, true);
        let plane = procedural::plane(2.0, 2.0, 1);
        let mut masked = unlit_textured(0);
        masked.alpha_mode = AlphaMode::Mask { cutoff: 0.5 };
        let objects = [object(&plane, &masked)];
        let r = render_from_above(ctx, &objects, &[tex]);
        assert_eq!(r.ldr_at(10, 32), [0, 0, 0, 255], "masked out: background");
        assert_eq!(r.ldr_at(54, 32), [255, 255, 255, 255], "kept");

        // Two half-transparent quads: red near the camera, blue behind it, declared in the
        // wrong order (near first). Back to front gives 0.5·red + 0.25·blue.
        let mut red = unlit_textured(0);
        red.base_color_texture = None;
        red.phong.emissive = Vec3::X;
        red.base_color_factor = Vec4::new(1.0, 1.0, 1.0, 0.5);
        red.alpha_mode = AlphaMode::Blend;
        let mut blue = red.clone();
        blue.phong.emissive = Vec3::Z;
        let objects = [
            SceneObject {
                world: Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)),
                ..object(&plane, &red)
            },
            object(&plane, &blue),
        ];
        let r = render_from_above(ctx, &objects, &[]);
        let c = r.hdr_at(32, 32);
        assert!(
            (c[0] - 0.5).abs() < 2e-3 && (c[2] - 0.25).abs() < 2e-3,
            "{c:?}"
        );
    });
}

#[test]
fn vertex_colours_multiply_the_base_colour() {
    with_clean_context(|ctx| {
        let mut plane = procedural::plane(2.0, 2.0, 1);
        plane.colors = vec![Vec4::new(0.25, 0.5, 1.0, 1.0); plane.positions.len()];
        let mut m = unlit_textured(0);
        m.base_color_texture = None;
        let light = sun(Vec3::NEG_Y);
        for model in [ShadingModel::Phong, ShadingModel::Gltf] {
            let mut s = settings();
            s.model = model;
            let mut mat = m.clone();
            mat.phong.emissive = if model == ShadingModel::Phong {
                Vec3::ONE
            } else {
                Vec3::ZERO
            };
            mat.base_color_factor = Vec4::ONE;
            mat.metallic_factor = 0.0;
            let objects = [object(&plane, &mat)];
            let lights: &[LightDesc] = if model == ShadingModel::Phong {
                &[]
            } else {
                &light
            };
            let r = render_lit_from_above(ctx, &objects, &[], lights, &s);
            let c = r.hdr_at(32, 32);
            if model == ShadingModel::Phong {
                assert!(
                    (c[0] - 0.25).abs() < 2e-3
                        && (c[1] - 0.5).abs() < 2e-3
                        && (c[2] - 1.0).abs() < 2e-3,
                    "{model:?}: {c:?}"
                );
            } else {
                assert!(c[2] > c[1] && c[1] > c[0], "{model:?}: {c:?}");
            }
        }
    });
}

#[test]
fn unlit_materials_show_their_base_colour_under_any_light_in_every_model() {
    with_clean_context(|ctx| {
        let tex = texture(1, 1, vec![255, 128, 64, 255], ColorSpace::Srgb, true);
        let plane = procedural::plane(2.0, 2.0, 1);
        let mut m = unlit_textured(0);
        m.unlit = true;
        m.base_color_factor = Vec4::new(0.5, 1.0, 1.0, 1.0);
        m.phong.emissive = Vec3::ZERO;
        let objects = [object(&plane, &m)];
        let want = [0.5, srgb_to_linear(128), srgb_to_linear(64)];
        for model in [
            ShadingModel::Phong,
            ShadingModel::CookTorrance,
            ShadingModel::Gltf,
        ] {
            let mut s = settings();
            s.model = model;
            s.global_ambient = Vec3::splat(0.3);
            let r = render_lit_from_above(
                ctx,
                &objects,
                std::slice::from_ref(&tex),
                &sun(Vec3::NEG_Y),
                &s,
            );
            let c = r.hdr_at(32, 32);
            for i in 0..3 {
                assert!(
                    (c[i] - want[i]).abs() < 4e-3,
                    "{model:?}: {c:?}, want {want:?}"
                );
            }
        }
    });
}
