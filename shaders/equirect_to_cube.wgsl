// Equirectangular environment → cube map (docs/textures.md §6): every texel centre's direction
// looks up the equirectangular image bilinearly at level 0.

#include "ibl_common.wgsl"

@group(0) @binding(0) var equirect: texture_2d<f32>;
@group(0) @binding(1) var equirect_sampler: sampler;
@group(0) @binding(2) var cube: texture_storage_2d_array<rgba16float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(cube).x;
    if id.x >= size || id.y >= size || id.z >= 6u {
        return;
    }
    let d = ibl_cube_texel_direction(id.z, id.xy, size);
    let c = textureSampleLevel(equirect, equirect_sampler, ibl_direction_to_equirect_uv(d), 0.0);
    textureStore(cube, vec2<i32>(id.xy), i32(id.z), vec4<f32>(c.rgb, 1.0));
}
