//! [`EnvironmentParams`]: the sizes and sample counts of the environment maps.

use super::error::TextureError;
use super::hash::Fnv128;
use ashlight_device::ImageDesc;

/// Sizes and sample counts of the environment maps; all of them are part of the cache key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EnvironmentParams {
    /// Face size of the environment cube (it gets a full mip chain).
    pub cube_size: u32,
    /// Face size of the diffuse irradiance cube.
    pub irradiance_size: u32,
    /// Cosine-distributed samples per irradiance texel.
    pub irradiance_samples: u32,
    /// Face size of level 0 of the prefiltered specular cube.
    pub prefiltered_size: u32,
    /// Levels of the prefiltered cube: level `k` is roughness `k / (levels − 1)`.
    pub prefiltered_levels: u32,
    /// GGX samples per prefiltered texel.
    pub prefilter_samples: u32,
    /// Width and height of the BRDF lookup table.
    pub brdf_lut_size: u32,
    /// GGX samples per lookup-table texel.
    pub brdf_samples: u32,
}

impl Default for EnvironmentParams {
    /// Render quality: a 512² cube, 32² irradiance, 128² prefiltered with 6 roughness levels,
    /// a 128² lookup table.
    fn default() -> Self {
        Self {
            cube_size: 512,
            irradiance_size: 32,
            irradiance_samples: 512,
            prefiltered_size: 128,
            prefiltered_levels: 6,
            prefilter_samples: 256,
            brdf_lut_size: 128,
            brdf_samples: 1024,
        }
    }
}

/// The largest face or table size accepted.
pub const MAX_ENVIRONMENT_SIZE: u32 = 4096;

impl EnvironmentParams {
    /// Small maps for tests: 64² cube, 16² irradiance, 32² prefiltered with 5 levels, 32²
    /// lookup table, few samples.
    pub fn small() -> Self {
        Self {
            cube_size: 64,
            irradiance_size: 16,
            irradiance_samples: 128,
            prefiltered_size: 32,
            prefiltered_levels: 5,
            prefilter_samples: 64,
            brdf_lut_size: 32,
            brdf_samples: 256,
        }
    }

    /// The roughness prefiltered level `level` is made for.
    pub fn roughness_of_level(&self, level: u32) -> f32 {
        if self.prefiltered_levels <= 1 {
            0.0
        } else {
            level as f32 / (self.prefiltered_levels - 1) as f32
        }
    }

    /// Mip levels of the environment cube (a full chain).
    pub fn cube_levels(&self) -> u32 {
        ImageDesc::full_mip_chain(self.cube_size, self.cube_size)
    }

    /// Checks sizes, level count and sample counts.
    pub fn validate(&self) -> Result<(), TextureError> {
        let bad = |detail: String| TextureError::BadEnvironment {
            name: "parameters".into(),
            detail,
        };
        for (what, v) in [
            ("cube_size", self.cube_size),
            ("irradiance_size", self.irradiance_size),
            ("prefiltered_size", self.prefiltered_size),
            ("brdf_lut_size", self.brdf_lut_size),
        ] {
            if v == 0 || v > MAX_ENVIRONMENT_SIZE {
                return Err(bad(format!(
                    "{what} = {v} is not in 1..={MAX_ENVIRONMENT_SIZE}"
                )));
            }
        }
        for (what, v) in [
            ("irradiance_samples", self.irradiance_samples),
            ("prefilter_samples", self.prefilter_samples),
            ("brdf_samples", self.brdf_samples),
        ] {
            if v == 0 || v > 1 << 16 {
                return Err(bad(format!("{what} = {v} is not in 1..=65536")));
            }
        }
        let chain = ImageDesc::full_mip_chain(self.prefiltered_size, self.prefiltered_size);
        if self.prefiltered_levels == 0 || self.prefiltered_levels > chain {
            return Err(bad(format!(
                "prefiltered_levels = {} is not in 1..={chain} for {}²",
                self.prefiltered_levels, self.prefiltered_size
            )));
        }
        Ok(())
    }

    /// Feeds every parameter to a cache-key hash.
    pub(crate) fn hash_into(&self, h: &mut Fnv128) {
        for v in [
            self.cube_size,
            self.irradiance_size,
            self.irradiance_samples,
            self.prefiltered_size,
            self.prefiltered_levels,
            self.prefilter_samples,
            self.brdf_lut_size,
            self.brdf_samples,
        ] {
            h.write_u32(v);
        }
    }
}
