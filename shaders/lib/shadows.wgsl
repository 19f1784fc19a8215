// Shadow-map visibility V_i (docs/equations.md S2.2): 2D maps (directional and spot lights) in one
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
        return light.shadow_texel;
    }
    return light.shadow_texel * length(light.position - p);
}

// Percentage-closer filtering (S2.2): the mean of the depth comparisons of the
// (2r + 1)^2 texels around the one containing uv, r = PCF_RADIUS. The texels are fetched
// four at a time by gathers (each returns the comparisons of a 2x2 block), not one at a
// time: the same comparisons in about half the texture operations.
fn pcf_2d(uv: vec2<f32>, layer: i32, depth_ref: f32) -> f32 {
    let size = frame.shadow_map_size;
    let r = i32(PCF_RADIUS);
    let base = floor(uv * size);
    var sum = 0.0;
    // Blocks of texel offsets (s, s + 1) x (t, t + 1) from -r; the last block of an odd
    // width keeps only its first column or row.
    for (var t = -r; t <= r; t = t + 2) {
        for (var s = -r; s <= r; s = s + 2) {
            // The corner shared by the block's four texels: a gather there returns exactly them
            // (x: (s, t + 1), y: (s + 1, t + 1), z: (s + 1, t), w: (s, t)).
            let corner = (base + vec2<f32>(f32(s + 1), f32(t + 1))) / size;
            let g = textureGatherCompare(shadow_maps, shadow_sampler, corner, layer, depth_ref);
            let right = select(0.0, 1.0, s + 1 <= r);
            let below = select(0.0, 1.0, t + 1 <= r);
            sum = sum + g.w + right * g.z + below * g.x + right * below * g.y;
        }
    }
    let width = f32(2 * r + 1);
    return sum / (width * width);
}

// V_i for a view-space point p with geometric view-space normal n_geom; `light_kind` is
// the light's LIGHT_*, `kind` its SHADOW_*.
fn shadow_visibility(light: Light, light_kind: u32, kind: u32, p: vec3<f32>, n_geom: vec3<f32>) -> f32 {
    if kind == SHADOW_NONE {
        return 1.0;
    }
    let layer = i32(light.shadow_layer);
    let bias = frame.receiver_bias;
    let lookup = p + n_geom * (frame.normal_offset * shadow_texel_size(light, light_kind, p));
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
        return pcf_2d(uv, layer, q.z - bias);
    }
    // Cube map: direction in world space, depth of the major axis (S2.2, point lights).
    let rotation = mat3x3<f32>(frame.world_from_view[0].xyz, frame.world_from_view[1].xyz, frame.world_from_view[2].xyz);
    let r = rotation * (lookup - light.position.xyz);
    let m = max(abs(r.x), max(abs(r.y), abs(r.z)));
    let near = light.shadow_near;
    let far = light.shadow_far;
    if m > far || m <= near {
        return 1.0;
    }
    let d_ref = far * (m - near) / (m * (far - near));
    return textureSampleCompareLevel(shadow_cubes, shadow_sampler, r, layer, d_ref - bias);
}
