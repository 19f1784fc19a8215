//! Deferred multisampled shading (the visibility-buffer path of 4× MSAA) against the
//! forward pass it replaces, on lavapipe with validation on: the same lit, textured,
//! shadowed, self-occluding, blended and letterboxed scenes rendered both ways must agree
//! everywhere but at a few edge pixels; frames the path does not cover fall back to forward.

mod common;

use ash::vk;
use ashlight_device::testing::with_clean_context;
use ashlight_device::Context;
use ashlight_passes::{
    Camera, LightDesc, LightKind, LightingSettings, MsaaShading, PhongMode, SceneObject,
    ShadingModel, ShadowTechniques,
};
use ashlight_scene::{
    procedural, AlphaMode, ColorSpace, Filter, ImageData, Material, MipmapFilter, Primitive,
    Sampler, Texture, TextureRef, Wrap,
};
use common::Rendered;
use glam::{Mat4, Vec3, Vec4};
use std::sync::Arc;

const SIZE: u32 = 128;

/// How two renderings of one scene differ.
#[derive(Debug)]
struct Difference {
    /// Mean absolute difference of the linear HDR colour (RGB) over all pixels.
    mean_hdr: f32,
    /// Pixels whose 8-bit colour differs by more than 2/255 in some channel.
    over_2: usize,
    /// The largest 8-bit difference.
    worst: u8,
}

fn difference(a: &Rendered, b: &Rendered) -> Difference {
    let mut sum = 0.0;
    let (mut over_2, mut worst) = (0, 0u8);
    for (pa, pb) in a.hdr.iter().zip(&b.hdr) {
        sum += (0..3).map(|c| (pa[c] - pb[c]).abs()).sum::<f32>() / 3.0;
    }
    for (pa, pb) in a.ldr.iter().zip(&b.ldr) {
        let d = (0..4).map(|c| pa[c].abs_diff(pb[c])).max().unwrap_or(0);
        worst = worst.max(d);
        if d > 2 {
            over_2 += 1;
        }
    }
    Difference {
        mean_hdr: sum / a.hdr.len() as f32,
        over_2,
        worst,
    }
}

/// Renders the scene with 4× MSAA both ways; returns (deferred, forward).
fn both_ways(
    ctx: &Context,
    objects: &[SceneObject<'_>],
    textures: &[Texture],
    camera: &Camera,
    lights: &[LightDesc],
    settings: &LightingSettings,
    viewport: Option<vk::Rect2D>,
) -> (Rendered, Rendered) {
    let mut s = *settings;
    s.msaa = 4;
    let render = |s: &LightingSettings| {
        common::render_in_viewport(
            ctx,
            objects,
            textures,
            common::Frame {
                camera,
                lights,
                settings: s,
                width: SIZE,
                height: SIZE,
            },
            |_| {},
            viewport,
        )
    };
    s.msaa_shading = MsaaShading::Deferred;
    let deferred = render(&s);
    s.msaa_shading = MsaaShading::Forward;
    let forward = render(&s);
    assert!(deferred.deferred, "the frame should take the deferred path");
    assert!(!forward.deferred);
    (deferred, forward)
}

/// Asserts the two agree but at edge pixels: at most `max_pixels` differ by more than
/// 2/255, none by more than 100/255, and the mean HDR difference stays below `max_mean`.
fn assert_agree(
    name: &str,
    deferred: &Rendered,
    forward: &Rendered,
    max_pixels: usize,
    max_mean: f32,
) {
    deferred.save(&format!("deferred-{name}"));
    forward.save(&format!("forward-{name}"));
    let d = difference(deferred, forward);
    println!("{name}: {d:?}");
    assert!(
        d.over_2 <= max_pixels && d.worst <= 100 && d.mean_hdr <= max_mean,
        "{name}: deferred and forward differ: {d:?}"
    );
}

/// A checkerboard of `cells`×`cells` squares of 8×8 texels, sRGB, mipmapped and filtered.
fn checker(cells: u32) -> Texture {
    let size = cells * 8;
    let pixels = (0..size * size)
        .flat_map(|i| {
            let (x, y) = (i % size / 8, i / size / 8);
            if (x + y) % 2 == 0 {
                [230u8, 200, 60, 255]
            } else {
                [40, 90, 200, 255]
            }
        })
        .collect();
    Texture {
        name: None,
        image_index: 0,
        image: Arc::new(ImageData {
            name: None,
            width: size,
            height: size,
            pixels,
        }),
        sampler: Sampler {
            mag_filter: Filter::Linear,
            min_filter: Filter::Linear,
            mipmap_filter: MipmapFilter::Linear,
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
        },
        color_space: ColorSpace::Srgb,
    }
}

fn phong(diffuse: Vec3, shininess: f32) -> Material {
    let mut m = Material::default();
    m.phong.ambient = diffuse * 0.2;
    m.phong.diffuse = diffuse;
    m.phong.specular = Vec3::splat(0.5);
    m.phong.shininess = shininess;
    m
}

/// `material` with texture 0 (the scene's checker) as its colour, on UV set `tex_coord`.
fn checkered(mut material: Material, tex_coord: u32) -> Material {
    material.base_color_texture = Some(TextureRef {
        texture: 0,
        tex_coord,
        transform: None,
    });
    material
}

fn object<'a>(primitive: &'a Primitive, world: Mat4, material: &'a Material) -> SceneObject<'a> {
    SceneObject {
        primitive,
        world,
        material,
        casts_shadows: true,
        planar_receiver: None,
        deformable: None,
    }
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.5, 2.5, 4.5), Vec3::new(0.0, 0.3, 0.0), Vec3::Y)
        .perspective(0.8, 1.0, 0.1, 50.0)
}

