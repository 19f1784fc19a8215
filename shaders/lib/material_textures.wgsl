// A draw's material textures (bindings 6..17 of set 0, pushed per material): base colour
// (sRGB), metallic-roughness, normal, occlusion, emissive (sRGB) and a bump height map, each
// with its sampler; and how a material reads them (texture coordinate set, KHR_texture_transform).

#include "frame.wgsl"
#include "specialization.wgsl"

@group(0) @binding(6) var base_color_texture: texture_2d<f32>;
@group(0) @binding(7) var base_color_sampler: sampler;
@group(0) @binding(8) var metallic_roughness_texture: texture_2d<f32>;
@group(0) @binding(9) var metallic_roughness_sampler: sampler;
@group(0) @binding(10) var normal_texture: texture_2d<f32>;
@group(0) @binding(11) var normal_sampler: sampler;
@group(0) @binding(12) var occlusion_texture: texture_2d<f32>;
@group(0) @binding(13) var occlusion_sampler: sampler;
@group(0) @binding(14) var emissive_texture: texture_2d<f32>;
@group(0) @binding(15) var emissive_sampler: sampler;
@group(0) @binding(16) var height_texture: texture_2d<f32>;
@group(0) @binding(17) var height_sampler: sampler;

fn has_texture(mat: Material, slot: u32) -> bool {
    return (MATERIAL_TEXTURES & (1u << slot)) != 0u;
}

// The texture coordinates a slot reads: its set, then its KHR_texture_transform.
fn slot_uv(mat: Material, slot: u32, uv0: vec2<f32>, uv1: vec2<f32>) -> vec2<f32> {
    let uv = select(uv0, uv1, (MATERIAL_TEXCOORD1 & (1u << slot)) != 0u);
    let r0 = mat.uv_transform[2u * slot];
    let r1 = mat.uv_transform[2u * slot + 1u];
    return vec2<f32>(dot(r0.xyz, vec3<f32>(uv, 1.0)), dot(r1.xyz, vec3<f32>(uv, 1.0)));
}

// Screen-space derivatives of the position and both texture coordinate sets. Take them at
// the top of a fragment shader, in uniform control flow (before any discard or branch on
// varyings): derivatives are undefined anywhere else.
struct Derivatives {
    dp_dx: vec3<f32>,
    dp_dy: vec3<f32>,
    duv0_dx: vec2<f32>,
    duv0_dy: vec2<f32>,
    duv1_dx: vec2<f32>,
    duv1_dy: vec2<f32>,
}

fn derivatives(p: vec3<f32>, uv0: vec2<f32>, uv1: vec2<f32>) -> Derivatives {
    var d: Derivatives;
    d.dp_dx = dpdx(p);
    d.dp_dy = dpdy(p);
    d.duv0_dx = dpdx(uv0);
    d.duv0_dy = dpdy(uv0);
    d.duv1_dx = dpdx(uv1);
    d.duv1_dy = dpdy(uv1);
    return d;
}

// The derivatives of a slot's (transformed) texture coordinates.
fn slot_uv_derivatives(mat: Material, slot: u32, d: Derivatives) -> mat2x2<f32> {
    let second = (MATERIAL_TEXCOORD1 & (1u << slot)) != 0u;
    let dx = select(d.duv0_dx, d.duv1_dx, second);
    let dy = select(d.duv0_dy, d.duv1_dy, second);
    let r0 = mat.uv_transform[2u * slot].xy;
    let r1 = mat.uv_transform[2u * slot + 1u].xy;
    let m = mat2x2<f32>(vec2<f32>(r0.x, r1.x), vec2<f32>(r0.y, r1.y));
    return mat2x2<f32>(m * dx, m * dy);
}

// What the material's textures give at one fragment.
struct Surface {
    // Base colour × vertex colour (× factor for the glTF BRDF), with alpha.
    color: vec4<f32>,
    // The colour texture alone (× vertex colour): what modulates Phong's non-specular part.
    texture: vec4<f32>,
    // glTF metallic and perceptual roughness.
    metallic: f32,
    roughness: f32,
    // Ambient occlusion factor.
    occlusion: f32,
    // The emissive texture (white without one): it multiplies the emissive factor.
    emissive: vec3<f32>,
}

// Samples with explicit gradients: implicit ones are undefined outside uniform control flow.
// (Tried for speed: with implicit ones lavapipe 22.3 picked far too sharp levels in this
// shader and the textured goldens aliased.)
fn sample_slot(t: texture_2d<f32>, s: sampler, mat: Material, slot: u32, uv0: vec2<f32>, uv1: vec2<f32>, d: Derivatives) -> vec4<f32> {
    let g = slot_uv_derivatives(mat, slot, d);
    return textureSampleGrad(t, s, slot_uv(mat, slot, uv0, uv1), g[0], g[1]);
}

