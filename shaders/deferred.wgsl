// Deferred multisampled shading from a visibility buffer (Burns & Hunt 2013).
//
// Why: lavapipe runs a fragment shader once per *sample* under multisampling and skips no
// occluded fragment, so forward shading at 4× MSAA costs four to five times the lighting of
// every fragment drawn. Here the multisampled pass (visibility.wgsl) only records which
// triangle each sample sees; lighting then runs once per pixel and surface, in a pass
// without multisampling where the depth test does skip work:
//
// 1. `fs_classify` (full-screen, a pass of its own) writes, per pixel, the range of shading
//    groups its samples see — the lowest as a depth code (`group_depth`), the highest as the
//    stencil value (saturated at 255) — the part of the pixel's colour that needs no
//    lighting (blended draws and the background), and its samples' transmittance.
// 2. Per shading group g, one full-screen triangle at g's depth code, with depth test
//    GREATER_OR_EQUAL (lowest ≤ g) and stencil test reference min(g, 255) LESS_OR_EQUAL
//    (g ≤ highest), runs `fs_shade` only where g can be visible: the fixed-function tests
//    reject everything else before shading, which is the only work lavapipe can skip (it
//    runs both sides of every branch). A pixel is reached by the passes of the groups from
//    its lowest to its highest: exactly its own when their numbers are adjacent; a group in
//    between that it lacks costs one shading that is discarded. `fs_shade` rebuilds the
//    attributes of each surface among the pixel's samples at the pixel centre — where a
//    multisampled forward pass evaluates them — with their screen-space derivatives, runs
//    the forward pass's own shading (surface.wgsl) and adds the result, weighted by the
//    samples it covers, to the pixel (additive blending).
//
// A surface is a triangle and the samples of neighbouring triangles of its draw (sharing a
// corner, continuing its depth plane): one shading serves a smooth mesh's samples, while a
// hard edge or a fold of the same mesh gets its own. Blended draws were drawn over the
// multisampled depth by the forward pipelines into `overlay`: rgb the blended colour over
// black, a the transmittance left for what lies below. So a sample's final colour is
// overlay.rgb + overlay.a · opaque colour.

#include "frame.wgsl"
#include "lighting.wgsl"
#include "material_textures.wgsl"
#include "surface.wgsl"

struct DeferredPush {
    // The shading group `fs_shade` lights.
    group: u32,
    // The depth of the full-screen triangle.
    depth: f32,
    // Where the overlay's region starts in the framebuffer (the overlay holds only the
    // pixels blended draws can reach).
    overlay_origin: vec2<i32>,
    // The colour of samples that see nothing (the lighting pass's clear colour).
    background: vec4<f32>,
    // The viewport: x, y, width, height in framebuffer pixels.
    viewport: vec4<f32>,
}

var<immediate> push: DeferredPush;

// Samples per pixel of the visibility buffer (4: the deferred path runs at 4× MSAA only,
// and `sample_transmittance` holds four).
override VISIBILITY_SAMPLES: u32 = 4u;
// Whether this pipeline reads the overlay: the classification of pixels blended draws can
// reach; everything else is drawn with a variant that never does (lavapipe loads whatever a
// branch would skip, so reading it only to find nothing costs as much as using it).
override HAS_OVERLAY: bool = true;
const MAX_SAMPLES: u32 = 8u;

// Where in the pixel the samples of 4× MSAA lie (Vulkan's standard sample locations).
const SAMPLE_POSITIONS_4: array<vec2<f32>, 4> = array<vec2<f32>, 4>(
    vec2<f32>(0.375, 0.125),
    vec2<f32>(0.875, 0.375),
    vec2<f32>(0.125, 0.625),
    vec2<f32>(0.625, 0.875),
);

// Sample s's offset from the pixel centre (the centre itself for other sample counts: the
// depth comparison then has only its one-pixel tolerance).
fn sample_offset(s: u32) -> vec2<f32> {
    if VISIBILITY_SAMPLES == 4u {
        return SAMPLE_POSITIONS_4[min(s, 3u)] - vec2<f32>(0.5);
    }
    return vec2<f32>(0.0);
}

