//! What a lighting frame can be asked to do: lighting model, shading mode, specular form,
//! shadows, tone mapping, MSAA.

use glam::Vec3;

/// The lighting model (docs/equations.md S3, S4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShadingModel {
    /// Phong (S3.9).
    #[default]
    Phong,
    /// Cook-Torrance exactly as the course states it (S4.2).
    CookTorrance,
    /// The glTF 2.0 metallic-roughness BRDF.
    Gltf,
}

crate::option_enum!(ShadingModel {
    Phong => "phong",
    CookTorrance => "cook-torrance",
    Gltf => "gltf",
});
crate::option_enum!(PhongMode {
    Flat => "flat",
    Gouraud => "gouraud",
    Phong => "phong",
});
crate::option_enum!(Tonemap {
    None => "none",
    Reinhard => "reinhard",
    Aces => "aces",
    PbrNeutral => "pbr-neutral",
});
crate::option_enum!(Viewer {
    Projection => "projection",
    Local => "local",
    Infinite => "infinite",
});
crate::option_enum!(MsaaShading {
    Auto => "auto",
    Deferred => "deferred",
    Forward => "forward",
});

impl ShadingModel {
    /// Its id in frame.wgsl (`MODEL_*`).
    pub fn id(self) -> u32 {
        match self {
            ShadingModel::Phong => 0,
            ShadingModel::CookTorrance => 1,
            ShadingModel::Gltf => 2,
        }
    }
}

/// Where lighting is evaluated (S3.11).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum PhongMode {
    /// One normal per face: the true face normal, lighting per fragment.
    Flat,
    /// Lighting per vertex, colour interpolated.
    Gouraud,
    /// Normal interpolated, lighting per fragment.
    #[default]
    Phong,
}

/// Which Phong specular form (S3.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SpecularForm {
    /// `(r·v)^f`.
    #[default]
    Reflection,
    /// `(h·n)^f`.
    Halfway,
}

/// Tone-map operators of the final pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp to [0, 1].
    None,
    /// `x / (1 + x)`.
    Reinhard,
    /// Narkowicz's ACES fit.
    Aces,
    /// Khronos PBR Neutral.
    #[default]
    PbrNeutral,
}

impl Tonemap {
    /// The operator's id in tonemap.wgsl.
    pub fn id(self) -> u32 {
        match self {
            Tonemap::None => 0,
            Tonemap::Reinhard => 1,
            Tonemap::Aces => 2,
            Tonemap::PbrNeutral => 3,
        }
    }
}

/// Which shadow techniques run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ShadowTechniques {
    /// Shadow maps for shadow-casting lights.
    pub maps: bool,
    /// Planar projected shadows onto receiver planes.
    pub planar: bool,
}

/// Shadow-map parameters (S2.2 defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Techniques.
    pub techniques: ShadowTechniques,
    /// Width and height of each 2D shadow map (and cube face).
    pub map_size: u32,
    /// PCF kernel radius in texels: `(2r + 1)²` comparisons (1 → 3×3).
    pub pcf_radius: u32,
    /// Rasteriser constant depth bias.
    pub bias_constant: f32,
    /// Rasteriser slope-scaled depth bias.
    pub bias_slope: f32,
    /// Receiver bias in depth units subtracted from `d_ref`.
    pub receiver_bias: f32,
    /// Normal offset `k_n` in shadow texels.
    pub normal_offset: f32,
    /// Planar shadow opacity (0: no darkening, 1: black).
    pub planar_opacity: f32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self {
            techniques: ShadowTechniques::default(),
            map_size: 1024,
            pcf_radius: 1,
            bias_constant: 1.25,
            bias_slope: 1.75,
            receiver_bias: 0.0,
            normal_offset: 1.0,
            planar_opacity: 0.5,
        }
    }
}

/// Where specular lighting puts the viewer (docs/equations.md S3.1, S3.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Viewer {
    /// As the projection has it: at the eye under a perspective projection (`v` toward the
    /// eye), at infinity under an orthographic one, whose rays are parallel (`v` the
    /// camera's backward axis, the same at every pixel).
    #[default]
    Projection,
    /// Always at the eye — the course's local viewer, also under an orthographic
    /// projection.
    Local,
    /// Always at infinity along the camera's backward axis — the course's non-local viewer.
    Infinite,
}

impl Viewer {
    /// Whether `v` points toward the eye (rather than along the camera's backward axis) for
    /// a camera with (`orthographic`) or without a parallel projection.
    pub fn is_local(self, orthographic: bool) -> bool {
        match self {
            Viewer::Projection => !orthographic,
            Viewer::Local => true,
            Viewer::Infinite => false,
        }
    }
}

