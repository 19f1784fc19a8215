// Unlit geometry in a constant colour: the trivial pipeline (the benchmarks' floor) and the
// foundation's triangle test. Positions are transformed by one clip-from-world matrix in
// Vulkan clip space (ashlight's projections contain the y flip; see ashlight_shaders::convention).

#include "color.wgsl"

struct SolidConstants {
    clip_from_world: mat4x4<f32>,
    // Multiplies the vertex colour.
    tint: vec4<f32>,
}

var<immediate> constants: SolidConstants;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) color: vec4<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) color: vec4<f32>) -> VertexOutput {
    var out: VertexOutput;
    out.clip_position = constants.clip_from_world * vec4<f32>(position, 1.0);
    out.color = color * constants.tint;
    return out;
}

// Linear colour, for HDR (float) targets and *_SRGB targets.
@fragment
fn fs_linear(in: VertexOutput) -> @location(0) vec4<f32> {
    return in.color;
}

// sRGB-encoded colour, for UNORM targets that are written to PNG as they are.
@fragment
fn fs_srgb(in: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(linear_to_srgb(in.color.rgb), in.color.a);
}
