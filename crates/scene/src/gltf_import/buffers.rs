//! Resolving glTF buffers to bytes.

use std::borrow::Cow;

use super::Ctx;
use crate::error::SceneError;

/// Loads every buffer of `doc`: the GLB `BIN` chunk, a data URI or an external file. A
/// buffer that no buffer view reads, or an `EXT_meshopt_compression` fallback (whose views
/// are decoded from another buffer), may be missing: it loads as no bytes.
pub(crate) fn load_buffers<'a>(
    doc: &gltf::Document,
    bin: Option<&'a [u8]>,
    ctx: &Ctx,
) -> Result<Vec<Cow<'a, [u8]>>, SceneError> {
    let mut read = vec![false; doc.buffers().len()];
    for view in doc.views() {
        if let Some(r) = read.get_mut(view.buffer().index()) {
            *r = true;
        }
    }
    let mut out = Vec::new();
    for buffer in doc.buffers() {
        let index = buffer.index();
        if super::meshopt::is_fallback(&buffer) {
            // Only compressed views refer to it, and they are read decoded.
            out.push(Cow::Borrowed(&[][..]));
            continue;
        }
        let data: Cow<'a, [u8]> = match buffer.source() {
            gltf::buffer::Source::Bin => match bin {
                Some(b) => Cow::Borrowed(b),
                None if !read[index] => {
                    out.push(Cow::Borrowed(&[][..]));
                    continue;
                }
                None => {
                    return Err(SceneError::MissingBuffer {
                        file: ctx.file.clone(),
                        buffer: index,
                        reason: "refers to the GLB BIN chunk, which is absent".into(),
                    })
                }
            },
            gltf::buffer::Source::Uri(uri) => {
                Cow::Owned(super::uri::read_uri(uri, ctx.uri_base()).map_err(|reason| {
                    SceneError::MissingBuffer {
                        file: ctx.file.clone(),
                        buffer: index,
                        reason,
                    }
                })?)
            }
        };
        let expected = buffer.length() as u64;
        if (data.len() as u64) < expected {
            return Err(SceneError::BufferTooShort {
                file: ctx.file.clone(),
                buffer: index,
                expected,
                actual: data.len() as u64,
            });
        }
        out.push(data);
    }
    Ok(out)
}
