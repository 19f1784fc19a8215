// The forward lighting pass: Phong shading (per-fragment lighting with the interpolated
// normal), Gouraud shading (lighting per vertex, colour interpolated) and flat shading (per
// fragment with the true face normal), for all three lighting models (docs/equations.md S3.11),
// with the material's textures (base colour modulates the non-specular part, S3.9), normal
// and bump maps, and alpha mask/blend.

#include "frame.wgsl"
#include "lighting.wgsl"
#include "material_textures.wgsl"
#include "surface.wgsl"

#include "draw_push.wgsl"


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

@vertex
fn vs_main(in: VertexIn) -> FragmentVaryings {
    let v = to_view(in, push.draw);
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

@fragment
fn fs_phong(in: FragmentVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let deriv = derivatives(in.p_view, in.uv0, in.uv1);
    let point = SurfacePoint(in.p_view, in.n_view, in.uv0, in.uv1, in.tangent, in.color);
    return shade_surface_point(point, deriv, front_facing);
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
    let v = to_view(in, push.draw);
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
