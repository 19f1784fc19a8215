// The debug-normals view: every pixel shows the interpolated shading normal of the nearest
// surface in view space, encoded as colour `0.5 · n + 0.5` (x right → red, y up → green,
// z towards the viewer → blue), back faces with their normal flipped to face the viewer.
// The background stays clear (0, 0, 0, 0).

#include "frame.wgsl"

#include "draw_push.wgsl"

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_view: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Varyings {
    let normal_world = draws[push.draw].normal_from_local * vec4<f32>(normal, 0.0);
    return Varyings(clip_position(push.draw, position), (frame.view_from_world * normal_world).xyz);
}

@fragment
fn fs_main(in: Varyings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    let n = normalize(in.normal_view) * select(-1.0, 1.0, front_facing);
    return vec4<f32>(0.5 * n + vec3<f32>(0.5), 1.0);
}
