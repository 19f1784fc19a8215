// The lighting pass's multisample resolve: each pixel the mean of its samples (what a
// resolve attachment gives for a float format). A compute pass rather than a render-pass
// resolve because lavapipe resolves by blits through Mesa's blitter, whose shaders it
// compiles anew in every process.
//
// Multisampled frames have 4 samples (`sample_count` in crates/passes/src/draw.rs), spelled out here: a loop
// to `textureNumSamples` ran about 1.5 times slower on lavapipe (Cornell box 1280×720,
// 14.5–20 against 11 ms).

@group(0) @binding(0) var source: texture_multisampled_2d<f32>;
@group(0) @binding(1) var destination: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(destination);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let p = vec2<i32>(id.xy);
    let sum = textureLoad(source, p, 0) + textureLoad(source, p, 1) + textureLoad(source, p, 2)
        + textureLoad(source, p, 3);
    textureStore(destination, p, sum * 0.25);
}
