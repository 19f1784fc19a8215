// The debug-normals view: every pixel shows the interpolated shading normal of the nearest
// surface in view space, encoded as colour `0.5 · n + 0.5` (x right → red, y up → green,
// z towards the viewer → blue), back faces with their normal flipped to face the viewer.
// The background stays clear (0, 0, 0, 0).

#include "frame.wgsl"

struct DrawPush {
    draw: u32,
}

var<immediate> push: DrawPush;

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Varyings {
    let d = draws[push.draw];
    let view = frame.view_from_world * d.world_from_local * vec4<f32>(position, 1.0);
    var out: Varyings;
    out.clip = frame.clip_from_view * view;
    out.normal = (frame.view_from_world * d.normal_from_local * vec4<f32>(normal, 0.0)).xyz;
    return out;
}

@fragment
fn fs_main(in: Varyings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    let n = normalize(in.normal) * select(-1.0, 1.0, front_facing);
    return vec4<f32>(0.5 * n + vec3<f32>(0.5), 1.0);
}
