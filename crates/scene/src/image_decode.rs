//! Decoding images to RGBA8, within size limits: PNG by the `png` crate straight into RGBA
//! (its transformations expand palettes, low bit depths and transparency and add an opaque
//! alpha while rows are unfiltered, so no second pass converts the pixels), other formats
//! (JPEG) by the `image` crate.

use std::io::Cursor;

/// The first bytes of every PNG file.
const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

/// How large an image may be.
#[derive(Clone, Copy, Debug)]
pub struct DecodeLimits {
    /// The most pixels along either side.
    pub max_dimension: u32,
    /// The most bytes the decoder may allocate.
    pub max_bytes: u64,
}

/// A decoded image: `width × height` RGBA8 pixels, rows top first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgba8 {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Tightly packed RGBA8 pixels.
    pub pixels: Vec<u8>,
}

/// Decodes a PNG or JPEG image to RGBA8; the error says why not.
pub fn decode_rgba8(bytes: &[u8], limits: DecodeLimits) -> Result<Rgba8, String> {
    if bytes.starts_with(PNG_SIGNATURE) {
        decode_png(bytes, limits)
    } else {
        decode_other(bytes, limits)
    }
}

/// A 16-bit channel as 8 bits, rounded to nearest (as the `image` crate converts).
fn to_8_bits(hi: u8, lo: u8) -> u8 {
    ((u16::from_be_bytes([hi, lo]) as u32 + 128) / 257) as u8
}

fn decode_png(bytes: &[u8], limits: DecodeLimits) -> Result<Rgba8, String> {
    let max_bytes = usize::try_from(limits.max_bytes).unwrap_or(usize::MAX);
    let mut decoder =
        png::Decoder::new_with_limits(Cursor::new(bytes), png::Limits { bytes: max_bytes });
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::ALPHA);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let (width, height) = reader.info().size();
    if width > limits.max_dimension || height > limits.max_dimension {
        return Err(format!(
            "{width}x{height} exceeds the limit of {} pixels a side",
            limits.max_dimension
        ));
    }
    let size = reader
        .output_buffer_size()
        .filter(|&s| s <= max_bytes)
        .ok_or_else(|| format!("{width}x{height} needs more than {max_bytes} bytes"))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    buf.truncate(info.buffer_size());
    let pixels = match (info.color_type, info.bit_depth) {
        (png::ColorType::Rgba, png::BitDepth::Eight) => buf,
        (png::ColorType::GrayscaleAlpha, png::BitDepth::Eight) => buf
            .chunks_exact(2)
            .flat_map(|c| [c[0], c[0], c[0], c[1]])
            .collect(),
        (png::ColorType::Rgba, png::BitDepth::Sixteen) => {
            buf.chunks_exact(2).map(|c| to_8_bits(c[0], c[1])).collect()
        }
        (png::ColorType::GrayscaleAlpha, png::BitDepth::Sixteen) => buf
            .chunks_exact(4)
            .flat_map(|c| {
                let (g, a) = (to_8_bits(c[0], c[1]), to_8_bits(c[2], c[3]));
                [g, g, g, a]
            })
            .collect(),
        (color, depth) => return Err(format!("unexpected decoded layout {color:?} {depth:?}")),
    };
    Ok(Rgba8 {
        width: info.width,
        height: info.height,
        pixels,
    })
}

