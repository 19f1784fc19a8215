// The forward pass's pipeline constants. crates/passes/src/specialization.rs gives
// each forward pipeline the values of its frame (lighting model, flags, lights, PCF kernel,
// environment) and of its material (textures, texture coordinate sets, alpha mode, vertex
// colours); the uniforms hold the same values for the other shaders. As constants they let
// the driver drop every branch a pipeline cannot take — on lavapipe, where both sides of
// every `if` run under a mask, that is most of the fragment shader's cost.

#include "frame.wgsl"

// MODEL_*.
override LIGHTING_MODEL: u32 = 0u;
// FLAG_* bits.
override LIGHTING_FLAGS: u32 = 0u;
// Lights in `frame.lights` (at most MAX_LIGHTS).
override LIGHT_COUNT: u32 = 0u;
// LIGHT_* of light i in bits 2i and 2i + 1.
override LIGHT_KINDS: u32 = 0u;
// SHADOW_* of light i in bits 2i and 2i + 1.
override SHADOW_KINDS: u32 = 0u;
// Bit i: light i's intensity falls off with distance (`Light.attenuated` = 1).
override LIGHT_ATTENUATED: u32 = 0u;
// Percentage-closer filtering over (2r + 1)^2 shadow-map texels.
override PCF_RADIUS: u32 = 1u;
// Whether an environment map lights the scene.
override HAS_ENVIRONMENT: bool = false;
// The material's present textures (bit TEX_* set).
override MATERIAL_TEXTURES: u32 = 0u;
// Texture slots that read texture coordinate set 1 (bit TEX_* set).
override MATERIAL_TEXCOORD1: u32 = 0u;
// ALPHA_*.
override MATERIAL_ALPHA_MODE: u32 = 0u;
// Whether vertex colours multiply the base colour.
override MATERIAL_VERTEX_COLORS: bool = false;
// KHR_materials_unlit: the base colour as it is, no lighting (`Material.unlit` = 1).
override MATERIAL_UNLIT: bool = false;
// Cook-Torrance with Schlick's Fresnel, not the full equation (`Material.schlick_fresnel` = 1).
override MATERIAL_SCHLICK: bool = false;

fn light_kind(i: u32) -> u32 {
    return (LIGHT_KINDS >> (2u * i)) & 3u;
}

fn light_attenuated(i: u32) -> bool {
    return (LIGHT_ATTENUATED & (1u << i)) != 0u;
}

fn shadow_kind(i: u32) -> u32 {
    return (SHADOW_KINDS >> (2u * i)) & 3u;
}

fn lighting_flag(bit: u32) -> bool {
    return (LIGHTING_FLAGS & bit) != 0u;
}
