// What the forward and deferred Phong-mode shaders share: a vertex in view space, and the
// whole per-fragment computation from interpolated attributes and their screen-space
// derivatives to the lit colour (S3.11, docs/textures.md). The forward pass interpolates with the
// rasterizer; the deferred pass (deferred.wgsl) reconstructs the same attributes from the
// visibility buffer.

#include "frame.wgsl"
#include "lighting.wgsl"
#include "material_textures.wgsl"

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv0: vec2<f32>,
    @location(3) uv1: vec2<f32>,
    @location(4) tangent: vec4<f32>,
    @location(5) color: vec4<f32>,
}

struct ViewVertex {
    p: vec3<f32>,
    n: vec3<f32>,
    t: vec4<f32>,
    clip: vec4<f32>,
}

fn to_view(in: VertexIn, draw: u32) -> ViewVertex {
    let d = draws[draw];
    return to_view_with(in, d.world_from_local, d.normal_from_local);
}

// `to_view` with the draw's matrices given.
fn to_view_with(in: VertexIn, world_from_local: mat4x4<f32>, normal_from_local: mat4x4<f32>) -> ViewVertex {
    let world = world_from_local * vec4<f32>(in.position, 1.0);
    let normal_world = (normal_from_local * vec4<f32>(in.normal, 0.0)).xyz;
    let tangent_world = (world_from_local * vec4<f32>(in.tangent.xyz, 0.0)).xyz;
    return world_to_view(world, normal_world, vec4<f32>(tangent_world, in.tangent.w));
}

// A vertex already in world space (position, normal, tangent with its bitangent sign in w)
// in view and clip space.
fn world_to_view(world: vec4<f32>, normal_world: vec3<f32>, tangent_world: vec4<f32>) -> ViewVertex {
    let view = frame.view_from_world * world;
    var out: ViewVertex;
    out.p = view.xyz;
    out.n = (frame.view_from_world * vec4<f32>(normal_world, 0.0)).xyz;
    out.t = vec4<f32>((frame.view_from_world * vec4<f32>(tangent_world.xyz, 0.0)).xyz, tangent_world.w);
    out.clip = frame.clip_from_view * view;
    return out;
}

fn two_sided() -> bool {
    return lighting_flag(FLAG_TWO_SIDED);
}

// The material with what its textures say at this fragment, for `shade`.
fn textured_material(mat_in: Material, surface: Surface) -> Material {
    var mat = mat_in;
    mat.base_color = surface.color;
    mat.metallic = surface.metallic;
    mat.roughness = surface.roughness;
    // Occlusion darkens the ambient terms of every model.
    mat.ambient = mat.ambient * surface.occlusion;
    mat.ct_ambient = mat.ct_ambient * surface.occlusion;
    mat.emissive = mat.emissive * surface.emissive;
    mat.ct_emissive = mat.ct_emissive * surface.emissive;
    if has_texture(mat_in, TEX_METALLIC_ROUGHNESS) {
        // Metalness and roughness vary per texel: redo the S3.8 mapping here (the colour
        // texture still modulates the non-specular part, so the factor stands for it).
        let m = surface.metallic;
        let base = mat_in.base_color.rgb;
        let diffuse = base * (1.0 - m) * surface.occlusion;
        mat.diffuse = base * (1.0 - m);
        mat.ambient = diffuse;
        mat.ct_diffuse = base * (1.0 - m);
        mat.ct_ambient = diffuse;
        let alpha = max(surface.roughness * surface.roughness, 1e-2);
        let f0 = mix(vec3<f32>(mat_in.dielectric_f0), base * surface.texture.rgb, m);
        mat.specular = f0;
        mat.shininess = 2.0 / (alpha * alpha) - 2.0;
        // Cook-Torrance: F0 → η per channel (IV.32), Beckmann m ≈ √2·α.
        let s0 = sqrt(min(f0, vec3<f32>(0.99999)));
        mat.f0 = f0;
        mat.ior = (vec3<f32>(1.0) + s0) / (vec3<f32>(1.0) - s0);
        mat.beckmann_m = max(1.41421356 * alpha, 1e-3);
    }
    return mat;
}

// The final colour: the texture modulates the non-specular part for Phong and
// Cook-Torrance (S3.9 "Textures"); the glTF BRDF already used the textured base colour.
fn compose(mat: Material, s: Shaded, surface: Surface) -> vec4<f32> {
    var rgb = s.nonspec + s.spec;
    if LIGHTING_MODEL != MODEL_GLTF {
        rgb = s.nonspec * surface.texture.rgb + s.spec;
    }
    if MATERIAL_UNLIT {
        // KHR_materials_unlit: the (textured, vertex-coloured) base colour, unlit.
        rgb = surface.color.rgb;
    }
    var alpha = 1.0;
    if MATERIAL_ALPHA_MODE == ALPHA_BLEND {
        alpha = surface.color.a;
    }
    return vec4<f32>(rgb, alpha);
}

fn alpha_test(mat: Material, surface: Surface) {
    if MATERIAL_ALPHA_MODE == ALPHA_MASK && surface.color.a < mat.alpha_cutoff {
        discard;
    }
}

// The geometric face normal from screen-space derivatives; faces the viewer (S3.11).
fn face_normal(d: Derivatives) -> vec3<f32> {
    let c = cross(d.dp_dy, d.dp_dx);
    let len = length(c);
    if len < 1e-20 {
        return vec3<f32>(0.0, 0.0, 1.0);
    }
    return c / len;
}

// The attributes a Phong-mode fragment shades with.
struct SurfacePoint {
    p_view: vec3<f32>,
    n_view: vec3<f32>,
    uv0: vec2<f32>,
    uv1: vec2<f32>,
    tangent: vec4<f32>,
    color: vec4<f32>,
}

// Phong shading (the interpolated normal, perturbed by the normal or bump map) of one
// fragment with the draw's material (`draw_material`).
fn shade_surface_point(in: SurfacePoint, deriv: Derivatives, front_facing: bool) -> vec4<f32> {
    let geometric = face_normal(deriv);
    let mat_in = draw_material;
    let surface = sample_surface(mat_in, in.uv0, in.uv1, in.color, deriv);
    let ts = sample_normal_map(mat_in, in.uv0, in.uv1, deriv);
    alpha_test(mat_in, surface);
    var n = in.n_view;
    if length(n) < 1e-6 {
        n = geometric;
    } else {
        n = normalize(n);
    }
    n = perturbed_normal(mat_in, n, in.tangent, ts, deriv, in.uv0, in.uv1);
    if two_sided() && !front_facing {
        n = -n;
    }
    let mat = textured_material(mat_in, surface);
    let s = shade(in.p_view, n, mat, geometric);
    return compose(mat, s, surface);
}