fn lights() -> Vec<LightDesc> {
    let mut sun = LightDesc::new(
        LightKind::Directional {
            direction: Vec3::new(-0.4, -1.0, -0.3),
        },
        Vec3::splat(0.8),
    );
    sun.casts_shadows = true;
    let bulb = LightDesc::new(
        LightKind::Point {
            position: Vec3::new(1.5, 2.0, 1.5),
        },
        Vec3::new(0.5, 0.4, 0.3),
    );
    vec![sun, bulb]
}

#[test]
fn lit_textured_shadowed_and_self_occluding_surfaces_match_the_forward_pass() {
    with_clean_context(|ctx| {
        let floor = procedural::plane(6.0, 6.0, 1);
        let sphere = procedural::sphere(0.6, 48, 24);
        // Seen from above at an angle, a torus hides part of itself behind itself: one draw
        // whose samples see two surfaces at different depths.
        let torus = procedural::torus(0.7, 0.25, 48, 24);
        let checkered = checkered(phong(Vec3::splat(0.8), 10.0), 0);
        let red = phong(Vec3::new(0.8, 0.2, 0.15), 40.0);
        let mut green = phong(Vec3::new(0.2, 0.7, 0.3), 20.0);
        green.double_sided = true;
        let objects = [
            object(&floor, Mat4::IDENTITY, &checkered),
            object(
                &sphere,
                Mat4::from_translation(Vec3::new(-0.9, 0.6, 0.3)),
                &red,
            ),
            object(
                &torus,
                Mat4::from_translation(Vec3::new(0.8, 0.45, 0.0)) * Mat4::from_rotation_x(0.9),
                &green,
            ),
        ];
        for model in [ShadingModel::Phong, ShadingModel::CookTorrance] {
            let settings = LightingSettings {
                model,
                ..LightingSettings::default()
            };
            let (deferred, forward) = both_ways(
                ctx,
                &objects,
                &[checker(8)],
                &camera(),
                &lights(),
                &settings,
                None,
            );
            assert_agree(&format!("lit-{model:?}"), &deferred, &forward, 200, 1e-3);
        }
    });
}

