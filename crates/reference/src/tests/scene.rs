use glam::DVec3;

use super::{close, close3, deg};
use crate::camera::Camera;
use crate::cook_torrance::{shade_cook_torrance, CookTorranceMaterial, Metal};
use crate::lights::Light;
use crate::material::Material;
use crate::phong::{shade_phong, PhongMaterial};
use crate::scene::{AnalyticScene, Object, Silhouette, ViewerChoice};
use crate::surface::{fully_lit, SurfacePoint, Viewer};

const W: u32 = 64;
const H: u32 = 64;

fn phong() -> PhongMaterial {
    PhongMaterial {
        specular: DVec3::splat(0.5),
        shininess: 20.0,
        ..PhongMaterial::default()
    }
}

fn ortho_camera() -> Camera {
    Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y)
        .unwrap()
        .orthographic((-2.0, 2.0), (-2.0, 2.0), 0.1, 20.0)
        .unwrap()
}

fn sphere_scene(with_plane: bool) -> AnalyticScene {
    let mut objects = vec![Object::sphere(DVec3::ZERO, 1.0, Material::Phong(phong())).unwrap()];
    if with_plane {
        objects.push(
            Object::plane(
                DVec3::Z,
                DVec3::new(0.0, 0.0, -2.0),
                Material::Phong(phong()),
            )
            .unwrap(),
        );
    }
    AnalyticScene::new(
        ortho_camera(),
        objects,
        vec![Light::point(DVec3::new(2.0, 3.0, 4.0), DVec3::ONE)],
        DVec3::splat(0.1),
    )
}

#[test]
fn scene_orthographic_sphere_pixel_matches_direct_evaluation() {
    let scene = sphere_scene(false);
    let s = scene.trace_pixel(32, 32, W, H).unwrap();
    // Pixel centre (32.5, 32.5) → world (0.03125, −0.03125) (row 0 = top = +y).
    let (x, y) = (0.03125, -0.03125);
    close3(s.hit.point, [x, y, (1.0 - x * x - y * y).sqrt()], 1e-12);
    assert!(s.hit.front_facing);
    let point = SurfacePoint {
        position: s.hit.point,
        normal: s.hit.point,
        front_facing: true,
    };
    // An orthographic camera: the viewer at infinity along its +z axis.
    let viewer = Viewer::Infinite {
        toward_viewer: DVec3::Z,
    };
    let direct = shade_phong(
        &point,
        &viewer,
        &phong(),
        &scene.lights,
        &scene.globals,
        fully_lit,
    )
    .total();
    close3(
        scene.shade_pixel(32, 32, W, H).unwrap(),
        direct.to_array(),
        1e-12,
    );
    assert_eq!(scene.shade_pixel_rgb(32, 32, W, H), Some(direct.to_array()));
    // Depth of z = sqrt(..) under Ortho_vk(near 0.1, far 20) from the eye at z = 5.
    close(s.depth, (5.0 - s.hit.point.z - 0.1) / 19.9, 1e-12);
    assert_eq!(scene.shade_pixel(0, 0, W, H), None);
    // The plane behind catches the corner.
    let with_plane = sphere_scene(true);
    assert_eq!(
        with_plane.trace_pixel(0, 0, W, H).map(|s| s.object),
        Some(1)
    );
}

#[test]
fn scene_silhouette_classification() {
    let scene = sphere_scene(false);
    assert_eq!(scene.silhouette(32, 32, W, H, 1), Silhouette::Interior);
    assert_eq!(scene.silhouette(0, 0, W, H, 1), Silhouette::Background);
    // x = −1 is the rim: framebuffer column 16.
    assert_eq!(scene.silhouette(16, 32, W, H, 1), Silhouette::Edge);
    assert_eq!(scene.silhouette(15, 32, W, H, 1), Silhouette::Edge);
    assert_eq!(scene.silhouette(12, 32, W, H, 1), Silhouette::Background);
    let with_plane = sphere_scene(true);
    assert_eq!(with_plane.silhouette(16, 32, W, H, 1), Silhouette::Edge);
    assert_eq!(with_plane.silhouette(2, 2, W, H, 1), Silhouette::Interior);
}

#[test]
fn scene_analytic_shadow_gives_ambient_only_floor() {
    // Diffuse-only material so the lit floor is exactly ambient + ρ_d (ℓ·n = 1).
    let m = PhongMaterial::default();
    let sun = Light::directional(-DVec3::Y, DVec3::ONE)
        .unwrap()
        .with_shadows(true);
    let camera = Camera::look_at(
        DVec3::new(0.0, 2.0, 6.0),
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::Y,
    )
    .unwrap()
    .perspective(deg(40.0), 1.0, 0.5, 50.0)
    .unwrap();
    let scene = AnalyticScene::new(
        camera,
        vec![
            Object::sphere(DVec3::new(0.0, 0.5, 0.0), 0.5, Material::Phong(m)).unwrap(),
            Object::plane(DVec3::Y, DVec3::new(0.0, -1.0, 0.0), Material::Phong(m)).unwrap(),
        ],
        vec![sun],
        DVec3::splat(0.1),
    );
    let ambient_only = m.ambient * 0.1 + m.emissive;
    let mut shadowed = 0;
    let mut lit = 0;
    for y in 0..H {
        for x in 0..W {
            let Some(s) = scene.trace_pixel(x, y, W, H) else {
                continue;
            };
            if s.object != 1 || scene.silhouette(x, y, W, H, 1) != Silhouette::Interior {
                continue;
            }
            let c = scene.shade_pixel(x, y, W, H).unwrap();
            let r2 = s.hit.point.x.powi(2) + s.hit.point.z.powi(2);
            if r2 < 0.25 {
                close3(c, ambient_only.to_array(), 1e-12);
                shadowed += 1;
            } else {
                close3(c, (ambient_only + m.diffuse).to_array(), 1e-12);
                lit += 1;
            }
        }
    }
    assert!(shadowed > 10 && lit > 100, "shadowed {shadowed}, lit {lit}");
}