fn decode_other(bytes: &[u8], limits: DecodeLimits) -> Result<Rgba8, String> {
    let mut image_limits = image::Limits::default();
    image_limits.max_image_width = Some(limits.max_dimension);
    image_limits.max_image_height = Some(limits.max_dimension);
    image_limits.max_alloc = Some(limits.max_bytes);
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    if reader.format().is_none() {
        return Err("not a PNG, JPEG or WebP image".into());
    }
    reader.limits(image_limits);
    let rgba = reader.decode().map_err(|e| e.to_string())?.into_rgba8();
    Ok(Rgba8 {
        width: rgba.width(),
        height: rgba.height(),
        pixels: rgba.into_raw(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: DecodeLimits = DecodeLimits {
        max_dimension: 1 << 14,
        max_bytes: 1 << 30,
    };

    fn encode(
        width: u32,
        height: u32,
        color: png::ColorType,
        depth: png::BitDepth,
        data: &[u8],
        palette: Option<(Vec<u8>, Vec<u8>)>,
    ) -> Vec<u8> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(color);
        encoder.set_depth(depth);
        if let Some((colours, alphas)) = palette {
            encoder.set_palette(colours);
            encoder.set_trns(alphas);
        }
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(data).unwrap();
        drop(writer);
        out
    }

    /// What the `image` crate makes of the same bytes (the reference for every layout).
    fn by_image_crate(bytes: &[u8]) -> Rgba8 {
        let rgba = image::load_from_memory(bytes).unwrap().into_rgba8();
        Rgba8 {
            width: rgba.width(),
            height: rgba.height(),
            pixels: rgba.into_raw(),
        }
    }

    #[test]
    fn every_png_layout_decodes_as_the_image_crate_decodes_it() {
        use png::{BitDepth, ColorType};
        let ramp = |n: usize| -> Vec<u8> { (0..n).map(|i| (i * 37 % 256) as u8).collect() };
        let cases = [
            (ColorType::Rgb, BitDepth::Eight, 3),
            (ColorType::Rgba, BitDepth::Eight, 4),
            (ColorType::Grayscale, BitDepth::Eight, 1),
            (ColorType::GrayscaleAlpha, BitDepth::Eight, 2),
            (ColorType::Rgb, BitDepth::Sixteen, 6),
            (ColorType::Rgba, BitDepth::Sixteen, 8),
            (ColorType::Grayscale, BitDepth::Sixteen, 2),
            (ColorType::GrayscaleAlpha, BitDepth::Sixteen, 4),
        ];
        for (color, depth, bytes_per_pixel) in cases {
            let png = encode(5, 3, color, depth, &ramp(5 * 3 * bytes_per_pixel), None);
            let decoded = decode_rgba8(&png, LIMITS).unwrap();
            assert_eq!(decoded, by_image_crate(&png), "{color:?} {depth:?}");
            assert_eq!(decoded.pixels.len(), 5 * 3 * 4);
        }
        // A palette with a transparent entry.
        let palette = (
            vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9],
            vec![255, 128, 0],
        );
        let indices = [0u8, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2];
        let png = encode(
            5,
            3,
            ColorType::Indexed,
            BitDepth::Eight,
            &indices,
            Some(palette),
        );
        let decoded = decode_rgba8(&png, LIMITS).unwrap();
        assert_eq!(decoded, by_image_crate(&png));
        assert_eq!(&decoded.pixels[..8], &[255, 0, 0, 255, 0, 255, 0, 128]);
    }

    /// Thousands of corrupted copies of a valid PNG (bytes flipped, cut, duplicated, by a
    /// fixed-seed generator): each decodes to a whole image or to an error, never a panic.
    #[test]
    fn mutated_pngs_decode_or_fail_cleanly() {
        let valid = encode(
            7,
            5,
            png::ColorType::Rgba,
            png::BitDepth::Eight,
            &(0..7 * 5 * 4)
                .map(|i| (i * 13 % 256) as u8)
                .collect::<Vec<_>>(),
            None,
        );
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let (mut decoded, mut refused) = (0, 0);
        for _ in 0..3000 {
            let mut bytes = valid.clone();
            for _ in 0..1 + next() % 4 {
                let at = (next() as usize) % bytes.len();
                match next() % 3 {
                    0 => bytes[at] ^= 1 << (next() % 8),
                    1 => bytes.truncate(at.max(8)),
                    _ => {
                        let copy = bytes[at..].to_vec();
                        bytes.extend_from_slice(&copy[..copy.len().min(16)]);
                    }
                }
            }
            match decode_rgba8(&bytes, LIMITS) {
                Ok(image) => {
                    assert_eq!(
                        image.pixels.len(),
                        (image.width * image.height * 4) as usize
                    );
                    decoded += 1;
                }
                Err(reason) => {
                    assert!(!reason.is_empty());
                    refused += 1;
                }
            }
        }
        assert!(refused > 1000, "{decoded} decoded, {refused} refused");
    }

    #[test]
    fn oversized_and_corrupt_pngs_are_refused() {
        let png = encode(
            64,
            2,
            png::ColorType::Rgb,
            png::BitDepth::Eight,
            &[7; 64 * 2 * 3],
            None,
        );
        let small = DecodeLimits {
            max_dimension: 32,
            ..LIMITS
        };
        assert!(decode_rgba8(&png, small).unwrap_err().contains("64x2"));
        let tight = DecodeLimits {
            max_bytes: 100,
            ..LIMITS
        };
        assert!(decode_rgba8(&png, tight).is_err());
        assert!(decode_rgba8(&png[..png.len() - 20], LIMITS).is_err());
        assert!(decode_rgba8(b"\x89PNG\r\n\x1a\nnot really", LIMITS).is_err());
        assert!(decode_rgba8(b"GIF89a....", LIMITS).is_err());
        assert_eq!(
            decode_rgba8(b"????", LIMITS).unwrap_err(),
            "not a PNG, JPEG or WebP image"
        );
    }
}
