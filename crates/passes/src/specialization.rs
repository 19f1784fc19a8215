//! The forward pass's pipeline constants (`shaders/lib/specialization.wgsl`): what a frame
//! and a material fix in the forward shaders, so that each forward pipeline is compiled for
//! exactly the lighting model, lights, shadows, environment and textures it draws with.
//!
//! The uniforms still carry the same values (the AOV and skybox shaders read them); these
//! constants are what the forward shaders branch on. On lavapipe this halves the cost of the
//! lighting pass: Mesa folds the constant branches away instead of running every path of the
//! shader under an execution mask.

use super::gpu_types::{GpuFrame, GpuMaterial, MAX_LIGHTS, OCCLUSION_IN_METALLIC_ROUGHNESS_BIT};
use super::settings::ShadingModel;

/// What one frame fixes in the forward shaders: the first four from `GpuFrame::settings`,
/// the light and shadow kinds from `GpuFrame::lights`, the environment from
/// `GpuFrame::environment`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) struct FrameConstants {
    model: u32,
    flags: u32,
    light_count: u32,
    pcf_radius: u32,
    /// LIGHT_* of light i in bits 2i, 2i + 1.
    light_kinds: u32,
    /// SHADOW_* of light i in bits 2i, 2i + 1.
    shadow_kinds: u32,
    /// Bit i: light i is attenuated with distance.
    attenuated: u32,
    environment: bool,
}

impl FrameConstants {
    /// The constants of a frame's uniforms.
    pub(crate) fn of(frame: &GpuFrame) -> Self {
        let light_count = frame.light_count.min(MAX_LIGHTS as u32);
        let mut light_kinds = 0;
        let mut shadow_kinds = 0;
        let mut attenuated = 0;
        for (i, light) in frame.lights.iter().take(light_count as usize).enumerate() {
            light_kinds |= (light.kind as u32 & 3) << (2 * i);
            shadow_kinds |= (light.shadow_kind as u32 & 3) << (2 * i);
            // Only positional lights attenuate (a directional light ignores the bit: no
            // pipeline variant for it).
            let positional = light.kind as u32 & 3 != 0;
            attenuated |= u32::from(positional && light.attenuated > 0.5) << i;
        }
        Self {
            model: frame.model,
            flags: frame.flags,
            light_count,
            pcf_radius: frame.pcf_radius,
            light_kinds,
            shadow_kinds,
            attenuated,
            environment: frame.environment_present > 0.5,
        }
    }
}

/// What one material fixes in the forward shaders: its textures, coordinate sets, alpha
/// mode and vertex colours, and its Cook-Torrance Fresnel mode
/// (`GpuMaterial::schlick_fresnel`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) struct MaterialConstants {
    textures: u32,
    texcoord1: u32,
    alpha_mode: u32,
    vertex_colors: bool,
    schlick: bool,
    unlit: bool,
}

impl MaterialConstants {
    /// Alpha mode MASK (the fragment shader discards).
    pub(crate) fn alpha_masked(&self) -> bool {
        self.alpha_mode == 1
    }

    /// How many textures the forward fragment shader samples for this material (a packed
    /// occlusion-roughness-metalness texture counts once).
    pub(crate) fn texture_samples(&self) -> u32 {
        let slots = (self.textures & 0x3f).count_ones();
        let shared = 1 << OCCLUSION_IN_METALLIC_ROUGHNESS_BIT;
        slots - u32::from(self.textures & shared != 0)
    }

    /// The constants of a material's GPU form.
    pub(crate) fn of(material: &GpuMaterial) -> Self {
        Self {
            textures: material.texture_bits,
            texcoord1: material.uv1_bits,
            alpha_mode: material.alpha_mode,
            vertex_colors: material.vertex_colors != 0,
            schlick: material.schlick_fresnel > 0.5,
            unlit: material.unlit != 0,
        }
    }
}

/// Every pipeline constant of one forward pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) struct ForwardConstants {
    /// The frame's part.
    pub frame: FrameConstants,
    /// The material's part.
    pub material: MaterialConstants,
}

impl ForwardConstants {
    /// The constants of a pipeline drawing `material` in a frame of `frame`: a choice only
    /// one lighting model makes (the Fresnel mode of Cook-Torrance) is dropped under the
    /// others, so they share a pipeline.
    pub(crate) fn new(frame: FrameConstants, material: MaterialConstants) -> Self {
        let mut material = material;
        material.schlick &= frame.model == ShadingModel::CookTorrance.id();
        Self { frame, material }
    }

