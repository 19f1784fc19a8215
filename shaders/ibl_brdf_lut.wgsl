// The split-sum BRDF lookup table (Karis 2013): for u = n·v and v = roughness at texel
// centres, the scale A and bias B with ∫ f_spec cos θ_l dl = F0·A + B, where f_spec is the
// GGX/Smith (k = α/2) specular BRDF with Schlick's Fresnel. Written as packed half floats
// (R = A, G = B) into a buffer that is then copied into an RG16F image.

#include "ibl_common.wgsl"

struct LutPush {
    width: u32,
    height: u32,
}

// Samples per texel: a pipeline constant (a loop bounded by a push constant would make
// lavapipe 22.3 recompile the shader at every dispatch: docs/lavapipe.md).
override SAMPLE_COUNT: u32 = 64u;

var<immediate> push: LutPush;

@group(0) @binding(0) var<storage, read_write> lut: array<u32>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= push.width || id.y >= push.height {
        return;
    }
    let n_dot_v = (f32(id.x) + 0.5) / f32(push.width);
    let roughness = (f32(id.y) + 0.5) / f32(push.height);
    let alpha = roughness * roughness;
    let v = vec3<f32>(sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v);
    var a = 0.0;
    var b = 0.0;
    for (var i = 0u; i < SAMPLE_COUNT; i = i + 1u) {
        let h = ibl_importance_sample_ggx(ibl_hammersley(i, SAMPLE_COUNT), alpha);
        let v_dot_h = dot(v, h);
        let l = 2.0 * v_dot_h * h - v;
        let n_dot_l = l.z;
        if n_dot_l > 0.0 && v_dot_h > 0.0 {
            let g_vis = ibl_g_smith(n_dot_v, n_dot_l, roughness) * v_dot_h / (h.z * n_dot_v);
            let fc = pow(1.0 - v_dot_h, 5.0);
            a = a + (1.0 - fc) * g_vis;
            b = b + fc * g_vis;
        }
    }
    let n = f32(max(SAMPLE_COUNT, 1u));
    lut[id.y * push.width + id.x] = pack2x16float(vec2<f32>(a / n, b / n));
}