@group(0) @binding(25) var visibility: texture_multisampled_2d<u32>;
@group(0) @binding(26) var overlay: texture_multisampled_2d<f32>;
// What `fs_classify` wrote of the overlay for `fs_shade`: per pixel, sample s's
// transmittance in channel s (one load, not one per sample of the multisampled overlay).
@group(0) @binding(29) var sample_transmittance: texture_2d<f32>;
// The visibility pass's depth.
@group(0) @binding(30) var visibility_depth: texture_depth_multisampled_2d;
// The scene's geometry as textures (GpuScene's DeferredGeometry): lavapipe fetches texels
// with vector gathers but loads storage buffers lane by lane, component by component.
// Vertices, in world space: VERTEX_TEXELS texels each — position and uv0, normal, tangent,
// then uv1 and colour. The loads of attributes a material does not read (no second UV set,
// no vertex colours, no normal map) are dead code the driver drops: a pixel of FlightHelmet
// loads three texels a vertex, not five, and the pass takes about a tenth less time.
// Triangles, scene-wide: their three vertex indices (vertex offset included) and their
// shading group. Texel i lies at (i mod GEOMETRY_ROW,
// i / GEOMETRY_ROW).
@group(0) @binding(27) var vertex_texels: texture_2d<f32>;
@group(0) @binding(28) var triangle_texels: texture_2d<u32>;

const GEOMETRY_ROW: u32 = 4096u;
const VERTEX_TEXELS: u32 = 5u;

fn geometry_texel(i: u32) -> vec2<i32> {
    return vec2<i32>(i32(i % GEOMETRY_ROW), i32(i / GEOMETRY_ROW));
}

// The depth code of shading group g: exact in f32, and below the cleared 1.0 (nothing seen),
// for every g below 2^16.
fn group_depth(g: u32) -> f32 {
    return f32(g + 1u) * (1.0 / 131072.0);
}

// What the blended draws left at sample s of pixel px: colour over black, transmittance
// (nothing and all of it outside the overlay's region).
fn overlay_at(px: vec2<i32>, s: u32) -> vec4<f32> {
    let nothing = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    if HAS_OVERLAY {
        let size = vec2<i32>(textureDimensions(overlay));
        let q = px - push.overlay_origin;
        let inside = all(q >= vec2<i32>(0)) && all(q < size);
        let texel = textureLoad(overlay, clamp(q, vec2<i32>(0), size - vec2<i32>(1)), i32(s));
        return select(nothing, texel, inside);
    }
    return nothing;
}

// What sample s of pixel px sees: 0 for nothing, else the scene-wide triangle index + 1
// with VISIBILITY_FRONT_FACING (visibility.wgsl).
fn visibility_at(px: vec2<i32>, s: u32) -> u32 {
    return textureLoad(visibility, px, i32(s)).x;
}

fn sees_something(id: u32) -> bool {
    return (id & ~VISIBILITY_FRONT_FACING) != 0u;
}

// The triangle a sample sees (0 for none: callers check `sees_something`).
fn triangle_of(id: u32) -> u32 {
    return max(id & ~VISIBILITY_FRONT_FACING, 1u) - 1u;
}

// The triangle's texel: its corners' vertex indices, then its shading group.
fn triangle_texel(id: u32) -> vec4<u32> {
    return textureLoad(triangle_texels, geometry_texel(triangle_of(id)), 0);
}

fn group_of(triangle: vec4<u32>) -> u32 {
    return triangle.w;
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - vec2<f32>(1.0), push.depth, 1.0);
}

struct Classified {
    @location(0) color: vec4<f32>,
    // Sample s's transmittance in channel s (VISIBILITY_SAMPLES ≤ 4).
    @location(1) transmittance: vec4<f32>,
    // The lowest group the samples see (1.0: none).
    @builtin(frag_depth) depth: f32,
    // The highest, saturated at 255: the stencil reference (location 7 by ashlight's
    // convention, crates/shaders/src/stencil_export.rs).
    @location(7) highest_group: u32,
}

@fragment
fn fs_classify(@builtin(position) position: vec4<f32>) -> Classified {
    let px = vec2<i32>(position.xy);
    var out: Classified;
    out.color = vec4<f32>(0.0);
    var lowest = 0xffffffffu;
    var highest = 0u;
    out.transmittance = vec4<f32>(1.0);
    for (var s = 0u; s < VISIBILITY_SAMPLES; s++) {
        let id = visibility_at(px, s);
        let over = overlay_at(px, s);
        out.transmittance[min(s, 3u)] = over.a;
        // What needs no lighting: the blended colour, and the background seen through it.
        out.color += vec4<f32>(over.rgb, 1.0 - over.a);
        if sees_something(id) {
            let g = group_of(triangle_texel(id));
            lowest = min(lowest, g);
            highest = max(highest, g);
        } else {
            out.color += over.a * push.background;
        }
    }
    out.color *= 1.0 / f32(VISIBILITY_SAMPLES);
    out.depth = select(1.0, group_depth(lowest), lowest != 0xffffffffu);
    out.highest_group = min(highest, 255u);
    return out;
}

