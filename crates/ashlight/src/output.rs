//! [`RenderOutput`] and writing it: 8/16-bit sRGB PNG with straight alpha, half/float EXR
//! with scene-linear colour and AOV channels. Files are written to a temporary name and
//! renamed only on success, so a failed write never leaves a partial file.

use crate::camera::ResolvedCamera;
use crate::options::Aov;
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// An auxiliary image: one or more float channels per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct AovImage {
    /// Channels per pixel (1: depth, instance; 3: normal, albedo).
    pub channels: usize,
    /// Row-major samples, top row first.
    pub data: Vec<f32>,
}

/// GPU and CPU timings of a render.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timings {
    /// Per pass: name, GPU milliseconds (when timestamps are supported), CPU record ms.
    pub passes: Vec<(String, Option<f64>, f64)>,
    /// Uploading the scene, milliseconds (0 when the previous render's was used again).
    pub upload_ms: f64,
    /// The scene was the previous render's (equal objects, materials and textures), and its
    /// upload (buffers, textures, mip chains) was used again.
    pub scene_reused: bool,
    /// Compiling the graph, milliseconds.
    pub compile_ms: f64,
    /// Submitting to reading back, milliseconds.
    pub gpu_wait_ms: f64,
}

/// Which images [`crate::Renderer::render`] reads back from the GPU: each costs a copy and
/// a conversion of the whole frame, so a render reads only what its output needs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Readback {
    /// The tone-mapped 8-bit image ([`RenderOutput::ldr8`]): 8-bit PNG output.
    #[default]
    Ldr8,
    /// The tone-mapped 16-bit image ([`RenderOutput::ldr16`]): 16-bit PNG output.
    Ldr16,
    /// The 8-bit image and the linear HDR one ([`RenderOutput::hdr`]): EXR output and
    /// analysis of scene-linear values.
    Hdr,
}

/// A rendered image and what came with it.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Linear HDR RGBA before tone mapping (alpha premultiplied), when read back
    /// ([`Readback::Hdr`]).
    pub hdr: Option<Vec<[f32; 4]>>,
    /// Tone-mapped sRGB RGBA with straight alpha, 8 bits.
    pub ldr8: Option<Vec<[u8; 4]>>,
    /// The same with 16 bits.
    pub ldr16: Option<Vec<[u16; 4]>>,
    /// Auxiliary outputs.
    pub aovs: BTreeMap<&'static str, AovImage>,
    /// The camera used.
    pub camera: ResolvedCamera,
    /// Timings.
    pub timings: Timings,
    /// The frame's compiled render graph in Graphviz DOT: its passes in execution order,
    /// the images between them, their barriers (`ashlight render --graph FILE` writes it;
    /// docs/architecture.md shows one).
    pub frame_graph: String,
}

/// Writes `bytes` produced by `write` to `path` through a temporary file in the same folder.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_owned(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        write(&mut f)?;
        f.flush()?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