#[test]
fn blended_draws_over_deferred_surfaces_match_the_forward_pass() {
    with_clean_context(|ctx| {
        let floor = procedural::plane(6.0, 6.0, 1);
        let sphere = procedural::sphere(0.6, 48, 24);
        let pane = procedural::plane(1.6, 1.6, 1);
        let grey = phong(Vec3::splat(0.6), 10.0);
        let red = phong(Vec3::new(0.8, 0.2, 0.15), 40.0);
        let glass = |colour: Vec3, alpha: f32| {
            let mut m = phong(colour, 60.0);
            m.base_color_factor = Vec4::new(1.0, 1.0, 1.0, alpha);
            m.alpha_mode = AlphaMode::Blend;
            m.double_sided = true;
            m
        };
        let (blue, yellow) = (
            glass(Vec3::new(0.1, 0.3, 0.9), 0.5),
            glass(Vec3::new(0.9, 0.8, 0.1), 0.3),
        );
        // Two panes standing up, one behind the other and partly behind the sphere; both
        // reach over the background.
        let upright = |x: f32, z: f32| {
            Mat4::from_translation(Vec3::new(x, 0.8, z)) * Mat4::from_rotation_x(1.4)
        };
        let objects = [
            object(&floor, Mat4::IDENTITY, &grey),
            object(
                &sphere,
                Mat4::from_translation(Vec3::new(0.3, 0.6, 0.6)),
                &red,
            ),
            object(&pane, upright(-0.3, 0.2), &blue),
            object(&pane, upright(0.4, -0.6), &yellow),
        ];
        // A transparent background: the alpha channel must compose the same way too.
        let settings = LightingSettings {
            background: [0.1, 0.1, 0.15, 0.0],
            ..LightingSettings::default()
        };
        let (deferred, forward) =
            both_ways(ctx, &objects, &[], &camera(), &lights(), &settings, None);
        assert_agree("blended", &deferred, &forward, 40, 2e-4);
    });
}

#[test]
fn many_draws_of_one_material_and_a_letterbox_match_the_forward_pass() {
    with_clean_context(|ctx| {
        // Touching cubes of one material: one shading group, pixels whose samples see two
        // of its draws, and a second group meeting them at mixed pixels.
        let cube = procedural::cube_face_normals(0.5);
        let sphere = procedural::sphere(0.4, 32, 16);
        let white = phong(Vec3::splat(0.7), 30.0);
        let red = phong(Vec3::new(0.8, 0.2, 0.15), 40.0);
        let floor = procedural::plane(6.0, 6.0, 1);
        let mut objects = vec![object(&floor, Mat4::IDENTITY, &red)];
        for i in 0..4 {
            for j in 0..4 {
                let at = Vec3::new(
                    i as f32 * 0.5 - 0.75,
                    0.25 + 0.1 * ((i + j) % 2) as f32,
                    j as f32 * 0.5 - 0.75,
                );
                objects.push(object(&cube, Mat4::from_translation(at), &white));
            }
        }
        objects.push(object(
            &sphere,
            Mat4::from_translation(Vec3::new(0.0, 0.9, 0.0)),
            &red,
        ));
        let settings = LightingSettings::default();
        let (deferred, forward) =
            both_ways(ctx, &objects, &[], &camera(), &lights(), &settings, None);
        assert_agree("cubes", &deferred, &forward, 40, 2e-4);
        // Letterboxed into the middle 96×64 pixels: the rest keeps the background.
        let rect = vk::Rect2D {
            offset: vk::Offset2D { x: 16, y: 32 },
            extent: vk::Extent2D {
                width: 96,
                height: 64,
            },
        };
        let (deferred, forward) = both_ways(
            ctx,
            &objects,
            &[],
            &camera(),
            &lights(),
            &settings,
            Some(rect),
        );
        assert_agree("letterbox", &deferred, &forward, 40, 2e-4);
        assert_eq!(deferred.ldr_at(4, 4), forward.ldr_at(4, 4));
    });
}

