// Skinning and morphing (docs/animation.md §6–§7): one invocation per vertex of the scene's
// deformable draws writes its position, normal and tangent into the scene's vertex buffer,
// which every drawing pass then reads. Morph targets first, `p = p₀ + Σ wᵢ·Δpᵢ` (normals and
// tangents alike), then linear blend skinning, `M = Σ w_k J_{j_k}` over both sets of four
// influences: positions by `M`, normals by the inverse-transpose of its 3×3 (the cofactor
// matrix over the determinant), tangents by `M`, their handedness flipped where `M` mirrors.
//
// Everything a branch or loop depends on is read from storage buffers, never from push
// constants or uniforms (docs/lavapipe.md: lavapipe recompiles shaders that branch on those).

// One vertex of the vertex buffer (MeshVertex: position 3, normal 3, uv0 2, uv1 2, tangent 4,
// colour 4 floats). Each buffer access is bounds-checked with a branch (crates/shaders), so a
// vertex is read and written whole, once.
struct Vertex {
    f: array<f32, 18>,
}

const NORMAL: u32 = 3u;
const TANGENT: u32 = 10u;

struct Influence {
    joints0: vec4<u32>,
    joints1: vec4<u32>,
    weights0: vec4<f32>,
    weights1: vec4<f32>,
    // x: the object (index into `objects.list`), y: the vertex within it.
    object: vec4<u32>,
}

struct DeformObject {
    // Where its vertices start in the scene's vertex buffer.
    out_base: u32,
    count: u32,
    // Its first joint matrix in `pose` and how many it has (0: not skinned).
    joint_base: u32,
    joint_count: u32,
    // Its first target's first delta in `deltas`, and its target count.
    target_base: u32,
    target_count: u32,
    // Its first morph weight, in floats from the start of `pose` (packed 16 a matrix).
    weight_base: u32,
    pad: u32,
}

struct Objects {
    // Deformable vertices in all (the invocations that write).
    vertex_count: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
    list: array<DeformObject>,
}

struct Delta {
    position: vec4<f32>,
    normal: vec4<f32>,
    tangent: vec4<f32>,
}

// The deformable vertices at rest (unmorphed), in the order of `influences`.
@group(0) @binding(0) var<storage, read> rest: array<Vertex>;
@group(0) @binding(1) var<storage, read> influences: array<Influence>;
@group(0) @binding(2) var<storage, read> objects: Objects;
// Per object, per target, per vertex: target_base + target · count + vertex.
@group(0) @binding(3) var<storage, read> deltas: array<Delta>;
// This frame's joint matrices, then its morph weights packed 16 a matrix.
@group(0) @binding(4) var<storage, read> pose: array<mat4x4<f32>>;
@group(0) @binding(5) var<storage, read_write> vertices: array<Vertex>;

fn joint_matrix(object: DeformObject, j: u32) -> mat4x4<f32> {
    return pose[object.joint_base + min(j, object.joint_count - 1u)];
}

fn morph_weight(object: DeformObject, k: u32) -> f32 {
    let i = object.weight_base + k;
    return pose[i / 16u][(i % 16u) / 4u][i % 4u];
}

fn unit_or_zero(v: vec3<f32>) -> vec3<f32> {
    let l = length(v);
    return select(vec3<f32>(0.0), v / l, l > 0.0);
}

// Σ w_k J_{j_k}, or the identity for a vertex without weight.
fn blend(object: DeformObject, inf: Influence) -> mat4x4<f32> {
    var m = mat4x4<f32>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    var total = 0.0;
    // Influences without weight are skipped: most vertices have fewer than eight.
    for (var k = 0u; k < 4u; k = k + 1u) {
        if inf.weights0[k] != 0.0 {
            m = m + joint_matrix(object, inf.joints0[k]) * inf.weights0[k];
        }
        if inf.weights1[k] != 0.0 {
            m = m + joint_matrix(object, inf.joints1[k]) * inf.weights1[k];
        }
        total = total + inf.weights0[k] + inf.weights1[k];
    }
    if total <= 0.0 {
        return mat4x4<f32>(
            vec4<f32>(1.0, 0.0, 0.0, 0.0),
            vec4<f32>(0.0, 1.0, 0.0, 0.0),
            vec4<f32>(0.0, 0.0, 1.0, 0.0),
            vec4<f32>(0.0, 0.0, 0.0, 1.0),
        );
    }
    return m;
}

// Invocations per row of the dispatch: past 65535 work groups (4,194,240 vertices) the
// dispatch has more rows (the limit every device supports is per dimension).
const ROW: u32 = 4194240u;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let v = id.y * ROW + id.x;
    if v >= objects.vertex_count {
        return;
    }
    let inf = influences[v];
    let object = objects.list[inf.object.x];
    var out = rest[v];
    var p = vec3<f32>(out.f[0], out.f[1], out.f[2]);
    var n = vec3<f32>(out.f[NORMAL], out.f[NORMAL + 1u], out.f[NORMAL + 2u]);
    var t = vec3<f32>(out.f[TANGENT], out.f[TANGENT + 1u], out.f[TANGENT + 2u]);
    for (var k = 0u; k < object.target_count; k = k + 1u) {
        let w = morph_weight(object, k);
        let d = deltas[object.target_base + k * object.count + inf.object.y];
        p = p + w * d.position.xyz;
        n = n + w * d.normal.xyz;
        t = t + w * d.tangent.xyz;
    }
    if object.joint_count > 0u {
        let m = blend(object, inf);
        p = (m * vec4<f32>(p, 1.0)).xyz;
        let a = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
        let cofactors = mat3x3<f32>(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
        let det = dot(a[0], cofactors[0]);
        n = cofactors * n * select(1.0, -1.0, det < 0.0);
        t = a * t;
        out.f[TANGENT + 3u] = out.f[TANGENT + 3u] * select(1.0, -1.0, det < 0.0);
    }
    n = unit_or_zero(n);
    t = unit_or_zero(t);
    out.f[0] = p.x;
    out.f[1] = p.y;
    out.f[2] = p.z;
    out.f[NORMAL] = n.x;
    out.f[NORMAL + 1u] = n.y;
    out.f[NORMAL + 2u] = n.z;
    out.f[TANGENT] = t.x;
    out.f[TANGENT + 1u] = t.y;
    out.f[TANGENT + 2u] = t.z;
    vertices[object.out_base + inf.object.y] = out;
}
