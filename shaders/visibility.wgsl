// The visibility pass of deferred multisampled shading (deferred.wgsl): every sample keeps
// which triangle of the scene (and so of which draw) is nearest, nothing else. The fragment
// shader is as cheap as a fragment shader gets — on lavapipe, which runs fragment shaders
// once per sample under multisampling, that is the point.

enable primitive_index;

#include "frame.wgsl"

struct DrawPush {
    draw: u32,
    // The scene-wide index of the draw's first triangle.
    first_triangle: u32,
}

var<immediate> push: DrawPush;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    // The forward pass's depths: the blended draws test against them.
    return clip_position(push.draw, position);
}

// The scene-wide triangle index + 1 (0: nothing drawn), with VISIBILITY_FRONT_FACING: the
// deferred shading reads the draw from the triangle (GpuScene's DeferredGeometry).
@fragment
fn fs_main(@builtin(primitive_index) triangle: u32, @builtin(front_facing) front_facing: bool) -> @location(0) u32 {
    let front = select(0u, VISIBILITY_FRONT_FACING, front_facing);
    return (push.first_triangle + triangle + 1u) | front;
}
