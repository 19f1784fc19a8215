//! [`Settings`]: the keys of a `[[test]]` or `[presets.NAME]` table, merged (a test's own
//! keys over its preset's) and mapped onto [`RenderOptions`] and [`Thresholds`] — the one
//! place where manifest keys meet render options.

use super::compare::Thresholds;
use ashlight::{
    CameraOptions, MsaaShading, PhongMode, RenderOptions, ShadingModel, ShadowMode, Tonemap,
    UpAxis, Viewer,
};
use glam::Vec3;
use serde::Deserialize;

/// The output size when neither a test nor its preset gives one.
pub const DEFAULT_SIZE: [u32; 2] = [128, 128];

/// `msaa_shading = "auto" | "deferred" | "forward"`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// The test's name (its golden is `goldens/NAME.png`): letters, digits, `-`, `_`, `.`.
    pub name: Option<String>,
    /// `builtin:NAME` or a glTF file relative to the manifest.
    pub scene: Option<String>,
    /// The preset whose keys this test inherits.
    pub preset: Option<String>,
    /// A glTF scene's animation to pose it with, by name or index (default with `time`:
    /// the first).
    pub animation: Option<String>,
    /// Seconds into that animation.
    pub time: Option<f32>,
    /// `[width, height]`, each at most 256 (default `[128, 128]`).
    pub size: Option<[u32; 2]>,
    /// Lighting model (default: the scene's).
    pub shading: Option<ShadingModel>,
    /// Shading mode (default: the scene's).
    pub phong_mode: Option<PhongMode>,
    /// Draw edges only.
    pub wireframe: Option<bool>,
    /// Where specular lighting puts the viewer (default: as the projection has it).
    pub viewer: Option<Viewer>,
    /// Shadow techniques (default: the scene's).
    pub shadows: Option<ShadowMode>,
    /// Shadow-map size in texels (default 1024).
    pub shadow_map_size: Option<u32>,
    /// PCF radius (default 1).
    pub pcf: Option<u32>,
    /// MSAA samples, 1 or 4.
    pub msaa: Option<u32>,
    /// How multisampled frames are shaded (default auto).
    pub msaa_shading: Option<MsaaShading>,
    /// Supersampling factor.
    pub ssaa: Option<u32>,
    /// Background, linear `[r, g, b]` or `[r, g, b, a]`.
    pub background: Option<Vec<f32>>,
    /// Transparent background.
    pub transparent: Option<bool>,
    /// Use the scene file's camera with this index.
    pub camera_index: Option<usize>,
    /// Eye position `[x, y, z]`.
    pub camera_position: Option<[f32; 3]>,
    /// Look-at target `[x, y, z]`.
    pub camera_target: Option<[f32; 3]>,
    /// Up axis: `"+Y"`, `"-Z"`, ...
    pub up: Option<String>,
    /// Vertical field of view in degrees.
    pub fov: Option<f32>,
    /// Orthographic projection.
    pub orthographic: Option<bool>,
    /// Orbit azimuth in degrees.
    pub azimuth: Option<f32>,
    /// Orbit elevation in degrees.
    pub elevation: Option<f32>,
    /// Multiplies every light's intensity.
    pub light_scale: Option<f32>,
    /// Global ambient `[r, g, b]`.
    pub ambient: Option<[f32; 3]>,
    /// Tone-map operator (default `pbr-neutral`).
    pub tonemap: Option<Tonemap>,
    /// Exposure in EV.
    pub exposure: Option<f32>,
    /// Largest accepted mean FLIP error (default 0.01).
    pub flip_mean: Option<f32>,
    /// Largest accepted FLIP error at `percentile` (default 0.1).
    pub flip_percentile: Option<f32>,
    /// The percentile `flip_percentile` applies to, 0–100 (default 99).
    pub percentile: Option<f32>,
    /// Exact check: largest accepted channel difference, 0–255.
    pub max_abs_diff: Option<u8>,
    /// Exact check: largest accepted fraction of pixels off by more than `pixel_tolerance`.
    pub max_failing_fraction: Option<f32>,
    /// The channel difference a pixel may have before it counts as failing (default 0).
    pub pixel_tolerance: Option<u8>,
}

macro_rules! merge_fields {
    ($over:expr, $base:expr; $($field:ident),* $(,)?) => {
        Settings { $($field: $over.$field.clone().or_else(|| $base.$field.clone()),)* }
    };
}

impl Settings {
    /// These settings with every key they lack taken from `base` (a preset).
    pub fn over(&self, base: &Settings) -> Settings {
        merge_fields!(self, base;
            name, scene, preset, animation, time, size, shading, phong_mode, wireframe, viewer, shadows,
            shadow_map_size, pcf, msaa, msaa_shading, ssaa, background, transparent, camera_index,
            camera_position, camera_target, up, fov, orthographic, azimuth, elevation,
            light_scale, ambient, tonemap, exposure, flip_mean, flip_percentile, percentile,
            max_abs_diff, max_failing_fraction, pixel_tolerance,
        )
    }