/// More materials than the classification's stencil has a bit each for (six): the stencil
/// then holds each pixel's highest group, and a group's first pass reaches every pixel whose
/// range of groups holds it — touching cubes of nine materials, whose pixels show groups far
/// apart in number.
#[test]
fn more_materials_than_the_stencil_has_bits_for_match_the_forward_pass() {
    with_clean_context(|ctx| {
        let cube = procedural::cube_face_normals(0.5);
        let floor = procedural::plane(6.0, 6.0, 1);
        let materials: Vec<Material> = (0..9)
            .map(|i| {
                let t = i as f32 / 8.0;
                phong(
                    Vec3::new(0.2 + 0.6 * t, 0.7 - 0.5 * t, 0.3),
                    20.0 + 5.0 * i as f32,
                )
            })
            .collect();
        let mut objects = vec![object(&floor, Mat4::IDENTITY, &materials[0])];
        // Two rows, the second's materials in reverse order: neighbours across rows are
        // groups 1 and 8, 2 and 7, ...
        for i in 0..4 {
            for (row, z) in [(0usize, -0.25f32), (1, 0.25)] {
                let m = if row == 0 { 1 + i } else { 8 - i };
                let at = Vec3::new(i as f32 * 0.5 - 0.75, 0.25 + 0.2 * row as f32, z);
                objects.push(object(&cube, Mat4::from_translation(at), &materials[m]));
            }
        }
        let settings = LightingSettings::default();
        let (deferred, forward) =
            both_ways(ctx, &objects, &[], &camera(), &lights(), &settings, None);
        assert_agree("nine-materials", &deferred, &forward, 40, 2e-4);
    });
}

/// Meshes whose faces share their corners across sharp edges (a cube with one vertex a
/// corner, a sphere of few facets): each face is a surface of its own at the pixels its edges
/// cross (the crease test on the triangles' face normals), and the second surface of such a
/// pixel is lit by the group's second pass.
#[test]
fn creases_between_faces_that_share_corners_match_the_forward_pass() {
    with_clean_context(|ctx| {
        let cube = procedural::cube_centre_normals(0.7);
        let facets = procedural::sphere(0.45, 6, 4);
        let floor = procedural::plane(6.0, 6.0, 1);
        let checkered = checkered(phong(Vec3::splat(0.8), 30.0), 0);
        let red = phong(Vec3::new(0.8, 0.2, 0.15), 40.0);
        let objects = [
            object(&floor, Mat4::IDENTITY, &red),
            object(
                &cube,
                Mat4::from_translation(Vec3::new(-0.6, 0.5, 0.2))
                    * Mat4::from_rotation_y(0.6)
                    * Mat4::from_rotation_x(0.4),
                &checkered,
            ),
            object(
                &facets,
                Mat4::from_translation(Vec3::new(0.8, 0.5, 0.3)) * Mat4::from_rotation_y(0.3),
                &checkered,
            ),
        ];
        let (deferred, forward) = both_ways(
            ctx,
            &objects,
            &[checker(4)],
            &camera(),
            &lights(),
            &LightingSettings::default(),
            None,
        );
        assert_agree("creases", &deferred, &forward, 60, 2e-4);
    });
}

/// The attributes a vertex keeps past the three texels every material reads: vertex
/// colours and a second UV set, next to a draw of the same material without
/// colours (its shaders never read them) and one whose colours are all white.
#[test]
fn vertex_colours_and_a_second_uv_set_match_the_forward_pass() {
    with_clean_context(|ctx| {
        let mut floor = procedural::plane(6.0, 6.0, 1);
        // The checker on set 1, three times as fine as set 0 would give it.
        floor.uv1 = floor.uv0.iter().map(|t| *t * 3.0).collect();
        let mut coloured = procedural::sphere(0.6, 48, 24);
        coloured.colors = coloured
            .positions
            .iter()
            .map(|p| {
                let c = *p / 0.6 * 0.5 + Vec3::splat(0.5);
                Vec4::new(c.x, c.y, 1.0 - c.z, 0.5 + 0.5 * c.y)
            })
            .collect();
        let mut white = procedural::sphere(0.4, 32, 16);
        white.colors = vec![Vec4::ONE; white.positions.len()];
        let plain = procedural::torus(0.5, 0.2, 32, 16);
        let checkered = checkered(phong(Vec3::splat(0.8), 10.0), 1);
        let tinted = phong(Vec3::new(0.9, 0.8, 0.7), 30.0);
        let mut uncoloured = coloured.clone();
        uncoloured.colors.clear();
        let objects = |sphere| {
            [
                object(&floor, Mat4::IDENTITY, &checkered),
                object(
                    sphere,
                    Mat4::from_translation(Vec3::new(-0.9, 0.6, 0.3)),
                    &tinted,
                ),
                object(
                    &white,
                    Mat4::from_translation(Vec3::new(0.9, 0.4, 0.6)),
                    &tinted,
                ),
                object(
                    &plain,
                    Mat4::from_translation(Vec3::new(0.5, 0.3, -0.9)) * Mat4::from_rotation_x(0.9),
                    &tinted,
                ),
            ]
        };
        let settings = LightingSettings {
            model: ShadingModel::Gltf,
            ..LightingSettings::default()
        };
        let render = |sphere| {
            both_ways(
                ctx,
                &objects(sphere),
                &[checker(8)],
                &camera(),
                &lights(),
                &settings,
                None,
            )
        };
        let (deferred, forward) = render(&coloured);
        assert_agree("vertex-attributes", &deferred, &forward, 200, 1e-3);
        // The colours do show: without them the sphere is another colour.
        let (plain_deferred, _) = render(&uncoloured);
        let d = difference(&deferred, &plain_deferred);
        assert!(d.over_2 > 500, "the vertex colours are not applied: {d:?}");
    });
}

