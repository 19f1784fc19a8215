// Shadow-map visibility V_i (lighting.md S2.2): 2D maps (directional and spot lights) in one
// depth array, cube maps (point lights) in one depth cube array; comparison sampler with
// LESS_OR_EQUAL and a white border; percentage-closer filtering over a (2r+1)^2 kernel of
// comparison results. Requires frame.wgsl.

#include "frame.wgsl"
#include "specialization.wgsl"

@group(0) @binding(3) var shadow_maps: texture_depth_2d_array;
@group(0) @binding(4) var shadow_cubes: texture_depth_cube_array;
@group(0) @binding(5) var shadow_sampler: sampler_comparison;

// The world size of one shadow texel at p, for the normal offset.
fn shadow_texel_size(light: Light, light_kind: u32, p: vec3<f32>) -> f32 {
    if light_kind == LIGHT_DIRECTIONAL {
        return light.shadow.w;
    }
    return light.shadow.w * length(light.position.xyz - p);
}

// V_i for a view-space point p with geometric view-space normal n_geom; `light_kind` is
// the light's LIGHT_*, `kind` its SHADOW_*.
fn shadow_visibility(light: Light, light_kind: u32, kind: u32, p: vec3<f32>, n_geom: vec3<f32>) -> f32 {
    if kind == SHADOW_NONE {
        return 1.0;
    }
    let layer = i32(light.shadow.x);
    let bias = frame.shadow_params.z;
    let lookup = p + n_geom * (frame.shadow_params.w * shadow_texel_size(light, light_kind, p));
    if kind == SHADOW_MAP_2D {
        let c = light.shadow_from_view * vec4<f32>(lookup, 1.0);
        if c.w <= 0.0 {
            return 1.0;
        }
        let q = c.xyz / c.w;
        let uv = 0.5 * q.xy + vec2<f32>(0.5);
        if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || q.z > 1.0 {
            return 1.0;
        }
        let size = frame.shadow_params.x;
        let r = i32(PCF_RADIUS);
        var sum = 0.0;
        var taps = 0.0;
        for (var j = -r; j <= r; j = j + 1) {
            for (var i = -r; i <= r; i = i + 1) {
                let offset = vec2<f32>(f32(i), f32(j)) / size;
                sum = sum + textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + offset, layer, q.z - bias);
                taps = taps + 1.0;
            }
        }
        return sum / taps;
    }
    // Cube map: direction in world space, depth of the major axis (S2.2, point lights).
    let rotation = mat3x3<f32>(frame.world_from_view[0].xyz, frame.world_from_view[1].xyz, frame.world_from_view[2].xyz);
    let r = rotation * (lookup - light.position.xyz);
    let m = max(abs(r.x), max(abs(r.y), abs(r.z)));
    let near = light.shadow.y;
    let far = light.shadow.z;
    if m > far || m <= near {
        return 1.0;
    }
    let d_ref = far * (m - near) / (m * (far - near));
    return textureSampleCompareLevel(shadow_cubes, shadow_sampler, r, layer, d_ref - bias);
}
