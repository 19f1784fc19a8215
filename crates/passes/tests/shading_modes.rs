//! The shading modes and rasterization options against the f64 CPU reference, on the
//! analytic scenes of lighting_harness/: Gouraud and flat shading, MSAA, back-face culling
//! and wireframe, and PCF kernels.

mod common;
mod lighting_harness;

use ashlight_device::testing::with_clean_context;
use lighting_harness::*;

#[test]
fn gouraud_misses_the_highlight_that_phong_shading_puts_where_the_reference_does() {
    with_clean_context(|ctx| {
        // A coarse sphere: 12 × 6 facets.
        let coarse = Meshes {
            sphere: procedural::sphere(1.0, 12, 6),
            plane: procedural::plane(60.0, 60.0, 1),
        };
        let shiny = TestMaterial::Phong {
            diffuse: Vec3::splat(0.2),
            specular: Vec3::splat(0.8),
            shininess: 60.0,
            fresnel: 0.0,
        };
        let mut s = setup(
            shiny,
            vec![TestLight::new(
                LightKind::Point {
                    position: Vec3::new(0.7, 2.2, 4.0),
                },
                Vec3::ONE,
            )],
        );
        s.settings.mode = PhongMode::Phong;
        let phong_image = gpu_render(ctx, &coarse, &s);
        s.settings.mode = PhongMode::Gouraud;
        let gouraud_image = gpu_render(ctx, &coarse, &s);
        phong_image.save("coarse_phong");
        gouraud_image.save("coarse_gouraud");
        let reference = reference_scene(&s, false);
        let brightest = |f: &dyn Fn(u32, u32) -> f64| {
            let mut best = (0, 0, f64::MIN);
            for y in 0..SIZE {
                for x in 0..SIZE {
                    let v = f(x, y);
                    if v > best.2 {
                        best = (x, y, v);
                    }
                }
            }
            best
        };
        let on_sphere = |x, y| {
            reference
                .trace_pixel(x, y, SIZE, SIZE)
                .is_some_and(|p| p.object == 0)
        };
        let luminance = |img: &common::Rendered, x, y| {
            if on_sphere(x, y) {
                img.hdr_at(x, y)[..3].iter().map(|c| *c as f64).sum()
            } else {
                f64::MIN
            }
        };
        let r_peak = brightest(&|x, y| {
            if on_sphere(x, y) {
                reference
                    .shade_pixel(x, y, SIZE, SIZE)
                    .map_or(f64::MIN, |v| v.element_sum())
            } else {
                f64::MIN
            }
        });
        let p_peak = brightest(&|x, y| luminance(&phong_image, x, y));
        let g_peak = brightest(&|x, y| luminance(&gouraud_image, x, y));
        println!("peaks: reference {r_peak:?}, Phong shading {p_peak:?}, Gouraud {g_peak:?}");
        let distance = |a: (u32, u32, f64), b: (u32, u32, f64)| {
            ((a.0 as f64 - b.0 as f64).powi(2) + (a.1 as f64 - b.1 as f64).powi(2)).sqrt()
        };
        assert!(
            distance(p_peak, r_peak) <= 3.0,
            "Phong-shaded highlight at {p_peak:?}, reference {r_peak:?}"
        );
        // Gouraud interpolates vertex colours: the highlight between vertices is missed
        // (dimmer peak) and lands on a vertex instead.
        assert!(
            g_peak.2 < 0.8 * p_peak.2,
            "Gouraud peak {g_peak:?} vs Phong {p_peak:?}"
        );
    });
}

