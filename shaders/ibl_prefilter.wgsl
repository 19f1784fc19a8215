// Prefiltered specular cube map, one dispatch per mip level (split-sum, Karis 2013): with
// n = v = r, the GGX-importance-sampled, n·l-weighted mean of the environment for the
// level's roughness (roughness = level / (levels − 1)). Roughness 0 is the environment
// (entry point `copy`).

#include "ibl_common.wgsl"

struct PrefilterPush {
    roughness: f32,
}

var<immediate> push: PrefilterPush;

// Samples per texel: a pipeline constant (a loop bounded by a push constant would make
// lavapipe 22.3 recompile the shader at every dispatch: docs/lavapipe.md).
override SAMPLE_COUNT: u32 = 64u;

@group(0) @binding(0) var environment: texture_cube<f32>;
@group(0) @binding(1) var environment_sampler: sampler;
@group(0) @binding(2) var prefiltered: texture_storage_2d_array<rgba16float, write>;

// The GGX-importance-sampled, n·l-weighted mean of the environment around n for roughness
// push.roughness (> 0).
fn filtered(n: vec3<f32>) -> vec3<f32> {
    let alpha = push.roughness * push.roughness;
    let frame = ibl_tangent_frame(n);
    let source_size = textureDimensions(environment).x;
    let max_lod = f32(textureNumLevels(environment) - 1u);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var i = 0u; i < SAMPLE_COUNT; i = i + 1u) {
        let h = frame * ibl_importance_sample_ggx(ibl_hammersley(i, SAMPLE_COUNT), alpha);
        let v_dot_h = dot(n, h);
        let l = 2.0 * v_dot_h * h - n;
        let n_dot_l = dot(n, l);
        if n_dot_l > 0.0 {
            // pdf of l = D(h)·(n·h) / (4 v·h), and n·h = v·h here.
            let pdf = ibl_d_ggx(v_dot_h, alpha) / 4.0;
            let lod = min(ibl_source_lod(pdf, SAMPLE_COUNT, source_size), max_lod);
            sum = sum + textureSampleLevel(environment, environment_sampler, l, lod).rgb * n_dot_l;
            weight = weight + n_dot_l;
        }
    }
    return sum / max(weight, 1e-6);
}

// Invocation `id`'s texel of the level: the environment itself (`apply_filter` false:
// roughness 0) or filtered. `apply_filter` is a constant of each entry point.
fn write_texel(id: vec3<u32>, apply_filter: bool) {
    let size = textureDimensions(prefiltered).x;
    if id.x >= size || id.y >= size || id.z >= 6u {
        return;
    }
    let n = ibl_cube_texel_direction(id.z, id.xy, size);
    var color = textureSampleLevel(environment, environment_sampler, n, 0.0).rgb;
    if apply_filter {
        color = filtered(n);
    }
    textureStore(prefiltered, vec2<i32>(id.xy), i32(id.z), vec4<f32>(color, 1.0));
}

// Level 0, roughness 0.
@compute @workgroup_size(8, 8, 1)
fn copy(@builtin(global_invocation_id) id: vec3<u32>) {
    write_texel(id, false);
}

// The levels of roughness > 0.
@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    write_texel(id, true);
}
