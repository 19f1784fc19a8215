//! [`Rgba8Image`]: the 8-bit sRGB images the suite compares — from a render, from a golden
//! PNG (any bit depth or colour type, normalised to RGBA8), to PNG bytes.

use super::SuiteError;
use ashlight::RenderOutput;
use std::path::Path;

/// An 8-bit RGBA image (straight alpha, sRGB), row-major, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgba8Image {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub pixels: Vec<u8>,
}

fn png_error(path: &Path, e: impl std::fmt::Display) -> SuiteError {
    SuiteError::Image {
        path: path.to_owned(),
        detail: e.to_string(),
    }
}

impl Rgba8Image {
    /// The 8-bit image of a render (the 16-bit one rounded to 8 bits when that is all there
    /// is).
    pub fn from_output(out: &RenderOutput) -> Self {
        let pixels = match (&out.ldr8, &out.ldr16) {
            (Some(p), _) => p.iter().flatten().copied().collect(),
            (None, Some(p)) => p
                .iter()
                .flatten()
                .map(|v| ((*v as u32 * 255 + 32767) / 65535) as u8)
                .collect(),
            (None, None) => vec![0; out.width as usize * out.height as usize * 4],
        };
        Self {
            width: out.width,
            height: out.height,
            pixels,
        }
    }

    /// Decodes a PNG; `path` is only used in error messages.
    pub fn decode_png(bytes: &[u8], path: &Path) -> Result<Self, SuiteError> {
        if !bytes.starts_with(b"\x89PNG") {
            return Err(png_error(path, "not a PNG file"));
        }
        let limits = ashlight::scene::image_decode::DecodeLimits {
            max_dimension: 1 << 14,
            max_bytes: 1 << 30,
        };
        let image = ashlight::scene::image_decode::decode_rgba8(bytes, limits)
            .map_err(|e| png_error(path, e))?;
        Ok(Self {
            width: image.width,
            height: image.height,
            pixels: image.pixels,
        })
    }

    /// Reads and decodes a PNG file.
    pub fn read_png(path: &Path) -> Result<Self, SuiteError> {
        let bytes = std::fs::read(path).map_err(SuiteError::io(path))?;
        Self::decode_png(&bytes, path)
    }

    /// The RGB bytes (alpha dropped), for FLIP.
    pub fn rgb(&self) -> Vec<u8> {
        self.pixels
            .chunks_exact(4)
            .flat_map(|c| [c[0], c[1], c[2]])
            .collect()
    }
}

/// Encodes RGB8 pixels (`width * height * 3` bytes) as a PNG, e.g. a FLIP heat map.
pub fn encode_rgb_png(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, SuiteError> {
    let mut bytes = Vec::new();
    let err = |e: png::EncodingError| png_error(Path::new("<png>"), e);
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        // fdeflate: a few milliseconds for 1280×720 where the default takes tens.
        encoder.set_compression(png::Compression::Fast);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(err)?;
        writer.write_image_data(rgb).map_err(err)?;
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rgb_pngs_decode_to_opaque_rgba() {
        let rgb = [10u8, 20, 30, 40, 50, 60];
        let bytes = encode_rgb_png(2, 1, &rgb).unwrap();
        let image = Rgba8Image::decode_png(&bytes, Path::new("x.png")).unwrap();
        assert_eq!((image.width, image.height), (2, 1));
        assert_eq!(image.pixels, vec![10, 20, 30, 255, 40, 50, 60, 255]);
        assert_eq!(image.rgb(), rgb.to_vec());
        assert!(Rgba8Image::decode_png(b"not a png", Path::new("x.png")).is_err());
    }
}
