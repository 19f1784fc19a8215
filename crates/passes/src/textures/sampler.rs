//! glTF sampler state → Vulkan sampler state (docs/textures.md §7).
//!
//! | glTF | Vulkan |
//! |---|---|
//! | magFilter 9728 NEAREST / 9729 LINEAR | `magFilter` NEAREST / LINEAR |
//! | minFilter 9728 / 9729 (no mipmapping) | `minFilter` NEAREST / LINEAR; the texture gets one level |
//! | minFilter 9984 / 9985 (…_MIPMAP_NEAREST) | `mipmapMode` NEAREST |
//! | minFilter 9986 / 9987 (…_MIPMAP_LINEAR, trilinear) | `mipmapMode` LINEAR |
//! | wrap 10497 / 33071 / 33648 | REPEAT / CLAMP_TO_EDGE / MIRRORED_REPEAT |
//! | no sampler | trilinear, REPEAT |
//!
//! Anisotropic filtering is requested for linear minification with mipmaps, up to the
//! device's `maxSamplerAnisotropy` (none when the device lacks `samplerAnisotropy`).

use ash::vk;
use ashlight_device::SamplerDesc;
use ashlight_scene::{Filter, MipmapFilter, Sampler, Wrap};

/// The anisotropy asked for when the device offers it (clamped to its maximum).
pub const MAX_ANISOTROPY: f32 = 16.0;

fn filter(f: Filter) -> vk::Filter {
    match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    }
}

fn address_mode(w: Wrap) -> vk::SamplerAddressMode {
    match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
        Wrap::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
    }
}

/// Whether a texture sampled with `sampler` needs a mip chain (glTF `NEAREST`/`LINEAR`
/// minification samples level 0 only, so such textures are uploaded with one level).
pub fn uses_mipmaps(sampler: &Sampler) -> bool {
    sampler.mipmap_filter != MipmapFilter::None
}

/// The Vulkan sampler state for a glTF sampler. `device_max_anisotropy` is
/// `ctx.capabilities().max_anisotropy` (`None`: the device has no anisotropic filtering).
pub fn sampler_desc(sampler: &Sampler, device_max_anisotropy: Option<f32>) -> SamplerDesc {
    let mipmap_mode = match sampler.mipmap_filter {
        MipmapFilter::Linear => vk::SamplerMipmapMode::LINEAR,
        MipmapFilter::Nearest | MipmapFilter::None => vk::SamplerMipmapMode::NEAREST,
    };
    let anisotropic = sampler.min_filter == Filter::Linear && uses_mipmaps(sampler);
    SamplerDesc {
        mag_filter: filter(sampler.mag_filter),
        min_filter: filter(sampler.min_filter),
        mipmap_mode,
        address_mode: [
            address_mode(sampler.wrap_s),
            address_mode(sampler.wrap_t),
            vk::SamplerAddressMode::REPEAT,
        ],
        max_anisotropy: device_max_anisotropy
            .filter(|&max| anisotropic && max > 1.0)
            .map(|max| max.min(MAX_ANISOTROPY)),
        ..SamplerDesc::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gltf(mag: u32, min: u32, wrap_s: u32, wrap_t: u32) -> Sampler {
        // The decoding of ashlight-scene's importer, written out with the glTF codes.
        let f = |c| {
            if c == 9728 {
                Filter::Nearest
            } else {
                Filter::Linear
            }
        };
        let (min_filter, mipmap_filter) = match min {
            9728 => (Filter::Nearest, MipmapFilter::None),
            9729 => (Filter::Linear, MipmapFilter::None),
            9984 => (Filter::Nearest, MipmapFilter::Nearest),
            9985 => (Filter::Linear, MipmapFilter::Nearest),
            9986 => (Filter::Nearest, MipmapFilter::Linear),
            _ => (Filter::Linear, MipmapFilter::Linear),
        };
        let w = |c| match c {
            33071 => Wrap::ClampToEdge,
            33648 => Wrap::MirroredRepeat,
            _ => Wrap::Repeat,
        };
        Sampler {
            mag_filter: f(mag),
            min_filter,
            mipmap_filter,
            wrap_s: w(wrap_s),
            wrap_t: w(wrap_t),
        }
    }

    #[test]
    fn the_default_sampler_is_trilinear_repeat_with_anisotropy_when_offered() {
        let d = sampler_desc(&Sampler::default(), Some(16.0));
        assert_eq!(d.mag_filter, vk::Filter::LINEAR);
        assert_eq!(d.min_filter, vk::Filter::LINEAR);
        assert_eq!(d.mipmap_mode, vk::SamplerMipmapMode::LINEAR);
        assert_eq!(d.address_mode[0], vk::SamplerAddressMode::REPEAT);
        assert_eq!(d.address_mode[1], vk::SamplerAddressMode::REPEAT);
        assert_eq!(d.max_anisotropy, Some(16.0));
        assert_eq!(sampler_desc(&Sampler::default(), None).max_anisotropy, None);
        assert_eq!(
            sampler_desc(&Sampler::default(), Some(4.0)).max_anisotropy,
            Some(4.0)
        );
        assert_eq!(
            sampler_desc(&Sampler::default(), Some(1.0)).max_anisotropy,
            None
        );
        assert!(uses_mipmaps(&Sampler::default()));
    }

    #[test]
    fn every_gltf_filter_and_wrap_code_maps_to_its_vulkan_enum() {
        use vk::Filter as F;
        use vk::SamplerMipmapMode as M;
        for (min, want_min, want_mip, mips, aniso) in [
            (9728, F::NEAREST, M::NEAREST, false, false),
            (9729, F::LINEAR, M::NEAREST, false, false),
            (9984, F::NEAREST, M::NEAREST, true, false),
            (9985, F::LINEAR, M::NEAREST, true, true),
            (9986, F::NEAREST, M::LINEAR, true, false),
            (9987, F::LINEAR, M::LINEAR, true, true),
        ] {
            for (mag, want_mag) in [(9728, F::NEAREST), (9729, F::LINEAR)] {
                let s = gltf(mag, min, 10497, 10497);
                let d = sampler_desc(&s, Some(8.0));
                assert_eq!(d.mag_filter, want_mag, "mag {mag}");
                assert_eq!(d.min_filter, want_min, "min {min}");
                assert_eq!(d.mipmap_mode, want_mip, "min {min}");
                assert_eq!(uses_mipmaps(&s), mips, "min {min}");
                assert_eq!(d.max_anisotropy.is_some(), aniso, "min {min}");
            }
        }
        use vk::SamplerAddressMode as A;
        for (code, want) in [
            (10497, A::REPEAT),
            (33071, A::CLAMP_TO_EDGE),
            (33648, A::MIRRORED_REPEAT),
        ] {
            let d = sampler_desc(&gltf(9729, 9987, code, 10497), None);
            assert_eq!(d.address_mode[0], want, "wrapS {code}");
            assert_eq!(d.address_mode[1], A::REPEAT);
            let d = sampler_desc(&gltf(9729, 9987, 10497, code), None);
            assert_eq!(d.address_mode[1], want, "wrapT {code}");
        }
    }
}
