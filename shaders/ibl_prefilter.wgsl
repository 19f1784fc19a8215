// Prefiltered specular cube map, one dispatch per mip level (split-sum, Karis 2013): with
// n = v = r, the GGX-importance-sampled, n·l-weighted mean of the environment for the
// level's roughness (roughness = level / (levels − 1)). Roughness 0 is the environment.

#include "ibl_common.wgsl"

struct PrefilterPush {
    roughness: f32,
    sample_count: u32,
}

var<immediate> push: PrefilterPush;

@group(0) @binding(0) var environment: texture_cube<f32>;
@group(0) @binding(1) var environment_sampler: sampler;
@group(0) @binding(2) var prefiltered: texture_storage_2d_array<rgba16float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(prefiltered).x;
    if id.x >= size || id.y >= size || id.z >= 6u {
        return;
    }
    let n = ibl_cube_texel_direction(id.z, id.xy, size);
    var color = textureSampleLevel(environment, environment_sampler, n, 0.0).rgb;
    if push.roughness > 0.0 {
        let alpha = push.roughness * push.roughness;
        let frame = ibl_tangent_frame(n);
        let source_size = textureDimensions(environment).x;
        let max_lod = f32(textureNumLevels(environment) - 1u);
        var sum = vec3<f32>(0.0);
        var weight = 0.0;
        for (var i = 0u; i < push.sample_count; i = i + 1u) {
            let h = frame * ibl_importance_sample_ggx(ibl_hammersley(i, push.sample_count), alpha);
            let v_dot_h = dot(n, h);
            let l = 2.0 * v_dot_h * h - n;
            let n_dot_l = dot(n, l);
            if n_dot_l > 0.0 {
                // pdf of l = D(h)·(n·h) / (4 v·h), and n·h = v·h here.
                let pdf = ibl_d_ggx(v_dot_h, alpha) / 4.0;
                let lod = min(ibl_source_lod(pdf, push.sample_count, source_size), max_lod);
                sum = sum + textureSampleLevel(environment, environment_sampler, l, lod).rgb * n_dot_l;
                weight = weight + n_dot_l;
            }
        }
        color = sum / max(weight, 1e-6);
    }
    textureStore(prefiltered, vec2<i32>(id.xy), i32(id.z), vec4<f32>(color, 1.0));
}
