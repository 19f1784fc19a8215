// The data every lighting shader sees: the frame (camera, global settings, lights),
// materials and per-draw transforms. Lighting is evaluated in view space (docs/equations.md
// S0).

const MAX_LIGHTS: u32 = 16u;

const LIGHT_DIRECTIONAL: u32 = 0u;
const LIGHT_POINT: u32 = 1u;
const LIGHT_SPOT: u32 = 2u;

const SHADOW_NONE: u32 = 0u;
const SHADOW_MAP_2D: u32 = 1u;
const SHADOW_MAP_CUBE: u32 = 2u;

// Frame.flags bits.
const FLAG_LOCAL_VIEWER: u32 = 1u;
const FLAG_HALFWAY: u32 = 2u;
const FLAG_TWO_SIDED: u32 = 4u;
const FLAG_EMISSIVE: u32 = 8u;
const FLAG_AMBIENT: u32 = 16u;
const FLAG_DIFFUSE: u32 = 32u;
const FLAG_SPECULAR: u32 = 64u;

// Frame.model: the lighting model.
const MODEL_PHONG: u32 = 0u;
const MODEL_COOK_TORRANCE: u32 = 1u;
const MODEL_GLTF: u32 = 2u;

// Every struct below is mirrored field for field by crates/passes/src/gpu_types.rs
// (a test compares the two by name and offset). A vec3 followed by a scalar shares its 16
// bytes, in WGSL's uniform layout as in `#[repr(C)]`.

struct Light {
    // View-space position (point and spot lights).
    position: vec3<f32>,
    // LIGHT_*, as a float.
    kind: f32,
    // View-space travel direction (directional) or spot axis.
    direction: vec3<f32>,
    // Cosine of the spot cut-off angle.
    cos_cutoff: f32,
    ambient: vec3<f32>,
    // Spot exponent c (eq. IV.14).
    spot_exponent: f32,
    diffuse: vec3<f32>,
    // 1 if distance attenuation applies.
    attenuated: f32,
    specular: vec3<f32>,
    // 1 if the light is a spotlight.
    spotlight: f32,
    // k_c, k_l, k_q (eq. IV.13).
    attenuation: vec3<f32>,
    // SHADOW_*, as a float.
    shadow_kind: f32,
    // The shadow map's 2D array layer or cube index.
    shadow_layer: f32,
    // The shadow camera's near and far planes.
    shadow_near: f32,
    shadow_far: f32,
    // World size of one shadow texel per unit distance (perspective) or absolute
    // (orthographic), for the normal offset.
    shadow_texel: f32,
    // View space -> the light's clip space (2D shadow maps).
    shadow_from_view: mat4x4<f32>,
}

struct Frame {
    view_from_world: mat4x4<f32>,
    clip_from_view: mat4x4<f32>,
    world_from_view: mat4x4<f32>,
    global_ambient: vec3<f32>,
    // The lighting model (MODEL_*).
    model: u32,
    // FLAG_* bits.
    flags: u32,
    light_count: u32,
    // PCF kernel radius in texels.
    pcf_radius: u32,
    // 2D shadow map size in texels.
    shadow_map_size: f32,
    // Cube shadow map size in texels.
    shadow_cube_size: f32,
    // Receiver bias.
    receiver_bias: f32,
    // Normal offset factor k_n.
    normal_offset: f32,
    // 1 with an environment map.
    environment_present: f32,
    // What the environment's radiance is scaled by.
    environment_intensity: f32,
    // The prefiltered map's largest LOD.
    prefiltered_max_lod: f32,
    // 1 to draw the environment as the background.
    environment_background: f32,
    // Rounds the scalars up to 16 bytes (the next member is a matrix).
    padding: u32,
    // Clip -> view (the skybox's view rays).
    view_from_clip: mat4x4<f32>,
    lights: array<Light, 16>,
}

struct Material {
    // Emissive I_e (Phong and the glTF BRDF).
    emissive: vec3<f32>,
    // Phong specular exponent f.
    shininess: f32,
    // Ambient reflectivity rho_a.
    ambient: vec3<f32>,
    // 1 to use Schlick's Fresnel in Phong's specular term (docs/equations.md S3.4).
    phong_fresnel: f32,
    // Diffuse reflectivity rho_d.
    diffuse: vec3<f32>,
    // Cook-Torrance's Beckmann roughness m.
    beckmann_m: f32,
    // Specular reflectivity rho_s (Phong).
    specular: vec3<f32>,
    // 1 for Schlick's Fresnel in Cook-Torrance, 0 for the full equation.
    schlick_fresnel: f32,
    // Index of refraction per channel (Cook-Torrance).
    ior: vec3<f32>,
    // glTF metallic.
    metallic: f32,
    // Cook-Torrance specular scale s.
    specular_scale: vec3<f32>,
    // glTF perceptual roughness.
    roughness: f32,
    // glTF base colour (linear), with alpha.
    base_color: vec4<f32>,
    // F0 (Cook-Torrance with Schlick's Fresnel).
    f0: vec3<f32>,
    // 1 if double-sided.
    double_sided: f32,
    // Cook-Torrance's own emissive.
    ct_emissive: vec3<f32>,
    // 1 to multiply the base colour by the vertex colours.
    vertex_colors: u32,
    // Cook-Torrance's own ambient reflectivity.
    ct_ambient: vec3<f32>,
    // ALPHA_*.
    alpha_mode: u32,
    // Cook-Torrance's own diffuse reflectivity.
    ct_diffuse: vec3<f32>,
    // Alpha cut-off (ALPHA_MASK).
    alpha_cutoff: f32,
    // Present textures (1 << TEX_*), and TEX_OCCLUSION_IN_METALLIC_ROUGHNESS.
    texture_bits: u32,
    // Per slot, 1 << TEX_* if it reads texture coordinate set 1.
    uv1_bits: u32,
    normal_scale: f32,
    occlusion_strength: f32,
    // Per texture slot, two rows of the 2×3 KHR_texture_transform matrix (xyz; w unused).
    uv_transform: array<vec4<f32>, 12>,
    // Mirror reflectivity of the environment (Phong).
    mirror: vec3<f32>,
    // Bump-map height scale.
    height_scale: f32,
    // 1 for KHR_materials_unlit: the base colour as it is, no lighting.
    unlit: u32,
    // The glTF BRDF's dielectric F0, ((ior − 1)/(ior + 1))² (KHR_materials_ior; 0.04).
    dielectric_f0: f32,
    // Unused, to the struct's 16-byte alignment (scalars: a uniform array's stride is 16).
    padding_1: u32,
    padding_2: u32,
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
    // The material's index.
    material: u32,
    // The shading group (GpuScene::shading_groups).
    shading_group: u32,
    // The first index in the scene's index buffer.
    first_index: u32,
    // The vertex offset (an i32's bits).
    vertex_offset: u32,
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
