// Planar projected shadows (docs/equations.md S2.1): the caster is drawn through the shadow matrix
// S that flattens it onto the receiver plane along rays from the light, in a shadow colour.
// The stencil test (set up by the pass) keeps each pixel from darkening twice.

#include "frame.wgsl"

struct PlanarPush {
    // World -> world projection onto the receiver plane.
    shadow_matrix: mat4x4<f32>,
    // Premultiplied shadow colour and alpha.
    color: vec4<f32>,
    draw: u32,
}

var<immediate> push: PlanarPush;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    let world = draws[push.draw].world_from_local * vec4<f32>(position, 1.0);
    return frame.clip_from_view * frame.view_from_world * (push.shadow_matrix * world);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return push.color;
}
