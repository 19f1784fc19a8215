// The forward lighting pass: Phong shading (per-fragment lighting with the interpolated
// normal), Gouraud shading (lighting per vertex, colour interpolated) and flat shading (per
// fragment with the true face normal), for all three lighting models (lighting.md S3.11),
// with the material's textures (base colour modulates the non-specular part, S3.9), normal
// and bump maps, and alpha mask/blend.

#include "frame.wgsl"
#include "lighting.wgsl"
#include "material_textures.wgsl"

struct DrawPush {
    draw: u32,
}

var<immediate> push: DrawPush;


struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv0: vec2<f32>,
    @location(3) uv1: vec2<f32>,
    @location(4) tangent: vec4<f32>,
    @location(5) color: vec4<f32>,
}

struct FragmentVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) p_view: vec3<f32>,
    @location(1) n_view: vec3<f32>,
    @location(2) uv0: vec2<f32>,
    @location(3) uv1: vec2<f32>,
    @location(4) tangent: vec4<f32>,
    @location(5) color: vec4<f32>,
}

struct GouraudVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) front_nonspec: vec3<f32>,
    @location(1) front_spec: vec3<f32>,
    @location(2) back_nonspec: vec3<f32>,
    @location(3) back_spec: vec3<f32>,
    @location(4) uv0: vec2<f32>,
    @location(5) uv1: vec2<f32>,
    @location(6) color: vec4<f32>,
}

struct ViewVertex {
    p: vec3<f32>,
    n: vec3<f32>,
    t: vec4<f32>,
    clip: vec4<f32>,
}

fn to_view(in: VertexIn) -> ViewVertex {
    let d = draws[push.draw];
    let world = d.world_from_local * vec4<f32>(in.position, 1.0);
    let view = frame.view_from_world * world;
    let normal_world = (d.normal_from_local * vec4<f32>(in.normal, 0.0)).xyz;
    let tangent_world = (d.world_from_local * vec4<f32>(in.tangent.xyz, 0.0)).xyz;
    var out: ViewVertex;
    out.p = view.xyz;
    out.n = (frame.view_from_world * vec4<f32>(normal_world, 0.0)).xyz;
    out.t = vec4<f32>((frame.view_from_world * vec4<f32>(tangent_world, 0.0)).xyz, in.tangent.w);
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
    mat.ior.w = surface.metallic;
    mat.specular_scale.w = surface.roughness;
    // Occlusion darkens the ambient terms of every model.
    mat.ambient = vec4<f32>(mat.ambient.rgb * surface.occlusion, mat.ambient.w);
    mat.ct_ambient = vec4<f32>(mat.ct_ambient.rgb * surface.occlusion, 0.0);
    mat.emissive = vec4<f32>(mat.emissive.rgb * surface.emissive, mat.emissive.w);
    mat.ct_emissive = vec4<f32>(mat.ct_emissive.rgb * surface.emissive, 0.0);
    if has_texture(mat_in, TEX_METALLIC_ROUGHNESS) {
        // Metalness and roughness vary per texel: redo the S3.8 mapping here (the colour
        // texture still modulates the non-specular part, so the factor stands for it).
        let m = surface.metallic;
        let base = mat_in.base_color.rgb;
        let diffuse = base * (1.0 - m) * surface.occlusion;
        mat.diffuse = vec4<f32>(base * (1.0 - m), mat.diffuse.w);
        mat.ambient = vec4<f32>(diffuse, mat.ambient.w);
        mat.ct_diffuse = vec4<f32>(base * (1.0 - m), 0.0);
        mat.ct_ambient = vec4<f32>(diffuse, 0.0);
        let alpha = max(surface.roughness * surface.roughness, 1e-2);
        let f0 = mix(vec3<f32>(0.04), base * surface.texture.rgb, m);
        mat.specular = vec4<f32>(f0, mat.specular.w);
        mat.emissive = vec4<f32>(mat.emissive.rgb, 2.0 / (alpha * alpha) - 2.0);
        // Cook-Torrance: F0 → η per channel (IV.32), Beckmann m ≈ √2·α.
        let s0 = sqrt(min(f0, vec3<f32>(0.99999)));
        mat.f0 = vec4<f32>(f0, mat.f0.w);
        mat.ior = vec4<f32>((vec3<f32>(1.0) + s0) / (vec3<f32>(1.0) - s0), mat.ior.w);
        mat.diffuse.w = max(1.41421356 * alpha, 1e-3);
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
    var alpha = 1.0;
    if MATERIAL_ALPHA_MODE == ALPHA_BLEND {
        alpha = surface.color.a;
    }
    return vec4<f32>(rgb, alpha);
}

fn alpha_test(mat: Material, surface: Surface) {
    if MATERIAL_ALPHA_MODE == ALPHA_MASK && surface.color.a < mat.texture_params.x {
        discard;
    }
}

@vertex
fn vs_main(in: VertexIn) -> FragmentVaryings {
    let v = to_view(in);
    var out: FragmentVaryings;
    out.clip = v.clip;
    out.p_view = v.p;
    out.n_view = v.n;
    out.uv0 = in.uv0;
    out.uv1 = in.uv1;
    out.tangent = v.t;
    out.color = in.color;
    return out;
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

@fragment
fn fs_phong(in: FragmentVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let deriv = derivatives(in.p_view, in.uv0, in.uv1);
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

@fragment
fn fs_flat(in: FragmentVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    // Derivative normals face the viewer on both sides; one-sided lighting of a back face
    // uses the stored orientation, which points away.
    let deriv = derivatives(in.p_view, in.uv0, in.uv1);
    var n = face_normal(deriv);
    let geometric = n;
    let mat_in = draw_material;
    let surface = sample_surface(mat_in, in.uv0, in.uv1, in.color, deriv);
    alpha_test(mat_in, surface);
    if !two_sided() && !front_facing {
        n = -n;
    }
    let mat = textured_material(mat_in, surface);
    let s = shade(in.p_view, n, mat, geometric);
    return compose(mat, s, surface);
}

@vertex
fn vs_gouraud(in: VertexIn) -> GouraudVaryings {
    let v = to_view(in);
    let mat = draw_material;
    var n = v.n;
    if length(n) < 1e-6 {
        n = vec3<f32>(0.0, 0.0, 1.0);
    } else {
        n = normalize(n);
    }
    var out: GouraudVaryings;
    out.clip = v.clip;
    let front = shade(v.p, n, mat, n);
    out.front_nonspec = front.nonspec;
    out.front_spec = front.spec;
    if two_sided() {
        let back = shade(v.p, -n, mat, -n);
        out.back_nonspec = back.nonspec;
        out.back_spec = back.spec;
    } else {
        out.back_nonspec = front.nonspec;
        out.back_spec = front.spec;
    }
    out.uv0 = in.uv0;
    out.uv1 = in.uv1;
    out.color = in.color;
    return out;
}

@fragment
fn fs_gouraud(in: GouraudVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    let deriv = derivatives(vec3<f32>(0.0), in.uv0, in.uv1);
    let mat = draw_material;
    let surface = sample_surface(mat, in.uv0, in.uv1, in.color, deriv);
    alpha_test(mat, surface);
    var s: Shaded;
    s.nonspec = select(in.back_nonspec, in.front_nonspec, front_facing);
    s.spec = select(in.back_spec, in.front_spec, front_facing);
    return compose(mat, s, surface);
}