#[test]
fn scene_perspective_cook_torrance_and_viewer_modes() {
    let gold = CookTorranceMaterial::metal(Metal::Gold, 0.4).unwrap();
    let camera = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y)
        .unwrap()
        .perspective(deg(55.0), 0.75, 1.0, 50.0)
        .unwrap();
    let lights = vec![
        Light::point(DVec3::new(-6.0, 6.0, 6.0), DVec3::splat(0.35)),
        Light::point(DVec3::new(0.0, 0.0, 10.0), DVec3::splat(0.35)),
    ];
    let mut scene = AnalyticScene::new(
        camera,
        vec![Object::sphere(DVec3::ZERO, 1.0, Material::CookTorrance(gold)).unwrap()],
        lights,
        DVec3::splat(0.2),
    );
    let (w, h) = (48, 64);
    for (x, y) in [(24, 32), (20, 28), (27, 35)] {
        let s = scene.trace_pixel(x, y, w, h).unwrap();
        let fb = scene
            .camera
            .world_to_framebuffer(s.hit.point, w, h)
            .unwrap();
        close(fb.x, f64::from(x) + 0.5, 1e-9);
        close(fb.y, f64::from(y) + 0.5, 1e-9);
        let p = SurfacePoint {
            position: s.hit.point,
            normal: s.hit.normal,
            front_facing: true,
        };
        let local = Viewer::Local {
            eye: DVec3::new(0.0, 0.0, 10.0),
        };
        let direct =
            shade_cook_torrance(&p, &local, &gold, &scene.lights, &scene.globals, fully_lit);
        close3(
            scene.shade_pixel(x, y, w, h).unwrap(),
            direct.total().to_array(),
            1e-12,
        );
    }
    scene.viewer = ViewerChoice::Infinite;
    let s = scene.trace_pixel(20, 28, w, h).unwrap();
    let p = SurfacePoint {
        position: s.hit.point,
        normal: s.hit.normal,
        front_facing: true,
    };
    let inf = Viewer::Infinite {
        toward_viewer: DVec3::Z,
    };
    let direct = shade_cook_torrance(&p, &inf, &gold, &scene.lights, &scene.globals, fully_lit);
    close3(
        scene.shade_pixel(20, 28, w, h).unwrap(),
        direct.total().to_array(),
        1e-12,
    );
}

#[test]
fn scene_back_faces_culling_and_two_sided() {
    let m = phong();
    let light = Light::point(DVec3::new(0.0, 0.0, 3.0), DVec3::ONE);
    // A plane at z = 0 whose front faces away from the camera.
    let mut away = Object::plane(-DVec3::Z, DVec3::ZERO, Material::Phong(m)).unwrap();
    let scene = AnalyticScene::new(ortho_camera(), vec![away], vec![light], DVec3::splat(0.1));
    let s = scene.trace_pixel(32, 32, W, H).unwrap();
    assert!(!s.hit.front_facing);
    let two_sided = scene.shade_pixel(32, 32, W, H).unwrap();
    let mut one_sided = scene.clone();
    one_sided.globals.two_sided = false;
    let unflipped = one_sided.shade_pixel(32, 32, W, H).unwrap();
    // Two-sided: lit like a front face; one-sided: ambient + emissive only.
    assert!(two_sided.x > unflipped.x);
    close3(unflipped, (m.ambient * 0.1).to_array(), 1e-12);
    away.cull_back_faces = true;
    let culled = AnalyticScene::new(ortho_camera(), vec![away], vec![light], DVec3::splat(0.1));
    assert_eq!(culled.shade_pixel(32, 32, W, H), None);
}

#[test]
fn an_orthographic_camera_puts_the_viewer_at_infinity_unless_asked_otherwise() {
    let ortho = Camera::look_at(DVec3::new(1.0, 2.0, 10.0), DVec3::ZERO, DVec3::Y)
        .unwrap()
        .orthographic((-2.0, 2.0), (-2.0, 2.0), 0.1, 30.0)
        .unwrap();
    let toward = ortho.toward_viewer();
    let mut scene = AnalyticScene::new(ortho, vec![], vec![], DVec3::ZERO);
    match scene.viewer() {
        Viewer::Infinite { toward_viewer } => close3(toward_viewer, toward.to_array(), 1e-12),
        other => panic!("{other:?}"),
    }
    scene.viewer = ViewerChoice::Local;
    assert!(matches!(scene.viewer(), Viewer::Local { .. }));
    let perspective = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y)
        .unwrap()
        .perspective(deg(50.0), 1.0, 0.1, 30.0)
        .unwrap();
    let scene = AnalyticScene::new(perspective, vec![], vec![], DVec3::ZERO);
    assert!(matches!(scene.viewer(), Viewer::Local { .. }));
}