#[test]
fn flat_shading_uses_the_true_face_normal_facing_the_viewer() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut s = setup(phong(20.0, 0.0), vec![sun(), bulb()]);
        s.settings.mode = PhongMode::Flat;
        let rendered = gpu_render(ctx, &m, &s);
        rendered.save("flat");
        let reference = reference_scene(&s, false);
        // The floor is flat: face normals are its exact normal, so it matches the reference;
        // a wrong derivative order would light it from behind (ambient only).
        let mut compared = 0;
        for y in 0..SIZE {
            for x in 0..SIZE {
                if reference.silhouette(x, y, SIZE, SIZE, 2) != r::Silhouette::Interior
                    || reference
                        .trace_pixel(x, y, SIZE, SIZE)
                        .is_none_or(|p| p.object != 1)
                {
                    continue;
                }
                let want = encode(reference.shade_pixel(x, y, SIZE, SIZE).unwrap());
                let got = rendered.ldr_at(x, y);
                assert!(
                    (0..3).all(|i| want[i].abs_diff(got[i]) <= 2),
                    "({x}, {y}): {got:?} vs {want:?}"
                );
                compared += 1;
            }
        }
        assert!(compared > 3000, "{compared}");
        // A coarse sphere is visibly faceted: along a row, the colour changes only where a
        // facet ends, unlike Phong shading's smooth gradient.
        // With a directional light and no specular, flat lighting is constant per facet.
        let coarse = Meshes {
            sphere: procedural::sphere(1.0, 12, 6),
            plane: procedural::plane(60.0, 60.0, 1),
        };
        s.lights = vec![sun()];
        s.sphere = TestMaterial::Phong {
            diffuse: Vec3::new(0.6, 0.35, 0.2),
            specular: Vec3::ZERO,
            shininess: 1.0,
            fresnel: 0.0,
        };
        let flat = gpu_render(ctx, &coarse, &s);
        s.settings.mode = PhongMode::Phong;
        let smooth = gpu_render(ctx, &coarse, &s);
        let changes = |img: &common::Rendered| {
            (45..85)
                .filter(|&x| img.ldr_at(x, 45) != img.ldr_at(x + 1, 45))
                .count()
        };
        assert!(
            changes(&flat) < 12 && changes(&smooth) > 30,
            "flat {} vs smooth {}",
            changes(&flat),
            changes(&smooth)
        );
    });
}

#[test]
fn msaa_resolves_edges_and_keeps_interiors() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut s = setup(phong(20.0, 0.0), vec![bulb()]);
        s.settings.msaa = 4;
        // Both ways of shading a multisampled frame match the reference inside surfaces.
        s.settings.msaa_shading = MsaaShading::Deferred;
        check("msaa4_deferred", ctx, &m, &s);
        s.settings.msaa_shading = MsaaShading::Forward;
        let c = check("msaa4", ctx, &m, &s);
        s.settings.msaa = 1;
        let single = gpu_render(ctx, &m, &s);
        s.settings.msaa = 4;
        let multi = gpu_render(ctx, &m, &s);
        let reference = reference_scene(&s, false);
        let mut edges = 0;
        let mut softened = 0;
        for y in 0..SIZE {
            for x in 0..SIZE {
                if reference.silhouette(x, y, SIZE, SIZE, 0) == r::Silhouette::Edge {
                    edges += 1;
                    if single.ldr_at(x, y) != multi.ldr_at(x, y) {
                        softened += 1;
                    }
                }
            }
        }
        println!("msaa: {c:?}; {softened} of {edges} edge pixels differ from the 1-sample image");
        // Silhouettes are anti-aliased (shadow and terminator "edges" need not change).
        assert!(softened >= 100, "{softened} of {edges}");
    });
}

#[test]
fn back_faces_of_single_sided_materials_are_culled_and_wireframe_draws_edges_only() {
    with_clean_context(|ctx| {
        let quad = procedural::plane(2.0, 2.0, 1);
        let mut one_sided = phong(20.0, 0.0).scene();
        one_sided.double_sided = false;
        let two_sided = phong(20.0, 0.0).scene();
        // The plane faces +y; the camera looks up at it from below: its back.
        let below = Camera::look_at(Vec3::new(0.0, -5.0, 0.01), Vec3::ZERO, Vec3::Z).orthographic(
            (-2.0, 2.0),
            (-2.0, 2.0),
            0.1,
            20.0,
        );
        let light = [LightDesc::new(
            LightKind::Directional { direction: Vec3::Y },
            Vec3::ONE,
        )];
        let mut settings = LightingSettings {
            tonemap: Tonemap::None,
            ..Default::default()
        };
        let draw = |material: &Material, settings: &LightingSettings| {
            let objects = [ashlight_passes::SceneObject {
                primitive: &quad,
                world: Mat4::IDENTITY,
                material,
                casts_shadows: false,
                planar_receiver: None,
                deformable: None,
            }];
            common::render(ctx, &objects, &below, &light, settings, 64, 64)
        };
        let culled = draw(&one_sided, &settings);
        assert_eq!(
            culled.ldr_at(32, 32),
            [0, 0, 0, 255],
            "back face of a single-sided material is culled"
        );
        let drawn = draw(&two_sided, &settings);
        assert!(
            drawn.ldr_at(32, 32)[0] > 100,
            "two-sided: the back is lit with the flipped normal"
        );
        settings.wireframe = true;
        let wire = draw(&two_sided, &settings);
        // The quad's border and diagonal are drawn, its interior is background.
        assert_eq!(wire.ldr_at(20, 44), [0, 0, 0, 255]);
        // Border and diagonal only: a few hundred pixels, not the filled 64².
        let lit = wire.ldr.iter().filter(|p| p[0] > 0).count();
        assert!((100..800).contains(&lit), "{lit} wireframe pixels");
    });
}

