//! Equirectangular environments: Radiance `.hdr` loading (the `image` crate), the direction ↔
//! texture-coordinate convention and a CPU bilinear lookup that filters the way Vulkan does.
//!
//! Convention (docs/textures.md §6, y-up world): `u = atan2(d_x, −d_z)/2π + ½`, `v = acos(d_y)/π`
//! — the top row is up, the image centre looks along −z, `u` grows towards +x.

use super::error::TextureError;
use super::hash::Fnv128;
use glam::{Vec2, Vec3};
use std::path::Path;

/// The texture coordinates of the equirectangular texel a direction looks up.
pub fn direction_to_equirect_uv(d: Vec3) -> Vec2 {
    let d = d.normalize();
    Vec2::new(
        d.x.atan2(-d.z) / std::f32::consts::TAU + 0.5,
        d.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
    )
}

/// A linear-light RGBA float equirectangular image, top row first, and a hash of where it
/// came from (the file's bytes, or the texels) that keys the environment cache.
#[derive(Clone, Debug)]
pub struct EquirectImage {
    name: String,
    width: u32,
    height: u32,
    rgba: Vec<f32>,
    content_hash: u128,
}

impl EquirectImage {
    /// Loads a Radiance `.hdr` file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, TextureError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| TextureError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_hdr_bytes(&bytes, &path.display().to_string())
    }

    /// Decodes a Radiance `.hdr` file held in memory (`name` is for messages).
    pub fn from_hdr_bytes(bytes: &[u8], name: &str) -> Result<Self, TextureError> {
        let image = image::load_from_memory_with_format(bytes, image::ImageFormat::Hdr)
            .map_err(|e| TextureError::BadEnvironment {
                name: name.to_owned(),
                detail: format!("not a readable Radiance .hdr file: {e}"),
            })?
            .into_rgba32f();
        let (width, height) = image.dimensions();
        let mut out = Self::from_rgba_f32(width, height, image.into_raw(), name)?;
        out.content_hash = Fnv128::default().write(b"hdr").write(bytes).finish();
        Ok(out)
    }

    /// An image from `width × height × 4` linear floats (RGBA, top row first). Non-finite
    /// and negative values become 0.
    pub fn from_rgba_f32(
        width: u32,
        height: u32,
        mut rgba: Vec<f32>,
        name: &str,
    ) -> Result<Self, TextureError> {
        if width == 0 || height == 0 || rgba.len() as u64 != width as u64 * height as u64 * 4 {
            return Err(TextureError::BadEnvironment {
                name: name.to_owned(),
                detail: format!(
                    "{width}x{height} RGBA needs {} floats, got {}",
                    width as u64 * height as u64 * 4,
                    rgba.len()
                ),
            });
        }
        for v in &mut rgba {
            if !v.is_finite() || *v < 0.0 {
                *v = 0.0;
            }
        }
        let mut hash = Fnv128::default();
        hash.write(b"rgba32f").write_u32(width).write_u32(height);
        hash.write(bytemuck::cast_slice(&rgba));
        Ok(Self {
            name: name.to_owned(),
            width,
            height,
            rgba,
            content_hash: hash.finish(),
        })
    }

    /// The name given at load time (file path).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The texels, RGBA, top row first.
    pub fn rgba(&self) -> &[f32] {
        &self.rgba
    }

    /// The hash of the source (file bytes or texels) that keys the cache.
    pub fn content_hash(&self) -> u128 {
        self.content_hash
    }

    /// Texel `(x, y)` with `x` wrapping around and `y` clamped.
    pub fn texel(&self, x: i64, y: i64) -> [f32; 4] {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        let i = (y * self.width as usize + x) * 4;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// Bilinear lookup at `uv` as Vulkan filters (docs/textures.md §3): `REPEAT` in u,
    /// `CLAMP_TO_EDGE` in v — the sampler the equirect → cube pass uses.
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        let u = uv.x * self.width as f32 - 0.5;
        let v = uv.y * self.height as f32 - 0.5;
        let (x0, y0) = (u.floor(), v.floor());
        let (a, b) = (u - x0, v - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let t = |x, y| Vec3::from_slice(&self.texel(x, y)[..3]);
        let top = t(x0, y0).lerp(t(x0 + 1, y0), a);
        let bottom = t(x0, y0 + 1).lerp(t(x0 + 1, y0 + 1), a);
        top.lerp(bottom, b)
    }

    /// The environment's radiance in direction `d` (bilinear, as [`Self::sample`]).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.sample(direction_to_equirect_uv(d))
    }

    /// The smallest and largest colour channel of the four texels a lookup at `uv` blends
    /// (error bounds for comparisons with filtered GPU lookups).
    pub fn footprint_range(&self, uv: Vec2) -> (f32, f32) {
        let u = (uv.x * self.width as f32 - 0.5).floor() as i64;
        let v = (uv.y * self.height as f32 - 0.5).floor() as i64;
        [(0, 0), (1, 0), (0, 1), (1, 1)]
            .iter()
            .flat_map(|(dx, dy)| self.texel(u + dx, v + dy)[..3].to_vec())
            .fold((f32::MAX, 0.0f32), |(lo, hi), c| (lo.min(c), hi.max(c)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spec_directions_map_to_their_uv() {
        let uv = direction_to_equirect_uv(Vec3::new(0.0, 0.0, -1.0));
        assert!((uv - Vec2::new(0.5, 0.5)).length() < 1e-6);
        let uv = direction_to_equirect_uv(Vec3::new(1.0, 0.0, 0.0));
        assert!((uv - Vec2::new(0.75, 0.5)).length() < 1e-6);
        assert!(direction_to_equirect_uv(Vec3::Y).y.abs() < 1e-6);
    }

    #[test]
    fn bad_bytes_are_a_typed_error() {
        let e = EquirectImage::from_hdr_bytes(b"#?RADIANCE\nnonsense", "bad.hdr").unwrap_err();
        assert!(matches!(e, TextureError::BadEnvironment { .. }), "{e}");
        let e = EquirectImage::from_rgba_f32(2, 1, vec![0.0; 7], "short").unwrap_err();
        assert!(matches!(e, TextureError::BadEnvironment { .. }), "{e}");
        let e = EquirectImage::load("/nonexistent/env.hdr").unwrap_err();
        assert!(matches!(e, TextureError::Io { .. }), "{e}");
    }

    #[test]
    fn bilinear_lookup_wraps_in_u_and_clamps_in_v() {
        let rgba = [10.0, 20.0, 30.0, 40.0]
            .iter()
            .flat_map(|&v| [v, v, v, 1.0])
            .collect();
        let img = EquirectImage::from_rgba_f32(4, 1, rgba, "row").unwrap();
        // docs/textures.md §3 table, REPEAT column.
        for (s, want) in [(0.0, 25.0), (0.125, 10.0), (0.3, 17.0), (1.0, 25.0)] {
            let got = img.sample(Vec2::new(s, 0.5)).x;
            assert!((got - want).abs() < 1e-4, "s = {s}: {got}");
        }
        assert!((img.sample(Vec2::new(0.125, -3.0)).x - 10.0).abs() < 1e-4);
    }
}
