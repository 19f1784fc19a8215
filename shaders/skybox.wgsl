// The environment drawn as the background: a full-screen triangle at the far plane (depth
// 1, depth test LESS_OR_EQUAL, so only pixels nothing else covered), each pixel showing the
// radiance of its view ray's world direction.

#include "frame.wgsl"
#include "environment.wgsl"

struct SkyVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> SkyVaryings {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    let ndc = uv * 2.0 - 1.0;
    var out: SkyVaryings;
    out.clip = vec4<f32>(ndc, 1.0, 1.0);
    out.ndc = ndc;
    return out;
}

@fragment
fn fs_main(in: SkyVaryings) -> @location(0) vec4<f32> {
    // A point on the far plane in view space, then its direction in world space.
    let far = frame.view_from_clip * vec4<f32>(in.ndc, 1.0, 1.0);
    // Orthographic: every ray is parallel to the view axis (select(), not `if`: see
    // docs/lavapipe.md).
    let orthographic = frame.clip_from_view[3][3] == 1.0;
    let ray = select(far.xyz / far.w, vec3<f32>(0.0, 0.0, -1.0), orthographic);
    return vec4<f32>(environment_radiance(view_to_world(normalize(ray))), 1.0);
}
