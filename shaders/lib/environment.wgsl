// The environment map (bindings 18..23 of set 0): the radiance cube, the diffuse irradiance
// cube (E/π), the prefiltered specular cube (mip k = roughness k/(levels−1)) and the
// split-sum BRDF table (uv = (n·v, roughness) → (scale, bias)). Directions are world space.
// Explicit LODs everywhere: these are sampled from vertex shaders too.

#include "frame.wgsl"

@group(0) @binding(18) var environment_cube: texture_cube<f32>;
@group(0) @binding(19) var environment_sampler: sampler;
@group(0) @binding(20) var irradiance_cube: texture_cube<f32>;
@group(0) @binding(21) var prefiltered_cube: texture_cube<f32>;
@group(0) @binding(22) var brdf_lut: texture_2d<f32>;
@group(0) @binding(23) var lut_sampler: sampler;

fn has_environment() -> bool {
    return frame.environment_present > 0.5;
}

// View-space direction → world space.
fn view_to_world(d: vec3<f32>) -> vec3<f32> {
    return (frame.world_from_view * vec4<f32>(d, 0.0)).xyz;
}

fn environment_radiance(dir_world: vec3<f32>) -> vec3<f32> {
    return frame.environment_intensity * textureSampleLevel(environment_cube, environment_sampler, dir_world, 0.0).rgb;
}

fn environment_irradiance(n_world: vec3<f32>) -> vec3<f32> {
    return frame.environment_intensity * textureSampleLevel(irradiance_cube, environment_sampler, n_world, 0.0).rgb;
}

fn environment_prefiltered(r_world: vec3<f32>, roughness: f32) -> vec3<f32> {
    let lod = clamp(roughness, 0.0, 1.0) * frame.prefiltered_max_lod;
    return frame.environment_intensity * textureSampleLevel(prefiltered_cube, environment_sampler, r_world, lod).rgb;
}

fn environment_brdf(n_dot_v: f32, roughness: f32) -> vec2<f32> {
    return textureSampleLevel(brdf_lut, lut_sampler, vec2<f32>(clamp(n_dot_v, 0.0, 1.0), clamp(roughness, 0.0, 1.0)), 0.0).rg;
}
