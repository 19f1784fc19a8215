// Deferred multisampled shading from a visibility buffer (Burns & Hunt 2013): the
// classification (`fs_classify`) and the shading groups' passes (`fs_shade`). The design —
// why, the passes, the depth and stencil codes, the surfaces, how many passes — is written
// up once, in docs/deferred-msaa.md; crates/passes/src/deferred/ records the passes.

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
    // Which of the group's surfaces `fs_shade` lights: 0 the first, up to SURFACE_PASSES - 1.
    surface: u32,
}

var<immediate> push: DeferredPush;

// Whether this pipeline reads the overlay: the classification of pixels blended draws can
// reach; everything else is drawn with a variant that never does (lavapipe loads whatever a
// branch would skip, so reading it only to find nothing costs as much as using it).
override HAS_OVERLAY: bool = true;
// Whether the stencil's low bits hold a bit per shading group the pixel shows (frames whose
// opaque groups are all below SURFACE_SHIFT: deferred/groups.rs `GroupStencil`) rather than its
// highest group.
override GROUP_BITS: bool = false;
// Samples per pixel of the visibility buffer: the deferred path runs at 4× MSAA only (a
// pixel's samples fit the four components of a vector, `sample_transmittance` holds four).
const SAMPLES: u32 = 4u;
// The most passes a shading group takes: one per sample.
const MAX_SURFACE_PASSES: u32 = 4u;
// How many passes each group takes in this pipeline's frames (1 to MAX_SURFACE_PASSES):
// pass k lights each pixel's k-th surface of the group, the last all the surfaces left (one
// shading at the first of them). Each pass costs a full-screen triangle of rejected
// fragments, so a frame takes two unless its triangles are much smaller than its pixels
// (deferred/groups.rs `surface_passes`). A constant, so that the work of the passes a frame does
// not take is dead code.
override SURFACE_PASSES: u32 = 2u;
// Where the stencil value holds a pixel's count of surfaces past the first (at most
// surface_passes - 1).
const SURFACE_SHIFT: u32 = 6u;
// The highest group the stencil's low bits tell apart.
const MAX_STENCIL_GROUP: u32 = 0x3fu;

@group(0) @binding(25) var visibility: texture_multisampled_2d<u32>;
@group(0) @binding(26) var overlay: texture_multisampled_2d<f32>;
// What `fs_classify` wrote of the overlay for `fs_shade`: per pixel, sample s's
// transmittance in channel s (one load, not one per sample of the multisampled overlay).
@group(0) @binding(29) var sample_transmittance: texture_2d<f32>;
// The scene's geometry as textures (GpuScene's DeferredGeometry): lavapipe fetches texels
// with vector gathers but loads storage buffers lane by lane, component by component.
// Vertices, in world space: VERTEX_TEXELS texels each — position and uv0, normal, tangent,
// then uv1 and colour. The loads of attributes a material does not read (no second UV set,
// no vertex colours, no normal map) are dead code the driver drops: a pixel of FlightHelmet
// loads three texels a vertex, not five, and the pass takes about a tenth less time.
// Triangles, scene-wide: their three vertex indices (vertex offset included), their
// shading group and face normal (`triangle_texel`). Texel i lies at (i mod GEOMETRY_ROW,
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

// The triangle's texel: its corners' vertex indices, then its shading group (low 16 bits)
// and its world-space face normal (high 16 bits, octahedral: scene.rs `octahedral_normal`).
fn triangle_texel(id: u32) -> vec4<u32> {
    return textureLoad(triangle_texels, geometry_texel(triangle_of(id)), 0);
}

fn group_of(triangle: vec4<u32>) -> u32 {
    return triangle.w & 0xffffu;
}

// The triangle's world-space face normal, not normalized (its components' magnitudes sum
// to 255): the octahedral projection (scene.rs `octahedral_normal`) undone in integers.
fn face_normal_of(triangle: vec4<u32>) -> vec3<i32> {
    let e = vec2<i32>(i32((triangle.w >> 16u) & 0xffu), i32(triangle.w >> 24u)) * 2 - vec2<i32>(255);
    let z = 255 - abs(e.x) - abs(e.y);
    let folded = select(vec2<i32>(1), vec2<i32>(-1), e < vec2<i32>(0)) * (vec2<i32>(255) - abs(e.yx));
    return vec3<i32>(select(e, folded, z < 0), z);
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - vec2<f32>(1.0), push.depth, 1.0);
}