#[test]
fn frames_the_deferred_path_does_not_cover_take_the_forward_pass() {
    with_clean_context(|ctx| {
        let floor = procedural::plane(6.0, 6.0, 1);
        let grey = phong(Vec3::splat(0.6), 10.0);
        let mut masked = grey.clone();
        masked.alpha_mode = AlphaMode::Mask { cutoff: 0.5 };
        let opaque = [object(&floor, Mat4::IDENTITY, &grey)];
        let cut = [object(&floor, Mat4::IDENTITY, &masked)];
        let render = |objects: &[SceneObject<'_>], settings: LightingSettings| {
            common::render(ctx, objects, &camera(), &lights(), &settings, 32, 32).deferred
        };
        let msaa = LightingSettings {
            msaa: 4,
            msaa_shading: MsaaShading::Deferred,
            ..LightingSettings::default()
        };
        assert!(render(&opaque, msaa), "eligible");
        // Auto: an untextured floor is cheaper forward.
        let auto = LightingSettings {
            msaa_shading: MsaaShading::Auto,
            ..msaa
        };
        assert!(!render(&opaque, auto), "auto, untextured");
        // Auto with three texture samples per fragment (colour, metallic-roughness, normal):
        // deferred.
        let reference = Some(TextureRef {
            texture: 0,
            tex_coord: 0,
            transform: None,
        });
        let mut textured = grey.clone();
        textured.base_color_texture = reference;
        textured.metallic_roughness_texture = reference;
        textured.normal_texture = reference;
        let heavy = [object(&floor, Mat4::IDENTITY, &textured)];
        let rendered = common::render_textured(
            ctx,
            &heavy,
            &[checker(2)],
            common::Frame {
                camera: &camera(),
                lights: &lights(),
                settings: &auto,
                width: 32,
                height: 32,
            },
        );
        assert!(rendered.deferred, "auto, three textures");
        assert!(!render(&opaque, LightingSettings::default()), "one sample");
        assert!(!render(&cut, msaa), "alpha mask");
        for settings in [
            LightingSettings {
                wireframe: true,
                ..msaa
            },
            LightingSettings {
                mode: PhongMode::Gouraud,
                ..msaa
            },
            LightingSettings {
                msaa_shading: MsaaShading::Forward,
                ..msaa
            },
        ] {
            assert!(!render(&opaque, settings), "{settings:?}");
        }
        let mut planar = msaa;
        planar.shadows.techniques = ShadowTechniques {
            maps: false,
            planar: true,
        };
        let receiver = [SceneObject {
            planar_receiver: Some(Vec4::new(0.0, 1.0, 0.0, 0.0)),
            ..object(&floor, Mat4::IDENTITY, &grey)
        }];
        assert!(!render(&receiver, planar), "planar shadows");
    });
}
