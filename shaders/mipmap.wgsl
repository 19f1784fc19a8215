// One mip level of an 8-bit colour texture from the level above it (docs/textures.md §3): each
// texel is the mean of the texels of the level above that its footprint covers — the 2×2
// block for even sizes, up to 3×3 (clamped) for odd ones — averaged in linear light: for sRGB
// textures (push.srgb = 1) the UNORM views are decoded on load and encoded on store, because
// storage images cannot have an sRGB format.

#include "color.wgsl"

struct MipPush {
    srgb: u32,
}

var<immediate> push: MipPush;

@group(0) @binding(0) var source: texture_2d<f32>;
@group(0) @binding(1) var destination: texture_storage_2d<rgba8unorm, write>;

// select(), not `if`: a branch on the push constant alone would make lavapipe 22.3
// recompile the shader at every dispatch (docs/lavapipe.md). (lavapipe generates mips on the
// host; GPUs pay little for decoding every texel.)
fn decoded(texel: vec4<f32>) -> vec4<f32> {
    return select(texel, vec4<f32>(srgb_to_linear(texel.rgb), texel.a), push.srgb != 0u);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(destination);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let above = textureDimensions(source);
    // The footprint [first, last] of this texel in the level above.
    let first = (id.xy * above) / size;
    let last = min(((id.xy + vec2<u32>(1u)) * above + size - vec2<u32>(1u)) / size, above) - vec2<u32>(1u);
    var sum = vec4<f32>(0.0);
    var count = 0.0;
    for (var y = first.y; y <= last.y; y = y + 1u) {
        for (var x = first.x; x <= last.x; x = x + 1u) {
            sum = sum + decoded(textureLoad(source, vec2<i32>(vec2<u32>(x, y)), 0));
            count = count + 1.0;
        }
    }
    var mean = sum / max(count, 1.0);
    mean = select(mean, vec4<f32>(linear_to_srgb(mean.rgb), mean.a), push.srgb != 0u);
    textureStore(destination, vec2<i32>(id.xy), mean);
}