    /// The `override` names of specialization.wgsl with their values.
    pub(crate) fn values(&self) -> [(&'static str, f64); 14] {
        let (f, m) = (&self.frame, &self.material);
        [
            ("LIGHTING_MODEL", f.model as f64),
            ("LIGHTING_FLAGS", f.flags as f64),
            ("LIGHT_COUNT", f.light_count as f64),
            ("LIGHT_KINDS", f.light_kinds as f64),
            ("SHADOW_KINDS", f.shadow_kinds as f64),
            ("LIGHT_ATTENUATED", f.attenuated as f64),
            ("PCF_RADIUS", f.pcf_radius as f64),
            ("HAS_ENVIRONMENT", bool_value(f.environment)),
            ("MATERIAL_TEXTURES", m.textures as f64),
            ("MATERIAL_TEXCOORD1", m.texcoord1 as f64),
            ("MATERIAL_ALPHA_MODE", m.alpha_mode as f64),
            ("MATERIAL_VERTEX_COLORS", bool_value(m.vertex_colors)),
            ("MATERIAL_UNLIT", bool_value(m.unlit)),
            ("MATERIAL_SCHLICK", bool_value(m.schlick)),
        ]
    }

    /// The values of deferred.wgsl: these, whether the frame has blended draws (an overlay
    /// to compose), the passes each shading group takes and whether the classification's
    /// stencil holds a bit per group (deferred/groups.rs `GroupStencil`).
    pub(crate) fn deferred_values(
        &self,
        overlay: bool,
        surface_passes: u32,
        group_bits: bool,
    ) -> Vec<(&'static str, f64)> {
        let mut values = self.values().to_vec();
        values.push(("HAS_OVERLAY", bool_value(overlay)));
        values.push(("SURFACE_PASSES", surface_passes as f64));
        values.push(("GROUP_BITS", bool_value(group_bits)));
        values
    }
}

/// A boolean pipeline constant's value.
fn bool_value(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu_types::{GpuLight, GpuMaterial};
    use bytemuck::Zeroable;

    #[test]
    fn light_and_shadow_kinds_are_packed_two_bits_per_light_and_attenuation_one() {
        let mut frame = GpuFrame::zeroed();
        (
            frame.model,
            frame.flags,
            frame.light_count,
            frame.pcf_radius,
        ) = (2, 0x45, 3, 1);
        frame.environment_present = 1.0;
        let kinds = [(0.0, 1.0), (1.0, 2.0), (2.0, 0.0), (1.0, 2.0)];
        for (i, (kind, shadow)) in kinds.iter().enumerate() {
            let mut l = GpuLight::zeroed();
            l.kind = *kind;
            l.shadow_kind = *shadow;
            l.attenuated = if i == 1 || i == 3 { 1.0 } else { 0.0 };
            frame.lights[i] = l;
        }
        let c = FrameConstants::of(&frame);
        // Light 3 is past the count: not part of the key.
        assert_eq!(c.light_kinds, 0b10_01_00);
        assert_eq!(c.shadow_kinds, 0b00_10_01);
        // Light 1 is a point light; light 3 is past the count.
        assert_eq!(c.attenuated, 0b010);
        frame.lights[0].attenuated = 1.0;
        assert_eq!(
            FrameConstants::of(&frame).attenuated,
            0b010,
            "light 0 is directional: no attenuation bit"
        );
        assert_eq!(
            (c.model, c.flags, c.light_count, c.pcf_radius),
            (2, 0x45, 3, 1)
        );
        assert!(c.environment);
    }

    #[test]
    fn the_fresnel_mode_counts_only_for_cook_torrance() {
        let mut material = GpuMaterial::zeroed();
        material.schlick_fresnel = 1.0;
        let m = MaterialConstants::of(&material);
        let mut frame = GpuFrame::zeroed();
        for (model, schlick) in [(0, false), (1, true), (2, false)] {
            frame.model = model;
            let c = ForwardConstants::new(FrameConstants::of(&frame), m);
            assert_eq!(c.material.schlick, schlick, "model {model}");
        }
    }

    #[test]
    fn every_constant_is_declared_by_the_forward_shader() {
        let module = ashlight_shaders::Specializable::builtin("forward.wgsl").unwrap();
        let declared = module.overrides();
        let values = ForwardConstants::default().values();
        for (name, _) in values {
            assert!(
                declared.contains(&name),
                "{name} is not an override of forward.wgsl"
            );
        }
        assert_eq!(
            declared.len(),
            values.len(),
            "forward.wgsl declares {declared:?}"
        );
    }
}