struct Classified {
    @location(0) color: vec4<f32>,
    // Sample s's transmittance in channel s.
    @location(1) transmittance: vec4<f32>,
    // The lowest group the samples see (1.0: none).
    @builtin(frag_depth) depth: f32,
    // The groups (GROUP_BITS: a bit each) or the highest, saturated at MAX_STENCIL_GROUP,
    // and the pixel's surfaces less one (<< SURFACE_SHIFT): the stencil reference (location
    // 7 by ashlight's convention, crates/shaders/src/stencil_export.rs).
    @location(7) highest_group: u32,
}

@fragment
fn fs_classify(@builtin(position) position: vec4<f32>) -> Classified {
    let px = vec2<i32>(position.xy);
    let samples = pixel_samples(px);
    let seen = seen_mask(samples);
    var out: Classified;
    out.color = vec4<f32>(0.0);
    for (var s = 0u; s < SAMPLES; s++) {
        let over = overlay_at(px, s);
        out.transmittance[s] = over.a;
        // What needs no lighting: the blended colour, and the background seen through it.
        out.color += vec4<f32>(over.rgb, 1.0 - over.a);
        if !seen[s] {
            out.color += over.a * push.background;
        }
    }
    let lowest = lowest_group(samples);
    let high = select(vec4<u32>(0u), groups_of(samples), seen);
    let highest = max(max(high.x, high.y), max(high.z, high.w));
    let bits = select(vec4<u32>(0u), vec4<u32>(1u) << min(groups_of(samples), vec4<u32>(31u)), seen);
    let present = (bits.x | bits.y | bits.z | bits.w) & MAX_STENCIL_GROUP;
    // The lowest group's passes after the first that have samples to light.
    let further = group_surfaces(samples, lowest, 0u).further;
    out.color *= 1.0 / f32(SAMPLES);
    out.depth = select(1.0, group_depth(lowest), lowest != 0xffffffffu);
    out.highest_group = select(min(highest, MAX_STENCIL_GROUP), present, GROUP_BITS) | (further << SURFACE_SHIFT);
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

// The squared cosine of the largest angle between the faces of one surface, in 256ths:
// about 18° — a sharper fold of a mesh, even of triangles that share their corners, is two
// surfaces. Compared in integers (`one_surface`), so that the classification and the
// shading, separate pipelines, decide exactly alike.
const CREASE_COS2_256: u32 = 231u;

// What one sample of a pixel sees.
struct Sample {
    // `visibility_at`.
    id: u32,
    // `triangle_texel` (triangle 0's for a sample that sees nothing).
    triangle: vec4<u32>,
    // `face_normal_of` the triangle.
    normal: vec3<i32>,
}

// `b` if `take_b`, else `a`.
fn pick(a: Sample, b: Sample, take_b: bool) -> Sample {
    return Sample(select(a.id, b.id, take_b), select(a.triangle, b.triangle, take_b), select(a.normal, b.normal, take_b));
}

// Whether two samples' triangles lie on one surface: they share a corner (neighbours in
// one connected region: a hard edge or a seam has vertices of its own) and do not fold
// sharply. Corners are scene-wide vertex indices and every draw has vertices of its own,
// so such triangles are of one draw.
fn one_surface(a: Sample, b: Sample) -> bool {
    let share = any(a.triangle.xyz == b.triangle.xxx) || any(a.triangle.xyz == b.triangle.yyy) || any(a.triangle.xyz == b.triangle.zzz);
    // cos² ≥ CREASE_COS2_256 / 256 on the normals' integer components (dot products below
    // 2^16, shifted so that the products stay below 2^32).
    let d = dot(a.normal, b.normal);
    let ab = u32(max(d, 0)) >> 5u;
    let aa = u32(dot(a.normal, a.normal)) >> 5u;
    let bb = u32(dot(b.normal, b.normal)) >> 5u;
    return share && d > 0 && ab * ab * 256u >= CREASE_COS2_256 * aa * bb;
}

// What a pixel's samples see (sample s in field s<s>, and in component s of a vector).
struct PixelSamples {
    s0: Sample,
    s1: Sample,
    s2: Sample,
    s3: Sample,
}

fn sample_at(px: vec2<i32>, s: u32) -> Sample {
    let id = visibility_at(px, s);
    let triangle = triangle_texel(id);
    return Sample(id, triangle, face_normal_of(triangle));
}

fn pixel_samples(px: vec2<i32>) -> PixelSamples {
    return PixelSamples(sample_at(px, 0u), sample_at(px, 1u), sample_at(px, 2u), sample_at(px, 3u));
}

// Sample masks, one bit per sample (as `vec4<bool>` selects them).
const SAMPLE_BITS: vec4<u32> = vec4<u32>(1u, 2u, 4u, 8u);

fn mask_of(b: vec4<bool>) -> u32 {
    let m = select(vec4<u32>(0u), SAMPLE_BITS, b);
    return m.x | m.y | m.z | m.w;
}

fn in_mask(mask: u32) -> vec4<bool> {
    return (vec4<u32>(mask) & SAMPLE_BITS) != vec4<u32>(0u);
}

fn seen_mask(p: PixelSamples) -> vec4<bool> {
    return vec4<bool>(sees_something(p.s0.id), sees_something(p.s1.id), sees_something(p.s2.id), sees_something(p.s3.id));
}

fn groups_of(p: PixelSamples) -> vec4<u32> {
    return vec4<u32>(group_of(p.s0.triangle), group_of(p.s1.triangle), group_of(p.s2.triangle), group_of(p.s3.triangle));
}

// The samples (a mask) that see a triangle of shading group g.
fn samples_of_group(p: PixelSamples, g: u32) -> u32 {
    return mask_of(seen_mask(p) & (groups_of(p) == vec4<u32>(g)));
}

// The first of the samples `mask` (sample 3 if none).
fn first_sample(p: PixelSamples, mask: u32) -> Sample {
    let b = in_mask(mask);
    return pick(pick(pick(p.s3, p.s2, b.z), p.s1, b.y), p.s0, b.x);
}

// Which of the samples `mask` lie off their first sample's surface (`one_surface`).
fn off_first_surface(p: PixelSamples, mask: u32) -> u32 {
    let f = first_sample(p, mask);
    let on = vec4<bool>(one_surface(p.s0, f), one_surface(p.s1, f), one_surface(p.s2, f), one_surface(p.s3, f));
    return mask & ~mask_of(on);
}

// The lowest shading group the samples see (0xffffffff for none).
fn lowest_group(p: PixelSamples) -> u32 {
    let low = select(vec4<u32>(0xffffffffu), groups_of(p), seen_mask(p));
    return min(min(low.x, low.y), min(low.z, low.w));
}

// A pixel's samples of one shading group, by surface, as the group's passes take them.
struct GroupSurfaces {
    // The samples pass k lights (`group_surfaces`).
    in_pass: u32,
    // How many passes after the first have samples to light.
    further: u32,
}

// The walk over the samples of shading group g that both the classification (its count)
// and the shading (pass k's samples) take: pass k lights surface k — the first sample left
// after k surfaces and those on its surface — or, the last of SURFACE_PASSES, all that are
// left. Another group than the pixel's lowest (where materials meet) is one surface, lit by
// the first pass.
fn group_surfaces(p: PixelSamples, g: u32, k: u32) -> GroupSurfaces {
    let whole = g != lowest_group(p);
    var left = samples_of_group(p, g);
    var out = GroupSurfaces(0u, 0u);
    for (var i = 0u; i < MAX_SURFACE_PASSES; i++) {
        let after = select(off_first_surface(p, left), 0u, whole || i + 1u >= SURFACE_PASSES);
        out.in_pass = select(out.in_pass, left & ~after, i == k);
        out.further += u32(after != 0u);
        left = after;
    }
    return out;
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
    let front = (id & VISIBILITY_FRONT_FACING) != 0u;
    return Visible(point, deriv, front);
}

@fragment
fn fs_shade(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let px = vec2<i32>(position.xy);
    let samples = pixel_samples(px);
    // This pass's samples (passes after the first reach only the pixels with more
    // surfaces). Straight-line code: on lavapipe a loop over the surfaces, the earlier
    // design, made the pass half as slow again, even where it ran once.
    let covered = group_surfaces(samples, push.group, push.surface).in_pass;
    let weight = dot(select(vec4<f32>(0.0), textureLoad(sample_transmittance, px, 0), in_mask(covered)), vec4<f32>(1.0));
    let first = first_sample(samples, covered);
    let visible = reconstruct(first.id, first.triangle, position.xy);
    let colour = shade_surface_point(visible.point, visible.deriv, visible.front);
    return select(vec4<f32>(0.0), colour * weight, covered != 0u) * (1.0 / f32(SAMPLES));
}
