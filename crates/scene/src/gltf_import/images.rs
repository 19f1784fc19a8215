//! Fetching and decoding glTF images (PNG, JPEG) with size limits, in parallel.

use std::borrow::Cow;
use std::io::Cursor;
use std::sync::Arc;

use rayon::prelude::*;

use super::Ctx;
use crate::error::SceneError;
use crate::model::ImageData;

/// Decodes every image of `doc` to RGBA8.
pub(crate) fn load_images(
    doc: &gltf::Document,
    buffers: &[Cow<'_, [u8]>],
    ctx: &Ctx,
) -> Result<Vec<Arc<ImageData>>, SceneError> {
    // Fetch the encoded bytes (cheap: views borrow, files are read) ...
    let mut encoded: Vec<(usize, Option<String>, Cow<'_, [u8]>)> = Vec::new();
    for image in doc.images() {
        let index = image.index();
        let missing = |reason: String| SceneError::MissingImage {
            file: ctx.file.clone(),
            image: index,
            reason,
        };
        let (name, bytes) = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let data = buffers
                    .get(view.buffer().index())
                    .map_or(&[][..], |b| b.as_ref());
                let start = view.offset();
                let end = start.saturating_add(view.length());
                let bytes = data.get(start..end).ok_or_else(|| {
                    missing(format!(
                        "bufferView {} (bytes {start}..{end}) overruns buffer {} of {} bytes",
                        view.index(),
                        view.buffer().index(),
                        data.len()
                    ))
                })?;
                (image.name().map(str::to_owned), Cow::Borrowed(bytes))
            }
            gltf::image::Source::Uri { uri, .. } => {
                let bytes = super::uri::read_uri(uri, ctx.base_dir.as_deref()).map_err(missing)?;
                let name = image.name().map(str::to_owned).or_else(|| {
                    (!uri.starts_with("data:")).then(|| super::uri::percent_decode(uri))
                });
                (name, Cow::Owned(bytes))
            }
        };
        encoded.push((index, name, bytes));
    }
    // ... then decode, in parallel when there are several.
    let decode = |(index, name, bytes): &(usize, Option<String>, Cow<'_, [u8]>)| {
        decode_one(*index, name.clone(), bytes, ctx).map(Arc::new)
    };
    if ctx.options.parallel_images && encoded.len() > 1 {
        encoded.par_iter().map(decode).collect()
    } else {
        encoded.iter().map(decode).collect()
    }
}

fn decode_one(
    index: usize,
    name: Option<String>,
    bytes: &[u8],
    ctx: &Ctx,
) -> Result<ImageData, SceneError> {
    let fail = |reason: String| SceneError::ImageDecode {
        file: ctx.file.clone(),
        image: index,
        reason,
    };
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(ctx.options.max_image_dimension);
    limits.max_image_height = Some(ctx.options.max_image_dimension);
    limits.max_alloc = Some(ctx.options.max_image_bytes);
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail(e.to_string()))?;
    if reader.format().is_none() {
        return Err(fail("not a PNG or JPEG image".into()));
    }
    reader.limits(limits);
    let img = reader.decode().map_err(|e| fail(e.to_string()))?;
    let rgba = img.into_rgba8();
    Ok(ImageData {
        name,
        width: rgba.width(),
        height: rgba.height(),
        pixels: rgba.into_raw(),
    })
}