fn load_vertex(index: u32) -> VertexIn {
    let b = VERTEX_TEXELS * index;
    let t0 = textureLoad(vertex_texels, geometry_texel(b), 0);
    let t1 = textureLoad(vertex_texels, geometry_texel(b + 1u), 0);
    let t2 = textureLoad(vertex_texels, geometry_texel(b + 2u), 0);
    let t3 = textureLoad(vertex_texels, geometry_texel(b + 3u), 0);
    let t4 = textureLoad(vertex_texels, geometry_texel(b + 4u), 0);
    var v: VertexIn;
    v.position = t0.xyz;
    v.uv0 = vec2<f32>(t0.w, t1.x);
    v.normal = t1.yzw;
    v.tangent = t2;
    v.uv1 = t3.xy;
    v.color = vec4<f32>(t3.zw, t4.xy);
    return v;
}

// Whether two triangles share a corner (neighbours in one connected, smoothly shaded
// region: a hard edge or a separate fold has vertices of its own). Corners are scene-wide
// vertex indices and every draw has vertices of its own, so such triangles are of one draw.
fn share_a_corner(a: vec3<u32>, b: vec3<u32>) -> bool {
    return any(a == b.xxx) || any(a == b.yyy) || any(a == b.zzz);
}

// Perspective-correct barycentric weights of the point of the triangle (clip-space corners
// c0, c1, c2) that projects to `ndc`: the weights b with Σ b = 1 whose interpolated clip
// position c satisfies c.xy = ndc · c.w. Valid for corners behind the eye too.
fn barycentrics(c0: vec4<f32>, c1: vec4<f32>, c2: vec4<f32>, ndc: vec2<f32>) -> vec3<f32> {
    let ex = vec3<f32>(c0.x - ndc.x * c0.w, c1.x - ndc.x * c1.w, c2.x - ndc.x * c2.w);
    let ey = vec3<f32>(c0.y - ndc.y * c0.w, c1.y - ndc.y * c1.w, c2.y - ndc.y * c2.w);
    let b = cross(ex, ey);
    let sum = b.x + b.y + b.z;
    return b / select(sum, 1.0, sum == 0.0);
}

fn mix3(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, w: vec3<f32>) -> vec3<f32> {
    return a * w.x + b * w.y + c * w.z;
}

fn mix2(a: vec2<f32>, b: vec2<f32>, c: vec2<f32>, w: vec3<f32>) -> vec2<f32> {
    return a * w.x + b * w.y + c * w.z;
}

fn mix4(a: vec4<f32>, b: vec4<f32>, c: vec4<f32>, w: vec3<f32>) -> vec4<f32> {
    return a * w.x + b * w.y + c * w.z;
}

// A triangle the visibility buffer names, rebuilt at a pixel centre.
struct Visible {
    // The attributes there, as the forward pass interpolates them at the pixel centre.
    point: SurfacePoint,
    deriv: Derivatives,
    front: bool,
    // The triangle's depth at the centre and its change per pixel in x and y.
    depth: vec3<f32>,
    // Its corners' vertex indices.
    corners: vec3<u32>,
}

fn depth_of(c0: vec4<f32>, c1: vec4<f32>, c2: vec4<f32>, b: vec3<f32>) -> f32 {
    let c = c0 * b.x + c1 * b.y + c2 * b.z;
    return c.z / c.w;
}

