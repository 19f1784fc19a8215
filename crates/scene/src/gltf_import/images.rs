//! Fetching and decoding glTF images (PNG, JPEG) with size limits, in parallel.

use std::borrow::Cow;
use std::sync::Arc;

use rayon::prelude::*;

use super::Ctx;
use crate::error::SceneError;
use crate::image_decode::{decode_rgba8, DecodeLimits};
use crate::model::ImageData;

/// Decodes every image of `doc` to RGBA8: each is fetched (a buffer view borrowed, a file
/// read) and decoded on its own worker when there are several.
pub(crate) fn load_images(
    doc: &gltf::Document,
    buffers: &[Cow<'_, [u8]>],
    ctx: &Ctx,
) -> Result<Vec<Arc<ImageData>>, SceneError> {
    let load = |image: gltf::Image<'_>| {
        let (name, bytes) = fetch(&image, buffers, ctx)?;
        decode_one(image.index(), name, &bytes, ctx).map(Arc::new)
    };
    let images: Vec<gltf::Image<'_>> = doc.images().collect();
    if ctx.options.parallel_images && images.len() > 1 {
        images.into_par_iter().map(load).collect()
    } else {
        images.into_iter().map(load).collect()
    }
}

/// An image's name and encoded bytes: borrowed from its buffer view, or read from its URI.
fn fetch<'b>(
    image: &gltf::Image<'_>,
    buffers: &'b [Cow<'_, [u8]>],
    ctx: &Ctx,
) -> Result<(Option<String>, Cow<'b, [u8]>), SceneError> {
    let index = image.index();
    let missing = |reason: String| SceneError::MissingImage {
        file: ctx.file.clone(),
        image: index,
        reason,
    };
    match image.source() {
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
            Ok((image.name().map(str::to_owned), Cow::Borrowed(bytes)))
        }
        gltf::image::Source::Uri { uri, .. } => {
            let bytes = super::uri::read_uri(uri, ctx.uri_base()).map_err(missing)?;
            let name = image
                .name()
                .map(str::to_owned)
                .or_else(|| (!uri.starts_with("data:")).then(|| super::uri::percent_decode(uri)));
            Ok((name, Cow::Owned(bytes)))
        }
    }
}

fn decode_one(
    index: usize,
    name: Option<String>,
    bytes: &[u8],
    ctx: &Ctx,
) -> Result<ImageData, SceneError> {
    let limits = DecodeLimits {
        max_dimension: ctx.options.max_image_dimension,
        max_bytes: ctx.options.max_image_bytes,
    };
    let image = decode_rgba8(bytes, limits).map_err(|reason| SceneError::ImageDecode {
        file: ctx.file.clone(),
        image: index,
        reason,
    })?;
    Ok(ImageData {
        name,
        width: image.width,
        height: image.height,
        pixels: image.pixels,
    })
}
