// Diffuse irradiance cube map: E(n)/π = (1/π) ∫ L(l) max(n·l, 0) dl, estimated with
// cosine-distributed Hammersley samples (pdf = cos θ / π, so the estimator is the plain mean
// of L). A constant environment c gives c: Lambert diffuse is albedo × this map.

#include "ibl_common.wgsl"

// Samples per texel: a pipeline constant (a loop bounded by a push constant would make
// lavapipe 22.3 recompile the shader at every dispatch: docs/lavapipe.md).
override SAMPLE_COUNT: u32 = 64u;

@group(0) @binding(0) var environment: texture_cube<f32>;
@group(0) @binding(1) var environment_sampler: sampler;
@group(0) @binding(2) var irradiance: texture_storage_2d_array<rgba16float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(irradiance).x;
    if id.x >= size || id.y >= size || id.z >= 6u {
        return;
    }
    let n = ibl_cube_texel_direction(id.z, id.xy, size);
    let frame = ibl_tangent_frame(n);
    let source_size = textureDimensions(environment).x;
    let max_lod = f32(textureNumLevels(environment) - 1u);
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < SAMPLE_COUNT; i = i + 1u) {
        let l_t = ibl_sample_cosine(ibl_hammersley(i, SAMPLE_COUNT));
        let pdf = l_t.z / IBL_PI;
        let lod = min(ibl_source_lod(pdf, SAMPLE_COUNT, source_size), max_lod);
        sum = sum + textureSampleLevel(environment, environment_sampler, frame * l_t, lod).rgb;
    }
    let e = sum / f32(max(SAMPLE_COUNT, 1u));
    textureStore(irradiance, vec2<i32>(id.xy), i32(id.z), vec4<f32>(e, 1.0));
}
