//! Set 0 of the scene shaders, by name: every binding the passes push is looked up once, at
//! start-up, by its WGSL variable's name in the shaders' reflection — a binding number
//! lives in the WGSL only (shaders/lib/frame.wgsl, shadows.wgsl, material_textures.wgsl,
//! environment.wgsl, shaders/deferred.wgsl), and a renamed or removed variable is an error
//! when the renderer is made, not a silently wrong descriptor.

use ash::vk;
use ashlight_graph::GraphError;
use ashlight_shaders::ShaderModule;

/// One binding of set 0: where it is and what it holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct SlotBinding {
    pub(super) binding: u32,
    pub(super) kind: vk::DescriptorType,
}

impl SlotBinding {
    /// A descriptor write to this binding (the caller adds the buffer or image infos).
    pub(super) fn write<'a>(&self) -> vk::WriteDescriptorSet<'a> {
        vk::WriteDescriptorSet::default()
            .dst_binding(self.binding)
            .descriptor_type(self.kind)
    }
}

/// A material texture's image and sampler bindings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct TextureSlot {
    pub(super) texture: SlotBinding,
    pub(super) sampler: SlotBinding,
}

/// The material textures' variable names, in the slot order of a draw's `TextureBinding`s
/// (scene.rs `SLOT_DEFAULTS`): `{name}_texture` and `{name}_sampler`.
const MATERIAL_TEXTURES: [&str; 6] = [
    "base_color",
    "metallic_roughness",
    "normal",
    "occlusion",
    "emissive",
    "height",
];

/// Every set-0 binding the scene passes push, resolved from the shaders' reflection.
#[derive(Clone, Copy, Debug)]
pub(super) struct SceneBindings {
    /// `frame`: the frame's uniforms (`GpuFrame`).
    pub(super) frame: SlotBinding,
    /// `draws`: every draw's world matrices and material (`GpuDraw`).
    pub(super) draws: SlotBinding,
    /// `draw_material`: the current draw's material (`GpuMaterial`).
    pub(super) draw_material: SlotBinding,
    /// `shadow_maps`, `shadow_cubes`, `shadow_sampler`.
    pub(super) shadow_maps: SlotBinding,
    pub(super) shadow_cubes: SlotBinding,
    pub(super) shadow_sampler: SlotBinding,
    /// The material's textures, in slot order.
    pub(super) textures: [TextureSlot; 6],
    /// `environment_cube`, `environment_sampler`, `irradiance_cube`, `prefiltered_cube`,
    /// `brdf_lut`, `lut_sampler`, in that order.
    pub(super) environment: [SlotBinding; 6],
    /// Deferred shading's inputs: `visibility`, `overlay`, `vertex_texels`,
    /// `triangle_texels`, `sample_transmittance`.
    pub(super) visibility: SlotBinding,
    pub(super) overlay: SlotBinding,
    pub(super) vertex_texels: SlotBinding,
    pub(super) triangle_texels: SlotBinding,
    pub(super) sample_transmittance: SlotBinding,
}

impl SceneBindings {
    /// Looks every binding up in `shaders` (the scene shaders sharing set 0).
    pub(super) fn resolve(shaders: &[&ShaderModule]) -> Result<Self, GraphError> {
        let find = |name: &str| -> Result<SlotBinding, GraphError> {
            shaders
                .iter()
                .find_map(|m| m.binding_named(name).filter(|b| b.group == 0))
                .map(|b| SlotBinding {
                    binding: b.binding,
                    kind: b.kind.descriptor_type(),
                })
                .ok_or_else(|| GraphError::BuiltinShader {
                    shader: "the scene shaders".into(),
                    detail: format!("no set-0 variable named {name:?}"),
                })
        };
        let mut textures = [TextureSlot {
            texture: find("base_color_texture")?,
            sampler: find("base_color_sampler")?,
        }; 6];
        for (slot, name) in textures.iter_mut().zip(MATERIAL_TEXTURES) {
            *slot = TextureSlot {
                texture: find(&format!("{name}_texture"))?,
                sampler: find(&format!("{name}_sampler"))?,
            };
        }
        let environment = [
            find("environment_cube")?,
            find("environment_sampler")?,
            find("irradiance_cube")?,
            find("prefiltered_cube")?,
            find("brdf_lut")?,
            find("lut_sampler")?,
        ];
        Ok(Self {
            frame: find("frame")?,
            draws: find("draws")?,
            draw_material: find("draw_material")?,
            shadow_maps: find("shadow_maps")?,
            shadow_cubes: find("shadow_cubes")?,
            shadow_sampler: find("shadow_sampler")?,
            textures,
            environment,
            visibility: find("visibility")?,
            overlay: find("overlay")?,
            vertex_texels: find("vertex_texels")?,
            triangle_texels: find("triangle_texels")?,
            sample_transmittance: find("sample_transmittance")?,
        })
    }
}
