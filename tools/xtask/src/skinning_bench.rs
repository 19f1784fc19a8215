//! `cargo run --release -p xtask -- skinning-bench [VERTICES]`: the deformation pass's cost
//! (docs/animation.md §7). A sphere of about VERTICES vertices (default 100,000) on three
//! joints, re-posed every frame, rendered at 256² without shadows, against the same mesh
//! standing still (its upload kept) and skinned on the CPU and uploaded anew each frame. The
//! pass's cost is the difference of median wall times: lavapipe's timestamps around the
//! dispatch miss its work.

use ashlight::device::{Context, ContextDesc};
use ashlight::scene::animate::skin_primitive;
use ashlight::scene::{procedural, Material, Primitive};
use ashlight::{
    Deformable, Deforming, Object, ObjectPose, Preset, Readback, RenderOptions, RenderScene,
    Renderer, ShadowMode,
};
use glam::{Mat4, Quat, Vec3, Vec4};
use std::time::Instant;

const FRAMES: usize = 40;

/// A unit sphere of about `vertices` vertices, skinned to three joints by height.
fn rigged_sphere(vertices: usize) -> Primitive {
    let stacks = ((vertices as f64 / 2.0).sqrt() as u32).max(4);
    let mut prim = procedural::sphere(1.0, stacks * 2, stacks);
    let n = prim.positions.len();
    prim.joints = vec![[0, 1, 2, 0]; n];
    prim.weights = prim
        .positions
        .iter()
        .map(|p| {
            let up = (p.y * 0.5 + 0.5).clamp(0.0, 1.0);
            Vec4::new((1.0 - up) * 0.7, up * 0.7, 0.3, 0.0)
        })
        .collect();
    prim
}

/// Frame `i`'s joint matrices.
fn joints(i: usize) -> Vec<Mat4> {
    let a = i as f32 * 0.05;
    vec![
        Mat4::IDENTITY,
        Mat4::from_rotation_translation(Quat::from_rotation_z(a.sin()), Vec3::new(0.0, 0.2, 0.0)),
        Mat4::from_rotation_y(a),
    ]
}

fn scene(prim: Primitive, deforming: Option<Deforming>) -> RenderScene {
    RenderScene {
        name: "skinned sphere".into(),
        objects: vec![Object {
            primitive: prim,
            world: Mat4::IDENTITY,
            material: 0,
            casts_shadows: false,
            planar_receiver: None,
            deforming,
        }],
        materials: vec![Material::default()],
        textures: Vec::new(),
        lights: Vec::new(),
        cameras: Vec::new(),
        preset: Preset {
            settings: Default::default(),
            camera: None,
            size: None,
        },
        environment: None,
        animation: None,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs the benchmark and prints its table.
pub(crate) fn run(vertices: usize) -> Result<(), Box<dyn std::error::Error>> {
    let prim = rigged_sphere(vertices);
    let count = prim.positions.len();
    let mut renderer = Renderer::with_context(Context::new(ContextDesc::default())?)?;
    let options = RenderOptions {
        width: 256,
        height: 256,
        shadows: Some(ShadowMode::Off),
        camera: ashlight::CameraOptions {
            position: Some(Vec3::new(0.0, 0.0, 5.0)),
            target: Some(Vec3::ZERO),
            ..Default::default()
        },
        ..RenderOptions::default()
    };
    let extent = ashlight::scene::Aabb {
        min: Vec3::splat(-2.0),
        max: Vec3::splat(2.0),
    };
    let posed = |i: usize| {
        scene(
            prim.clone(),
            Some(Deforming {
                deformable: Deformable {
                    joint_count: 3,
                    extent,
                },
                pose: ObjectPose {
                    joints: joints(i),
                    morph_weights: Vec::new(),
                },
            }),
        )
    };
    let mut timestamp = Vec::new();
    let gpu = frames(&mut renderer, &options, posed, |out| {
        let deform = out.timings.passes.iter().find(|p| p.0 == "deform");
        timestamp.extend(deform.and_then(|p| p.1));
    })?;
    let still = scene(prim.clone(), None);
    let rest = frames(&mut renderer, &options, |_| still.clone(), |_| {})?;
    let cpu = frames(
        &mut renderer,
        &options,
        |i| scene(skin_primitive(&prim, &joints(i)), None),
        |_| {},
    )?;
    let per_1e5 = |ms: f64| ms * 1e5 / count as f64;
    println!("{count} skinned vertices, 3 joints, 256x256, {FRAMES} frames each (median wall ms)");
    println!("still mesh, upload kept         {rest:8.2}");
    println!(
        "skinned on the GPU (deform pass) {gpu:8.2}   pass: {:.2} ms per 10^5 vertices",
        per_1e5(gpu - rest)
    );
    println!("skinned on the CPU, uploaded     {cpu:8.2}   skinning and upload: {:.2} ms per 10^5 vertices", per_1e5(cpu - rest));
    println!(
        "(its own timestamps say {:.3} ms: on lavapipe they miss the dispatch's work)",
        median(timestamp)
    );
    Ok(())
}

/// The median wall time of [`FRAMES`] renders of `scene_of(i)` after one warm-up, each output
/// handed to `look`.
fn frames(
    renderer: &mut Renderer,
    options: &RenderOptions,
    scene_of: impl Fn(usize) -> RenderScene,
    mut look: impl FnMut(&ashlight::RenderOutput),
) -> Result<f64, Box<dyn std::error::Error>> {
    let mut walls = Vec::new();
    for i in 0..=FRAMES {
        let scene = scene_of(i);
        let start = Instant::now();
        let out = renderer.render(&scene, options, Readback::Ldr8)?;
        if i > 0 {
            walls.push(start.elapsed().as_secs_f64() * 1e3);
            look(&out);
        }
    }
    Ok(median(walls))
}
