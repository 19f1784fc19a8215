//! [`RenderOptions`]: everything a render can be asked to do, with the defaults a user of a
//! command-line renderer expects.

use ashlight_passes::{MsaaShading, PhongMode, ShadingModel, Tonemap, Viewer};
use glam::Vec3;

/// Which shadow techniques to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadowMode {
    /// No shadows.
    Off,
    /// Shadow maps.
    Map,
    /// Planar projected shadows onto receiver planes.
    Planar,
    /// Both.
    Both,
}

/// Auxiliary outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Aov {
    /// Linear view-space depth (distance along the view axis), 0 for background.
    Depth,
    /// World-space shading normal.
    Normal,
    /// The material's diffuse albedo (linear).
    Albedo,
    /// The draw (instance) index + 1, 0 for background.
    Instance,
}

ashlight_passes::option_enum!(ShadowMode {
    Off => "off",
    Map => "map",
    Planar => "planar",
    Both => "both",
});
ashlight_passes::option_enum!(Aov {
    Depth => "depth",
    Normal => "normal",
    Albedo => "albedo",
    Instance => "instance",
});

/// A world axis used as "up".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpAxis(pub Vec3);

impl UpAxis {
    /// Parses `+Y`, `-Z`, `Y`, ...
    pub fn parse(text: &str) -> Option<Self> {
        let t = text.trim();
        let (sign, axis) = match t.strip_prefix('-') {
            Some(rest) => (-1.0, rest),
            None => (1.0, t.strip_prefix('+').unwrap_or(t)),
        };
        let v = match axis.to_ascii_uppercase().as_str() {
            "X" => Vec3::X,
            "Y" => Vec3::Y,
            "Z" => Vec3::Z,
            _ => return None,
        };
        Some(Self(v * sign))
    }
}

/// Camera choices; everything optional.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CameraOptions {
    /// Use the scene's camera with this index.
    pub index: Option<usize>,
    /// Eye position (world).
    pub position: Option<Vec3>,
    /// Look-at target (world).
    pub target: Option<Vec3>,
    /// Up axis (default +Y).
    pub up: Option<UpAxis>,
    /// Vertical field of view in degrees.
    pub fov_deg: Option<f32>,
    /// Orthographic projection.
    pub orthographic: bool,
    /// Orbit around the target: azimuth in degrees (about the up axis).
    pub azimuth_deg: Option<f32>,
    /// Orbit around the target: elevation in degrees.
    pub elevation_deg: Option<f32>,
}

/// How to render.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Output width in pixels.
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// MSAA samples: 1 or 4.
    pub msaa: u32,
    /// How multisampled frames are shaded (forward per sample, or deferred once per pixel;
    /// the same image but at a few edge pixels).
    pub msaa_shading: MsaaShading,
    /// Supersampling factor (renders N× larger and averages in linear HDR): 1 for none.
    pub ssaa: u32,
    /// Background colour, linear RGBA.
    pub background: [f32; 4],
    /// Transparent background (alpha 0 where nothing is drawn).
    pub transparent: bool,
    /// Lighting model; `None`: the scene's preset (glTF scenes: the glTF BRDF).
    pub shading: Option<ShadingModel>,
    /// Shading mode; `None`: the preset (Phong shading).
    pub phong_mode: Option<PhongMode>,
    /// Wireframe.
    pub wireframe: Option<bool>,
    /// Where specular lighting puts the viewer; `None`: the preset's (as the projection has
    /// it: at the eye under perspective, at infinity under an orthographic camera).
    pub viewer: Option<Viewer>,
    /// Shadows; `None`: the preset (glTF scenes: shadow maps).
    pub shadows: Option<ShadowMode>,
    /// Shadow-map size.
    pub shadow_map_size: u32,
    /// PCF kernel radius (1 → 3×3).
    pub pcf: u32,
    /// Camera choices.
    pub camera: CameraOptions,
    /// Multiplies every light's intensity.
    pub light_scale: f32,
    /// Global ambient override.
    pub ambient: Option<Vec3>,
    /// Tone-map operator.
    pub tonemap: Tonemap,
    /// Exposure in EV.
    pub exposure: f32,
    /// Auxiliary outputs to produce.
    pub aovs: Vec<Aov>,
    /// An equirectangular Radiance `.hdr` environment: image-based lighting, a mirror term
    /// for Phong materials, and the background (unless transparent).
    pub hdri: Option<std::path::PathBuf>,
    /// Multiplies the environment's radiance.
    pub hdri_intensity: f32,
    /// Seconds into the scene's animation ([`crate::RenderScene::animation`]): the render
    /// draws that moment (`None`, or a scene without one: the scene as it is). Frame after
    /// frame of one animation, only its pose and the uniforms change on the GPU.
    pub time: Option<f32>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 512,
            height: 512,
            msaa: 1,
            msaa_shading: MsaaShading::Auto,
            ssaa: 1,
            background: [0.05, 0.05, 0.06, 1.0],
            transparent: false,
            shading: None,
            phong_mode: None,
            wireframe: None,
            viewer: None,
            shadows: None,
            shadow_map_size: 1024,
            pcf: 1,
            camera: CameraOptions::default(),
            light_scale: 1.0,
            ambient: None,
            tonemap: Tonemap::PbrNeutral,
            exposure: 0.0,
            aovs: Vec::new(),
            hdri: None,
            hdri_intensity: 1.0,
            time: None,
        }
    }
}

impl RenderOptions {
    /// Checks ranges; a typed error names the first bad option.
    pub fn validate(&self) -> crate::Result<()> {
        let bad = |m: String| Err(crate::Error::InvalidOption(m));
        if self.width == 0 || self.height == 0 || self.width > 16384 || self.height > 16384 {
            return bad(format!(
                "size {}x{} must be between 1x1 and 16384x16384",
                self.width, self.height
            ));
        }
        if !matches!(self.msaa, 1 | 4) {
            return bad(format!("--msaa {} must be 1 or 4", self.msaa));
        }
        if self.time.is_some_and(|t| !t.is_finite()) {
            return bad("the animation time must be a finite number of seconds".into());
        }
        if !(1..=8).contains(&self.ssaa) {
            return bad(format!("--ssaa {} must be between 1 and 8", self.ssaa));
        }
        if (self.width * self.ssaa).max(self.height * self.ssaa) > 16384 {
            return bad("--ssaa times the size exceeds 16384 pixels".into());
        }
        if !(16..=8192).contains(&self.shadow_map_size) {
            return bad(format!(
                "--shadow-map-size {} must be between 16 and 8192",
                self.shadow_map_size
            ));
        }
        if self.pcf > 8 {
            return bad(format!("--pcf {} must be at most 8", self.pcf));
        }
        if !self.light_scale.is_finite() || self.light_scale < 0.0 {
            return bad("--light-scale must be a non-negative number".into());
        }
        if !self.hdri_intensity.is_finite() || self.hdri_intensity < 0.0 {
            return bad("--hdri-intensity must be a non-negative number".into());
        }
        if !self.exposure.is_finite() {
            return bad("--exposure must be finite".into());
        }
        if let Some(f) = self.camera.fov_deg {
            if !(f > 0.0 && f < 180.0) {
                return bad(format!("--fov {f} must be between 0 and 180 degrees"));
            }
        }
        Ok(())
    }
}
