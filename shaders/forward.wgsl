// The forward lighting pass: Phong shading (per-fragment lighting with the interpolated
// normal), Gouraud shading (lighting per vertex, colour interpolated) and flat shading (per
// fragment with the true face normal), for all three lighting models (lighting.md S3.11).

#include "frame.wgsl"
#include "lighting.wgsl"
#include "shadows.wgsl"

struct DrawPush {
    draw: u32,
}

var<immediate> push: DrawPush;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

struct FragmentVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) p_view: vec3<f32>,
    @location(1) n_view: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

struct GouraudVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) front: vec3<f32>,
    @location(1) back: vec3<f32>,
}

struct ViewVertex {
    p: vec3<f32>,
    n: vec3<f32>,
    clip: vec4<f32>,
}

fn to_view(in: VertexIn) -> ViewVertex {
    let d = draws[push.draw];
    let world = d.world_from_local * vec4<f32>(in.position, 1.0);
    let view = frame.view_from_world * world;
    let normal_world = (d.normal_from_local * vec4<f32>(in.normal, 0.0)).xyz;
    var out: ViewVertex;
    out.p = view.xyz;
    out.n = (frame.view_from_world * vec4<f32>(normal_world, 0.0)).xyz;
    out.clip = frame.clip_from_view * view;
    return out;
}

fn two_sided() -> bool {
    return (frame.settings.y & FLAG_TWO_SIDED) != 0u;
}

fn visibilities(p: vec3<f32>, n_geom: vec3<f32>) -> array<f32, 16> {
    var vis: array<f32, 16>;
    let count = min(frame.settings.z, MAX_LIGHTS);
    for (var i = 0u; i < MAX_LIGHTS; i = i + 1u) {
        vis[i] = 1.0;
        if i < count {
            vis[i] = shadow_visibility(frame.lights[i], p, n_geom);
        }
    }
    return vis;
}

fn total(s: Shaded) -> vec3<f32> {
    return s.nonspec + s.spec;
}

@vertex
fn vs_main(in: VertexIn) -> FragmentVaryings {
    let v = to_view(in);
    var out: FragmentVaryings;
    out.clip = v.clip;
    out.p_view = v.p;
    out.n_view = v.n;
    out.uv = in.uv;
    return out;
}

// The geometric face normal from screen-space derivatives; faces the viewer (S3.11).
fn face_normal(p: vec3<f32>) -> vec3<f32> {
    let c = cross(dpdy(p), dpdx(p));
    let len = length(c);
    if len < 1e-20 {
        return vec3<f32>(0.0, 0.0, 1.0);
    }
    return c / len;
}

@fragment
fn fs_phong(in: FragmentVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    let geometric = face_normal(in.p_view);
    var n = in.n_view;
    if length(n) < 1e-6 {
        n = geometric;
    } else {
        n = normalize(n);
    }
    if two_sided() && !front_facing {
        n = -n;
    }
    let mat = materials[draws[push.draw].material.x];
    let s = shade(in.p_view, n, mat, visibilities(in.p_view, geometric));
    return vec4<f32>(total(s), 1.0);
}

@fragment
fn fs_flat(in: FragmentVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    // Derivative normals face the viewer on both sides; one-sided lighting of a back face
    // uses the stored orientation, which points away.
    var n = face_normal(in.p_view);
    let geometric = n;
    if !two_sided() && !front_facing {
        n = -n;
    }
    let mat = materials[draws[push.draw].material.x];
    let s = shade(in.p_view, n, mat, visibilities(in.p_view, geometric));
    return vec4<f32>(total(s), 1.0);
}

@vertex
fn vs_gouraud(in: VertexIn) -> GouraudVaryings {
    let v = to_view(in);
    let mat = materials[draws[push.draw].material.x];
    var n = v.n;
    if length(n) < 1e-6 {
        n = vec3<f32>(0.0, 0.0, 1.0);
    } else {
        n = normalize(n);
    }
    var out: GouraudVaryings;
    out.clip = v.clip;
    out.front = total(shade(v.p, n, mat, visibilities(v.p, n)));
    if two_sided() {
        out.back = total(shade(v.p, -n, mat, visibilities(v.p, -n)));
    } else {
        out.back = out.front;
    }
    return out;
}

@fragment
fn fs_gouraud(in: GouraudVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(select(in.back, in.front, front_facing), 1.0);
}
