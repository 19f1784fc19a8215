// The final pass: HDR (linear, scene-referred) in, exposure, a tone-map operator, sRGB
// encoding, 8-bit out (docs/equations.md S5).

#include "color.wgsl"

const TONEMAP_NONE: u32 = 0u;
const TONEMAP_REINHARD: u32 = 1u;
const TONEMAP_ACES: u32 = 2u;
const TONEMAP_PBR_NEUTRAL: u32 = 3u;

struct TonemapPush {
    // TONEMAP_*; "none" clamps.
    op: u32,
    // 2^EV.
    exposure: f32,
    // 1: divide colour by alpha first (straight-alpha output for transparent backgrounds).
    unpremultiply: u32,
    // 1: texels equal to the one at `background_texel` (the lighting pass's clear colour,
    // outside everything drawn) are written as `background`, which the host mapped and
    // cleared the rest of the output to — the same value on both sides of the region.
    has_background: u32,
    // The first texel this dispatch maps (it covers the region things were drawn in).
    origin: vec2<u32>,
    background_texel: vec2<u32>,
    background: vec4<f32>,
}

var<immediate> push: TonemapPush;

@group(0) @binding(0) var hdr: texture_2d<f32>;
@group(0) @binding(1) var ldr: texture_storage_2d<rgba8unorm, write>;
// The float entry point writes its own format at the same binding (a layout each).
@group(0) @binding(1) var ldr_float: texture_storage_2d<rgba32float, write>;

fn reinhard(x: vec3<f32>) -> vec3<f32> {
    return x / (vec3<f32>(1.0) + x);
}

// Narkowicz's fit of the ACES filmic curve.
fn aces_fitted(x: vec3<f32>) -> vec3<f32> {
    let a = 2.51;
    let b = 0.03;
    let c = 2.43;
    let d = 0.59;
    let e = 0.14;
    return clamp((x * (a * x + b)) / (x * (c * x + d) + e), vec3<f32>(0.0), vec3<f32>(1.0));
}

// Khronos PBR Neutral.
fn pbr_neutral(color_in: vec3<f32>) -> vec3<f32> {
    let start_compression = 0.8 - 0.04;
    let desaturation = 0.15;
    var color = color_in;
    let x = min(color.r, min(color.g, color.b));
    var offset = 0.04;
    if x < 0.08 {
        offset = x - 6.25 * x * x;
    }
    color = color - vec3<f32>(offset);
    let peak = max(color.r, max(color.g, color.b));
    if peak < start_compression {
        return color;
    }
    let d = 1.0 - start_compression;
    let new_peak = 1.0 - d * d / (peak + d - start_compression);
    color = color * (new_peak / peak);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(color, vec3<f32>(new_peak), g);
}

// The operator is picked with select(), not a `switch`: a branch on a push constant alone
// makes lavapipe 22.3 recompile the shader at every dispatch (docs/lavapipe.md). The curves
// are a few operations each; every texel evaluates all three.
fn tonemap(x: vec3<f32>) -> vec3<f32> {
    var mapped = x;
    mapped = select(mapped, reinhard(x), push.op == TONEMAP_REINHARD);
    mapped = select(mapped, aces_fitted(x), push.op == TONEMAP_ACES);
    mapped = select(mapped, pbr_neutral(x), push.op == TONEMAP_PBR_NEUTRAL);
    return mapped;
}

// The mapped, clamped, sRGB-encoded value of the HDR colour `hdr_colour`.
fn final_colour(hdr_colour: vec4<f32>) -> vec4<f32> {
    // `&`, not `&&`: the short circuit would be a branch on the push constant alone.
    let unpremultiply = (push.unpremultiply != 0u) & (hdr_colour.a > 0.0);
    let c = select(hdr_colour, vec4<f32>(hdr_colour.rgb / hdr_colour.a, hdr_colour.a), unpremultiply);
    let mapped = tonemap(max(c.rgb, vec3<f32>(0.0)) * push.exposure);
    return vec4<f32>(linear_to_srgb(mapped), clamp(c.a, 0.0, 1.0));
}

// The output texel invocation `id` writes and its value (`inside`: the texel is in the image).
// The dispatch covers the region rounded up to whole workgroups: invocations past the region
// map their texels too, to the value a pass over every texel gives them.
struct Mapped {
    inside: bool,
    texel: vec2<i32>,
    colour: vec4<f32>,
}

fn map_texel(id: vec2<u32>) -> Mapped {
    let p = id + push.origin;
    let size = textureDimensions(hdr);
    let texel = vec2<i32>(p);
    let c = textureLoad(hdr, texel, 0);
    let background = textureLoad(hdr, vec2<i32>(push.background_texel), 0);
    let is_background = (push.has_background != 0u) & all(c == background);
    let colour = select(final_colour(c), push.background, is_background);
    return Mapped(all(p < size), texel, colour);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let m = map_texel(id.xy);
    if m.inside {
        textureStore(ldr, m.texel, m.colour);
    }
}

// The same, into a float image (for 16-bit output).
@compute @workgroup_size(8, 8)
fn main_float(@builtin(global_invocation_id) id: vec3<u32>) {
    let m = map_texel(id.xy);
    if m.inside {
        textureStore(ldr_float, m.texel, m.colour);
    }
}