#[test]
fn pcf_kernels_soften_only_shadow_edges_and_keep_lit_and_shadowed_areas_exact() {
    // Visibility is the mean of (2r + 1)^2 depth comparisons: where every texel of the
    // kernel agrees (fully lit or fully shadowed) it is exactly 1 or 0 for every radius, so
    // a kernel that took a wrong texel count or a wrong normalisation would change pixels far
    // from any shadow edge too. Larger kernels widen the penumbra.
    with_clean_context(|ctx| {
        let m = meshes();
        // Straight down: shadow-map texels are squares on the floor, about 3 pixels wide.
        let mut light = sun();
        light.kind = LightKind::Directional {
            direction: Vec3::NEG_Y,
        };
        light.shadows = true;
        let mut s = setup(phong(20.0, 0.0), vec![light]);
        s.settings.shadows.techniques = ShadowTechniques {
            maps: false,
            planar: false,
        };
        let unshadowed = gpu_render(ctx, &m, &s);
        s.settings.shadows.techniques.maps = true;
        s.settings.shadows.receiver_bias = 0.001;
        // A 1024² map: a texel spans about 1.5 pixels of the floor here (measured from the
        // hard shadow's steps, about 6 pixels with a 256² map).
        s.settings.shadows.map_size = 1024;
        let mut renders = Vec::new();
        for radius in 0..=3 {
            s.settings.shadows.pcf_radius = radius;
            renders.push(gpu_render(ctx, &m, &s));
        }
        let hard = &renders[0];
        renders[3].save("pcf_radius_3");
        // Pixels the hard shadow darkens.
        let shadowed = |x: u32, y: u32| hard.ldr_at(x, y) != unshadowed.ldr_at(x, y);
        let near_edge = |x: u32, y: u32, reach: u32| {
            let (mut inside, mut outside) = (false, false);
            for yy in y.saturating_sub(reach)..=(y + reach).min(SIZE - 1) {
                for xx in x.saturating_sub(reach)..=(x + reach).min(SIZE - 1) {
                    if shadowed(xx, yy) {
                        inside = true;
                    } else {
                        outside = true;
                    }
                }
            }
            inside && outside
        };
        let reference = reference_scene(&s, true);
        let on_floor = |x: u32, y: u32| {
            reference
                .trace_pixel(x, y, SIZE, SIZE)
                .is_some_and(|p| p.object == 1)
        };
        let in_shadow = (0..SIZE)
            .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
            .filter(|&(x, y)| shadowed(x, y))
            .count();
        assert!(in_shadow > 300, "only {in_shadow} shadowed pixels");
        let mut previous = 0;
        for (radius, soft) in renders.iter().enumerate().skip(1) {
            let differing: Vec<(u32, u32)> = (0..SIZE)
                .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
                .filter(|&(x, y)| hard.ldr_at(x, y) != soft.ldr_at(x, y))
                .collect();
            // A kernel reaches r texels, under 2r pixels; two more for the edge's own texel.
            let reach = 2 * radius as u32 + 2;
            // On the floor (object 1): the sphere's own terminator is a shadow edge too, one
            // the hard-shadow mask does not show.
            let far: Vec<_> = differing
                .iter()
                .filter(|&&(x, y)| on_floor(x, y) && !near_edge(x, y, reach))
                .collect();
            println!(
                "PCF radius {radius}: {} pixels differ from radius 0, {} of them more than {reach} px from a shadow edge",
                differing.len(),
                far.len()
            );
            assert!(
                differing.len() > previous,
                "radius {radius}: the penumbra must widen"
            );
            assert!(
                far.is_empty(),
                "radius {radius}: pixels away from edges changed: {far:?}"
            );
            previous = differing.len();
        }
    });
}
