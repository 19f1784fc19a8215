// Depth from a light's point of view, for shadow maps (docs/equations.md S2.2). Depth only: no
// fragment shader. Depth bias is rasteriser state. The CPU multiplies the light's
// clip-from-world by each draw's world matrix, so no vertex reads a buffer.

struct ShadowPush {
    clip_from_local: mat4x4<f32>,
}

var<immediate> push: ShadowPush;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return push.clip_from_local * vec4<f32>(position, 1.0);
}
