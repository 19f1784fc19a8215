// Supersampling's resolve: each output texel is the average of a factor×factor block of the
// (linear) HDR input, so anti-aliasing happens before tone mapping. The input is exactly
// factor times the output's size.

@group(0) @binding(0) var source: texture_2d<f32>;
@group(0) @binding(1) var destination: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(destination);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    // The factor is the ratio of the sizes (a push constant bounding the loops would make
    // lavapipe 22.3 recompile the shader at every dispatch: docs/lavapipe.md).
    let f = max(textureDimensions(source).x / max(size.x, 1u), 1u);
    var sum = vec4<f32>(0.0);
    for (var j = 0u; j < f; j = j + 1u) {
        for (var i = 0u; i < f; i = i + 1u) {
            sum = sum + textureLoad(source, vec2<i32>(id.xy * f + vec2<u32>(i, j)), 0);
        }
    }
    textureStore(destination, vec2<i32>(id.xy), sum / f32(f * f));
}