/// Everything global about how a frame is lit (S3.8 "Global").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightingSettings {
    /// Lighting model.
    pub model: ShadingModel,
    /// Flat, Gouraud or Phong shading.
    pub mode: PhongMode,
    /// Phong's specular form.
    pub specular: SpecularForm,
    /// Where the viewer is: by default as the projection has it (see [`Viewer`]).
    pub viewer: Viewer,
    /// Two-sided lighting.
    pub two_sided: bool,
    /// Global ambient `I_a^{in,global}`.
    pub global_ambient: Vec3,
    /// Enable emissive, ambient, diffuse, specular terms.
    pub enable: [bool; 4],
    /// Shadows.
    pub shadows: ShadowSettings,
    /// Draw wireframe (polygon mode LINE) instead of filled triangles.
    pub wireframe: bool,
    /// 1 or 4 samples per pixel.
    pub msaa: u32,
    /// Tone-map operator.
    pub tonemap: Tonemap,
    /// Exposure in EV (the HDR image is scaled by 2^EV before tone mapping).
    pub exposure_ev: f32,
    /// Background (clear) colour of the HDR target, linear RGBA.
    pub background: [f32; 4],
    /// How a multisampled frame is shaded: per sample in the forward pass, or once per pixel
    /// and surface from a visibility buffer (deferred.wgsl says how and why).
    pub msaa_shading: MsaaShading,
}

/// How a multisampled frame is shaded. Both give the same image but at a few edge pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MsaaShading {
    /// Deferred where it pays: when the opaque geometry's fragment shader samples, on average
    /// over its triangles, at least [`DEFERRED_MIN_TEXTURE_SAMPLES`] material textures. The
    /// deferred path adds a fixed cost per pixel (rebuilding the surface) and saves the
    /// fragment shader's cost on three of every four samples; on lavapipe that cost is
    /// mostly texture sampling.
    #[default]
    Auto,
    /// Deferred whenever the frame allows it.
    Deferred,
    /// Always the forward pass.
    Forward,
}

/// The average texture samples per fragment from which [`MsaaShading::Auto`] shades deferred.
/// Measured at 1280×720 with 4× MSAA and a shadow map on lavapipe, per frame: FlightHelmet
/// (3 samples: colour, occlusion-roughness-metalness, normal) 0.12–0.16 s deferred against
/// 0.19–0.23 s forward; Fox (1) the same either way (0.04–0.05 s), so forward, which creates
/// one pipeline less; the untextured Cornell box 0.070 s against 0.046 s.
pub const DEFERRED_MIN_TEXTURE_SAMPLES: f32 = 3.0;

impl Default for LightingSettings {
    fn default() -> Self {
        Self {
            model: ShadingModel::Phong,
            mode: PhongMode::Phong,
            specular: SpecularForm::Reflection,
            viewer: Viewer::Projection,
            two_sided: true,
            global_ambient: Vec3::splat(0.2),
            enable: [true; 4],
            shadows: ShadowSettings::default(),
            wireframe: false,
            msaa: 1,
            tonemap: Tonemap::default(),
            exposure_ev: 0.0,
            background: [0.0, 0.0, 0.0, 1.0],
            msaa_shading: MsaaShading::Auto,
        }
    }
}

impl LightingSettings {
    /// The flag bits of frame.wgsl for a camera with (`orthographic`) or without a parallel
    /// projection.
    pub fn flags(&self, orthographic: bool) -> u32 {
        let mut f = 0;
        if self.viewer.is_local(orthographic) {
            f |= 1;
        }
        if self.specular == SpecularForm::Halfway {
            f |= 2;
        }
        if self.two_sided {
            f |= 4;
        }
        for (i, on) in self.enable.iter().enumerate() {
            if *on {
                f |= 8 << i;
            }
        }
        f
    }

    /// The model id of frame.wgsl.
    pub fn model_id(&self) -> u32 {
        self.model.id()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_option_value_parses_back_from_its_name_and_a_wrong_name_lists_the_right_ones() {
        for v in ShadingModel::ALL {
            assert_eq!(v.name().parse::<ShadingModel>(), Ok(*v));
        }
        for v in PhongMode::ALL {
            assert_eq!(v.name().parse::<PhongMode>(), Ok(*v));
        }
        for v in Tonemap::ALL {
            assert_eq!(v.name().parse::<Tonemap>(), Ok(*v));
        }
        for v in MsaaShading::ALL {
            assert_eq!(v.name().parse::<MsaaShading>(), Ok(*v));
        }
        for v in Viewer::ALL {
            assert_eq!(v.name().parse::<Viewer>(), Ok(*v));
        }
        assert_eq!(ShadingModel::CookTorrance.name(), "cook-torrance");
        assert_eq!(
            "blinn".parse::<ShadingModel>(),
            Err("\"blinn\" is not one of phong, cook-torrance, gltf".to_owned())
        );
    }
}
