// The data every lighting shader sees: the frame (camera, global settings, lights),
// materials and per-draw transforms. Mirrored byte for byte by
// crates/graph/src/passes/gpu_types.rs; lighting is evaluated in view space (docs/equations.md S0).

const MAX_LIGHTS: u32 = 16u;

const LIGHT_DIRECTIONAL: u32 = 0u;
const LIGHT_POINT: u32 = 1u;
const LIGHT_SPOT: u32 = 2u;

const SHADOW_NONE: u32 = 0u;
const SHADOW_MAP_2D: u32 = 1u;
const SHADOW_MAP_CUBE: u32 = 2u;

// Frame.settings.y bits.
const FLAG_LOCAL_VIEWER: u32 = 1u;
const FLAG_HALFWAY: u32 = 2u;
const FLAG_TWO_SIDED: u32 = 4u;
const FLAG_EMISSIVE: u32 = 8u;
const FLAG_AMBIENT: u32 = 16u;
const FLAG_DIFFUSE: u32 = 32u;
const FLAG_SPECULAR: u32 = 64u;

// Frame.settings.x: the lighting model.
const MODEL_PHONG: u32 = 0u;
const MODEL_COOK_TORRANCE: u32 = 1u;
const MODEL_GLTF: u32 = 2u;

struct Light {
    // xyz: view-space position; w: kind (LIGHT_*).
    position: vec4<f32>,
    // xyz: view-space travel direction (directional) or spot axis; w: cos of the spot cut-off.
    direction: vec4<f32>,
    // rgb: ambient intensity; w: spot exponent c.
    ambient: vec4<f32>,
    // rgb: diffuse intensity; w: 1 if distance attenuation applies.
    diffuse: vec4<f32>,
    // rgb: specular intensity; w: 1 if the light is a spotlight.
    specular: vec4<f32>,
    // xyz: k_c, k_l, k_q; w: shadow kind (SHADOW_*).
    attenuation: vec4<f32>,
    // x: shadow layer (2D array layer or cube index); y: near; z: far; w: world size of one
    // shadow texel per unit distance (perspective) or absolute (orthographic), for the
    // normal offset.
    shadow: vec4<f32>,
    // View space -> the light's clip space (2D shadow maps).
    shadow_from_view: mat4x4<f32>,
}

struct Frame {
    view_from_world: mat4x4<f32>,
    clip_from_view: mat4x4<f32>,
    world_from_view: mat4x4<f32>,
    // rgb: global ambient; w: unused.
    global_ambient: vec4<f32>,
    // x: model (MODEL_*), y: flags (FLAG_*), z: light count, w: PCF kernel radius in texels.
    settings: vec4<u32>,
    // x: 2D shadow map size in texels, y: cube shadow map size, z: receiver bias, w: normal
    // offset factor k_n.
    shadow_params: vec4<f32>,
    // x: 1 with an environment map, y: its intensity, z: the prefiltered map's largest LOD,
    // w: 1 to draw it as the background.
    environment: vec4<f32>,
    // Clip → view (the skybox's view rays).
    view_from_clip: mat4x4<f32>,
    lights: array<Light, 16>,
}

struct Material {
    // rgb: emissive I_e; w: Phong specular exponent f.
    emissive: vec4<f32>,
    // rgb: ambient reflectivity rho_a; w: use-Fresnel u_F (Phong).
    ambient: vec4<f32>,
    // rgb: diffuse reflectivity rho_d; w: Beckmann roughness m (Cook-Torrance).
    diffuse: vec4<f32>,
    // rgb: specular reflectivity rho_s (Phong); w: 1 for Schlick's Fresnel (Cook-Torrance).
    specular: vec4<f32>,
    // rgb: index of refraction per channel (Cook-Torrance); w: glTF metallic.
    ior: vec4<f32>,
    // rgb: Cook-Torrance specular scale s; w: glTF perceptual roughness.
    specular_scale: vec4<f32>,
    // rgba: glTF base colour (linear).
    base_color: vec4<f32>,
    // rgb: F0 (Cook-Torrance Schlick); w: 1 if double-sided.
    f0: vec4<f32>,
    // Cook-Torrance's own emissive, ambient and diffuse (rgb).
    ct_emissive: vec4<f32>,
    ct_ambient: vec4<f32>,
    ct_diffuse: vec4<f32>,
    // x: present textures (TEX_* bits), y: texture coordinate set 1 bits (per slot), z: alpha
    // mode (ALPHA_*), w: 1 to multiply by vertex colours.
    textures: vec4<u32>,
    // x: alpha cut-off, y: normal scale, z: occlusion strength, w: bump height scale.
    texture_params: vec4<f32>,
    // Per texture slot, two rows of the 2×3 KHR_texture_transform matrix.
    uv_transform: array<vec4<f32>, 12>,
    // rgb: mirror reflectivity of the environment (Phong).
    mirror: vec4<f32>,
}

const TEX_BASE_COLOR: u32 = 0u;
const TEX_METALLIC_ROUGHNESS: u32 = 1u;
const TEX_NORMAL: u32 = 2u;
const TEX_OCCLUSION: u32 = 3u;
const TEX_EMISSIVE: u32 = 4u;
const TEX_HEIGHT: u32 = 5u;
// A bit of `textures.x` besides the slots: the occlusion texture is the metallic-roughness
// texture (same image, sampler, coordinate set and transform — glTF's packed
// occlusion-roughness-metalness), so one sample serves both.
const TEX_OCCLUSION_IN_METALLIC_ROUGHNESS: u32 = 8u;

const ALPHA_OPAQUE: u32 = 0u;
const ALPHA_MASK: u32 = 1u;
const ALPHA_BLEND: u32 = 2u;

struct Draw {
    world_from_local: mat4x4<f32>,
    // Inverse transpose of the upper 3x3 of world_from_local (columns 0..2).
    normal_from_local: mat4x4<f32>,
    // x: material index, y: shading group (GpuScene::shading_groups), z: first index in the
    // scene's index buffer, w: vertex offset (an i32).
    material: vec4<u32>,
}

// In the visibility buffer (visibility.wgsl): the sample saw a front face.
const VISIBILITY_FRONT_FACING: u32 = 0x80000000u;

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(2) var<storage, read> draws: array<Draw>;

// The draw's material, bound per draw at its offset in the scene's material uniform buffer
// (GpuScene::material_uniforms): read at constant offsets it costs a fraction of an indexed
// storage-buffer load per fragment on a software rasterizer.
@group(0) @binding(24) var<uniform> draw_material: Material;

// The clip-space position of draw `draw`'s local point `p`, with the products in the order
// the forward pass takes them (surface.wgsl's to_view), so that every pass agrees on depth.
fn clip_position(draw: u32, p: vec3<f32>) -> vec4<f32> {
    let world = draws[draw].world_from_local * vec4<f32>(p, 1.0);
    return frame.clip_from_view * (frame.view_from_world * world);
}
