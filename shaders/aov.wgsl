// Auxiliary outputs, one sample per pixel (never anti-aliased): linear view-space depth,
// world-space shading normal, diffuse albedo and the draw (instance) index + 1.

#include "frame.wgsl"

#include "draw_push.wgsl"

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) depth: f32,
    @location(1) normal: vec3<f32>,
}

struct Targets {
    @location(0) depth: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) albedo: vec4<f32>,
    @location(3) instance: vec4<u32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Varyings {
    let d = draws[push.draw];
    let view = frame.view_from_world * d.world_from_local * vec4<f32>(position, 1.0);
    var out: Varyings;
    out.clip = frame.clip_from_view * view;
    out.depth = -view.z;
    out.normal = (d.normal_from_local * vec4<f32>(normal, 0.0)).xyz;
    return out;
}

@fragment
fn fs_main(in: Varyings, @builtin(front_facing) front_facing: bool) -> Targets {
    let mat = draw_material;
    var n = normalize(in.normal);
    if !front_facing {
        n = -n;
    }
    // select(), not `if`: a branch on uniform data alone makes lavapipe 22.3 recompile the
    // shader at every bind (docs/lavapipe.md).
    let model = frame.model;
    var albedo = select(mat.diffuse.rgb, mat.ct_diffuse.rgb, model == MODEL_COOK_TORRANCE);
    albedo = select(albedo, mat.base_color.rgb, model == MODEL_GLTF);
    var out: Targets;
    out.depth = vec4<f32>(in.depth, 0.0, 0.0, 1.0);
    out.normal = vec4<f32>(n, 1.0);
    out.albedo = vec4<f32>(albedo, 1.0);
    out.instance = vec4<u32>(push.draw + 1u, 0u, 0u, 1u);
    return out;
}