impl RenderOutput {
    /// The PNG encoding (8-bit, or 16-bit when [`RenderOutput::ldr16`] is there).
    pub fn encode_png(&self) -> Result<Vec<u8>> {
        let mut bytes = Vec::new();
        let err = |e: png::EncodingError| Error::Image {
            path: "<png>".into(),
            detail: e.to_string(),
        };
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
            // fdeflate's fastest mode: about 3 ms for 1280×720, where the default (Balanced) takes
            // tens; files come out some 5% larger.
            encoder.set_compression(png::Compression::Fastest);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            let sixteen: Vec<u8>;
            let data: &[u8] = if let Some(d) = &self.ldr16 {
                encoder.set_depth(png::BitDepth::Sixteen);
                sixteen = d.iter().flatten().flat_map(|v| v.to_be_bytes()).collect();
                &sixteen
            } else if let Some(d) = &self.ldr8 {
                encoder.set_depth(png::BitDepth::Eight);
                d.as_flattened()
            } else {
                return Err(Error::InvalidOption(
                    "the render kept no 8- or 16-bit image".into(),
                ));
            };
            let mut writer = encoder.write_header().map_err(err)?;
            writer.write_image_data(data).map_err(err)?;
        }
        Ok(bytes)
    }

    /// Writes a PNG (and one PNG or EXR per AOV beside it: `NAME.depth.exr`,
    /// `NAME.normal.png`, ...).
    pub fn write_png(&self, path: &Path) -> Result<()> {
        let bytes = self.encode_png()?;
        write_atomically(path, |f| f.write_all(&bytes))?;
        for (name, aov) in &self.aovs {
            let side = sibling(
                path,
                name,
                if *name == Aov::Depth.name() {
                    "exr"
                } else {
                    "png"
                },
            );
            if *name == Aov::Depth.name() {
                self.write_exr_channels(&side, &[("Z", aov, 0)], true)?;
            } else {
                let bytes = aov_png(self.width, self.height, name, aov)?;
                write_atomically(&side, |f| f.write_all(&bytes))?;
            }
        }
        Ok(())
    }

    /// Writes an OpenEXR file: scene-linear R, G, B, A (half floats, or 32-bit floats with
    /// `float32`) and every AOV as extra channels (`Z`; `N.X`, `N.Y`, `N.Z`; `albedo.R`...;
    /// `instance`).
    pub fn write_exr(&self, path: &Path, float32: bool) -> Result<()> {
        let hdr = self.hdr.as_ref().ok_or_else(|| {
            Error::InvalidOption("the render kept no HDR image (Readback::Hdr)".into())
        })?;
        let colour = AovImage {
            channels: 4,
            data: hdr.as_flattened().to_vec(),
        };
        let mut channels: Vec<(&str, &AovImage, usize)> = vec![
            ("R", &colour, 0),
            ("G", &colour, 1),
            ("B", &colour, 2),
            ("A", &colour, 3),
        ];
        for (name, aov) in &self.aovs {
            let names: &[&str] = match *name {
                "depth" => &["Z"],
                "normal" => &["N.X", "N.Y", "N.Z"],
                "albedo" => &["albedo.R", "albedo.G", "albedo.B"],
                _ => &["instance"],
            };
            for (i, n) in names.iter().enumerate() {
                channels.push((n, aov, i));
            }
        }
        self.write_exr_channels(path, &channels, float32)
    }

    fn write_exr_channels(
        &self,
        path: &Path,
        channels: &[(&str, &AovImage, usize)],
        float32: bool,
    ) -> Result<()> {
        use exr::prelude::*;
        let pixels = (self.width * self.height) as usize;
        let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = channels
            .iter()
            .map(|(name, image, c)| {
                let values = (0..pixels).map(|i| {
                    image
                        .data
                        .get(i * image.channels + c)
                        .copied()
                        .unwrap_or(0.0)
                });
                let samples = if float32 || name.starts_with('Z') || *name == "instance" {
                    FlatSamples::F32(values.collect())
                } else {
                    FlatSamples::F16(values.map(f16::from_f32).collect())
                };
                AnyChannel::new(*name, samples)
            })
            .collect();
        let image = Image::from_channels(
            (self.width as usize, self.height as usize),
            AnyChannels::sort(list),
        );
        let mut buffer = std::io::Cursor::new(Vec::new());
        image
            .write()
            .to_buffered(&mut buffer)
            .map_err(|e| crate::Error::Image {
                path: path.to_owned(),
                detail: e.to_string(),
            })?;
        write_atomically(path, |f| f.write_all(buffer.get_ref()))
    }
}

/// `dir/stem.NAME.ext` beside `path`.
pub fn sibling(path: &Path, name: &str, ext: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}.{name}.{ext}"))
}

/// An 8-bit PNG of a normal (0.5·n + 0.5), albedo (sRGB) or instance (16-bit grey) AOV.
fn aov_png(width: u32, height: u32, name: &str, aov: &AovImage) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let err = |e: png::EncodingError| Error::Image {
        path: format!("<{name} png>").into(),
        detail: e.to_string(),
    };
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        // fdeflate's fastest mode: about 3 ms for 1280×720, where the default (Balanced) takes
        // tens; files come out some 5% larger.
        encoder.set_compression(png::Compression::Fastest);
        let data: Vec<u8> = if aov.channels == 1 {
            encoder.set_color(png::ColorType::Grayscale);
            encoder.set_depth(png::BitDepth::Sixteen);
            aov.data
                .iter()
                .flat_map(|v| (v.clamp(0.0, 65535.0) as u16).to_be_bytes())
                .collect()
        } else {
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            aov.data
                .iter()
                .map(|v| {
                    let x = if name == "normal" {
                        v * 0.5 + 0.5
                    } else {
                        ashlight_scene::srgb::linear_to_srgb(*v)
                    };
                    (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
                })
                .collect()
        };
        let mut writer = encoder.write_header().map_err(err)?;
        writer.write_image_data(&data).map_err(err)?;
    }
    Ok(bytes)
}
