// The benchmarks' floor: the same geometry and camera drawn with the most trivial pipeline
// there is — depth test and a constant colour, nothing else.

#include "frame.wgsl"

#include "draw_push.wgsl"

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return clip_position(push.draw, position);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(0.5, 0.5, 0.5, 1.0);
}