fn sample_surface(mat: Material, uv0: vec2<f32>, uv1: vec2<f32>, vertex_color: vec4<f32>, d: Derivatives) -> Surface {
    var out: Surface;
    var tex = vec4<f32>(1.0);
    if has_texture(mat, TEX_BASE_COLOR) {
        tex = sample_slot(base_color_texture, base_color_sampler, mat, TEX_BASE_COLOR, uv0, uv1, d);
    }
    if MATERIAL_VERTEX_COLORS {
        tex = tex * vertex_color;
    }
    out.texture = tex;
    out.color = mat.base_color * tex;
    out.metallic = mat.metallic;
    out.roughness = mat.roughness;
    var mr = vec4<f32>(1.0);
    if has_texture(mat, TEX_METALLIC_ROUGHNESS) {
        mr = sample_slot(metallic_roughness_texture, metallic_roughness_sampler, mat, TEX_METALLIC_ROUGHNESS, uv0, uv1, d);
        out.roughness = out.roughness * mr.g;
        out.metallic = out.metallic * mr.b;
    }
    out.occlusion = 1.0;
    if has_texture(mat, TEX_OCCLUSION) {
        var o = mr.r;
        if !has_texture(mat, TEX_OCCLUSION_IN_METALLIC_ROUGHNESS) {
            o = sample_slot(occlusion_texture, occlusion_sampler, mat, TEX_OCCLUSION, uv0, uv1, d).r;
        }
        out.occlusion = 1.0 + mat.occlusion_strength * (o - 1.0);
    }
    out.emissive = vec3<f32>(1.0);
    if has_texture(mat, TEX_EMISSIVE) {
        out.emissive = sample_slot(emissive_texture, emissive_sampler, mat, TEX_EMISSIVE, uv0, uv1, d).rgb;
    }
    return out;
}

// The normal map's tangent-space normal at a fragment (+z without one).
fn sample_normal_map(mat: Material, uv0: vec2<f32>, uv1: vec2<f32>, d: Derivatives) -> vec3<f32> {
    if has_texture(mat, TEX_NORMAL) {
        let ts = sample_slot(normal_texture, normal_sampler, mat, TEX_NORMAL, uv0, uv1, d).xyz * 2.0 - vec3<f32>(1.0);
        return vec3<f32>(ts.xy * mat.normal_scale, ts.z);
    }
    return vec3<f32>(0.0, 0.0, 1.0);
}

// The shading normal after normal or bump mapping (docs/textures.md §5). `n` is the
// interpolated unit normal, `t` the tangent (w: handedness), `ts` what sample_normal_map
// gave.
fn perturbed_normal(mat: Material, n: vec3<f32>, t: vec4<f32>, ts: vec3<f32>, d: Derivatives, uv0: vec2<f32>, uv1: vec2<f32>) -> vec3<f32> {
    if has_texture(mat, TEX_NORMAL) && length(t.xyz) > 1e-6 {
        let tangent = normalize(t.xyz - n * dot(n, t.xyz));
        let bitangent = cross(n, tangent) * select(1.0, -1.0, t.w < 0.0);
        return normalize(tangent * ts.x + bitangent * ts.y + n * ts.z);
    }
    if has_texture(mat, TEX_HEIGHT) {
        // Blinn's bump mapping (VI.5) with the surface partials from screen derivatives.
        let uv = slot_uv(mat, TEX_HEIGHT, uv0, uv1);
        let g = slot_uv_derivatives(mat, TEX_HEIGHT, d);
        let duv_dx = g[0];
        let duv_dy = g[1];
        let det = duv_dx.x * duv_dy.y - duv_dx.y * duv_dy.x;
        if abs(det) < 1e-12 {
            return n;
        }
        // Partials of p with respect to the texture coordinates (s, t).
        let p_u = (d.dp_dx * duv_dy.y - d.dp_dy * duv_dx.y) / det;
        let p_v = (d.dp_dy * duv_dx.x - d.dp_dx * duv_dy.x) / det;
        let size = vec2<f32>(textureDimensions(height_texture));
        let h = 1.0 / size;
        let scale = mat.height_scale;
        let d0 = textureSampleGrad(height_texture, height_sampler, uv, duv_dx, duv_dy).r;
        let d_u = scale * (textureSampleGrad(height_texture, height_sampler, uv + vec2<f32>(h.x, 0.0), duv_dx, duv_dy).r - d0) / h.x;
        let d_v = scale * (textureSampleGrad(height_texture, height_sampler, uv + vec2<f32>(0.0, h.y), duv_dx, duv_dy).r - d0) / h.y;
        // The surface displaced along the shading normal n: p* = p + d·n, so
        // m = p*_u × p*_v ≈ p_u × p_v + d_u (n × p_v) − d_v (n × p_u)   (VI.5).
        // p_u × p_v is s·|p_u × p_v|·n (s = −1 for mirrored coordinates); replacing the facet
        // normal by the smooth n and orienting the result like n gives n + s·perturbation.
        let base = cross(p_u, p_v);
        let area = length(base);
        if area < 1e-12 {
            return n;
        }
        let s = select(1.0, -1.0, dot(base, n) < 0.0);
        return normalize(n + s * (d_u * cross(n, p_v) - d_v * cross(n, p_u)) / area);
    }
    return n;
}