    /// The render options these settings ask for; an error names the bad key.
    pub fn render_options(&self) -> Result<RenderOptions, String> {
        let d = RenderOptions::default();
        let [width, height] = self.size.unwrap_or(DEFAULT_SIZE);
        let background = match self.background.as_deref() {
            None => d.background,
            Some([r, g, b]) => [*r, *g, *b, 1.0],
            Some([r, g, b, a]) => [*r, *g, *b, *a],
            Some(other) => {
                return Err(format!(
                    "background needs 3 or 4 numbers, not {}",
                    other.len()
                ))
            }
        };
        let up = match &self.up {
            None => None,
            Some(text) => Some(
                UpAxis::parse(text)
                    .ok_or_else(|| format!("up = {text:?} is not an axis like \"+Y\" or \"-Z\""))?,
            ),
        };
        let options = RenderOptions {
            width,
            height,
            msaa: self.msaa.unwrap_or(d.msaa),
            msaa_shading: self.msaa_shading.unwrap_or(d.msaa_shading),
            ssaa: self.ssaa.unwrap_or(d.ssaa),
            background,
            transparent: self.transparent.unwrap_or(d.transparent),
            shading: self.shading,
            phong_mode: self.phong_mode,
            wireframe: self.wireframe,
            viewer: self.viewer,
            shadows: self.shadows,
            shadow_map_size: self.shadow_map_size.unwrap_or(d.shadow_map_size),
            pcf: self.pcf.unwrap_or(d.pcf),
            camera: CameraOptions {
                index: self.camera_index,
                position: self.camera_position.map(Vec3::from),
                target: self.camera_target.map(Vec3::from),
                up,
                fov_deg: self.fov,
                orthographic: self.orthographic.unwrap_or(false),
                azimuth_deg: self.azimuth,
                elevation_deg: self.elevation,
            },
            light_scale: self.light_scale.unwrap_or(d.light_scale),
            ambient: self.ambient.map(Vec3::from),
            tonemap: self.tonemap.unwrap_or(d.tonemap),
            exposure: self.exposure.unwrap_or(d.exposure),
            aovs: Vec::new(),
            hdri: None,
            hdri_intensity: d.hdri_intensity,
            time: None,
        };
        options.validate().map_err(|e| e.to_string())?;
        Ok(options)
    }

    /// The thresholds these settings ask for; an error names the bad key.
    pub fn thresholds(&self) -> Result<Thresholds, String> {
        let d = Thresholds::default();
        let t = Thresholds {
            flip_mean: self.flip_mean.unwrap_or(d.flip_mean),
            flip_percentile: self.flip_percentile.unwrap_or(d.flip_percentile),
            percentile: self.percentile.unwrap_or(d.percentile),
            max_abs_diff: self.max_abs_diff,
            max_failing_fraction: self.max_failing_fraction,
            pixel_tolerance: self.pixel_tolerance.unwrap_or(d.pixel_tolerance),
        };
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        if !unit(t.flip_mean) || !unit(t.flip_percentile) {
            return Err("flip_mean and flip_percentile must be between 0 and 1".into());
        }
        if !(0.0..=100.0).contains(&t.percentile) {
            return Err(format!(
                "percentile {} must be between 0 and 100",
                t.percentile
            ));
        }
        if t.max_failing_fraction.is_some_and(|f| !unit(f)) {
            return Err("max_failing_fraction must be between 0 and 1".into());
        }
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_test_overrides_its_preset_key_by_key_and_maps_onto_render_options() {
        let preset = Settings {
            size: Some([64, 32]),
            shading: Some(ShadingModel::Phong),
            flip_mean: Some(0.002),
            ..Settings::default()
        };
        let test = Settings {
            shading: Some(ShadingModel::Gltf),
            camera_position: Some([0.0, 1.0, 5.0]),
            up: Some("+Z".into()),
            background: Some(vec![0.1, 0.2, 0.3]),
            ..Settings::default()
        };
        let merged = test.over(&preset);
        let o = merged.render_options().unwrap();
        assert_eq!((o.width, o.height), (64, 32));
        assert_eq!(o.shading, Some(ShadingModel::Gltf));
        assert_eq!(o.camera.position, Some(Vec3::new(0.0, 1.0, 5.0)));
        assert_eq!(o.camera.up, Some(UpAxis(Vec3::Z)));
        assert_eq!(o.background, [0.1, 0.2, 0.3, 1.0]);
        assert_eq!(o.tonemap, Tonemap::PbrNeutral);
        assert_eq!(merged.thresholds().unwrap().flip_mean, 0.002);

        let bad = Settings {
            msaa: Some(3),
            ..Settings::default()
        };
        assert!(bad.render_options().unwrap_err().contains("msaa"));
        let bad = Settings {
            percentile: Some(150.0),
            ..Settings::default()
        };
        assert!(bad.thresholds().is_err());
    }
}