// Rebuilds the triangle visibility `id` names (its texel `triangle`) at the pixel centre
// `xy` (framebuffer coordinates).
fn reconstruct(id: u32, triangle: vec4<u32>, xy: vec2<f32>) -> Visible {
    let corners = triangle.xyz;
    // The three corners spelled out rather than in indexed local arrays: lavapipe creates
    // the pipeline about 15% faster (median of 6, 95 against 110 ms).
    let v0 = load_vertex(corners.x);
    let v1 = load_vertex(corners.y);
    let v2 = load_vertex(corners.z);
    let w0 = world_to_view(vec4<f32>(v0.position, 1.0), v0.normal, v0.tangent);
    let w1 = world_to_view(vec4<f32>(v1.position, 1.0), v1.normal, v1.tangent);
    let w2 = world_to_view(vec4<f32>(v2.position, 1.0), v2.normal, v2.tangent);
    // The centre and its right and lower neighbours, for derivatives as the rasterizer
    // takes them (differences of neighbouring pixels).
    let to_ndc = vec2<f32>(2.0) / push.viewport.zw;
    let ndc = (xy - push.viewport.xy) * to_ndc - vec2<f32>(1.0);
    let b = barycentrics(w0.clip, w1.clip, w2.clip, ndc);
    let bx = barycentrics(w0.clip, w1.clip, w2.clip, ndc + vec2<f32>(to_ndc.x, 0.0));
    let by = barycentrics(w0.clip, w1.clip, w2.clip, ndc + vec2<f32>(0.0, to_ndc.y));
    var point: SurfacePoint;
    point.p_view = mix3(w0.p, w1.p, w2.p, b);
    point.n_view = mix3(w0.n, w1.n, w2.n, b);
    point.uv0 = mix2(v0.uv0, v1.uv0, v2.uv0, b);
    point.uv1 = mix2(v0.uv1, v1.uv1, v2.uv1, b);
    point.tangent = mix4(w0.t, w1.t, w2.t, b);
    point.color = mix4(v0.color, v1.color, v2.color, b);
    var deriv: Derivatives;
    deriv.dp_dx = mix3(w0.p, w1.p, w2.p, bx) - point.p_view;
    deriv.dp_dy = mix3(w0.p, w1.p, w2.p, by) - point.p_view;
    deriv.duv0_dx = mix2(v0.uv0, v1.uv0, v2.uv0, bx) - point.uv0;
    deriv.duv0_dy = mix2(v0.uv0, v1.uv0, v2.uv0, by) - point.uv0;
    deriv.duv1_dx = mix2(v0.uv1, v1.uv1, v2.uv1, bx) - point.uv1;
    deriv.duv1_dy = mix2(v0.uv1, v1.uv1, v2.uv1, by) - point.uv1;
    let z = depth_of(w0.clip, w1.clip, w2.clip, b);
    let zx = depth_of(w0.clip, w1.clip, w2.clip, bx);
    let zy = depth_of(w0.clip, w1.clip, w2.clip, by);
    let front = (id & VISIBILITY_FRONT_FACING) != 0u;
    return Visible(point, deriv, front, vec3<f32>(z, zx - z, zy - z), corners);
}

@fragment
fn fs_shade(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let px = vec2<i32>(position.xy);
    var ids: array<u32, MAX_SAMPLES>;
    var depths: array<f32, MAX_SAMPLES>;
    var triangles: array<vec4<u32>, MAX_SAMPLES>;
    let transmittance = textureLoad(sample_transmittance, px, 0);
    // Samples of this group not shaded yet.
    var todo = 0u;
    for (var s = 0u; s < VISIBILITY_SAMPLES; s++) {
        ids[s] = visibility_at(px, s);
        depths[s] = textureLoad(visibility_depth, px, i32(s));
        triangles[s] = triangle_texel(ids[s]);
        if sees_something(ids[s]) && group_of(triangles[s]) == push.group {
            todo |= 1u << s;
        }
    }
    var sum = vec4<f32>(0.0);
    // One shading per surface: the triangle of the first sample left, for every sample on
    // it or on a triangle that shares a corner with it and whose depth continues its plane
    // (neighbours on one smooth surface of the draw); a hard edge or a fold of the same mesh
    // in front of or behind it gets its own trip. A do-while, so that a lane with nothing
    // left costs no extra trip (lavapipe runs a loop body until every lane has left it); a
    // pixel without this group's samples (one between its lowest and highest) still runs
    // one, whose colour is dropped — a branch around the loop would not skip it either.
    loop {
        let first = firstTrailingBit(max(todo, 1u));
        let id = ids[first];
        let visible = reconstruct(id, triangles[first], position.xy);
        let slope = visible.depth.yz;
        let tolerance = abs(slope.x) + abs(slope.y) + 1e-6;
        var weight = 0.0;
        var covered = 0u;
        for (var s = 0u; s < VISIBILITY_SAMPLES; s++) {
            let plane = visible.depth.x + dot(slope, sample_offset(s));
            let continues = abs(plane - depths[s]) <= tolerance;
            let neighbour = share_a_corner(triangles[s].xyz, visible.corners) && continues;
            let same_surface = triangle_of(ids[s]) == triangle_of(id) || neighbour;
            if (todo & (1u << s)) != 0u && same_surface {
                covered |= 1u << s;
                weight += transmittance[min(s, 3u)];
            }
        }
        todo &= ~covered;
        let colour = shade_surface_point(visible.point, visible.deriv, visible.front);
        sum += select(vec4<f32>(0.0), colour * weight, covered != 0u);
        continuing {
            break if todo == 0u;
        }
    }
    return sum * (1.0 / f32(VISIBILITY_SAMPLES));
}
