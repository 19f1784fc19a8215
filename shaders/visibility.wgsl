// The visibility pass of deferred multisampled shading (deferred.wgsl): every sample keeps
// which draw and which of its triangles is nearest, nothing else. The fragment shader is as
// cheap as a fragment shader gets — on lavapipe, which runs fragment shaders once per
// sample under multisampling, that is the point.

enable primitive_index;

#include "frame.wgsl"

struct DrawPush {
    draw: u32,
}

var<immediate> push: DrawPush;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    // The same products in the same order as the forward pass (surface.wgsl's to_view), so
    // that the depths the blended draws test against are the forward pass's.
    let world = draws[push.draw].world_from_local * vec4<f32>(position, 1.0);
    return frame.clip_from_view * (frame.view_from_world * world);
}

// x: draw index + 1 (0: nothing drawn), with VISIBILITY_FRONT_FACING; y: triangle index
// within the draw.
@fragment
fn fs_main(@builtin(primitive_index) triangle: u32, @builtin(front_facing) front_facing: bool) -> @location(0) vec2<u32> {
    let front = select(0u, VISIBILITY_FRONT_FACING, front_facing);
    return vec2<u32>((push.draw + 1u) | front, triangle);
}
