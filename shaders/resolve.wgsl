// The lighting pass's multisample resolve: each pixel the mean of its samples (what a
// resolve attachment gives for a float format). A compute pass rather than a render-pass
// resolve because lavapipe resolves by blits through Mesa's blitter, whose shaders it
// compiles anew in every process.

@group(0) @binding(0) var source: texture_multisampled_2d<f32>;
@group(0) @binding(1) var destination: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(destination);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let samples = textureNumSamples(source);
    var sum = vec4<f32>(0.0);
    for (var s = 0u; s < samples; s = s + 1u) {
        sum = sum + textureLoad(source, vec2<i32>(id.xy), i32(s));
    }
    textureStore(destination, vec2<i32>(id.xy), sum / f32(max(samples, 1u)));
}
