//! `EXT_meshopt_compression`: buffer views stored compressed by meshoptimizer's codecs in
//! another buffer, decoded once after the buffers load (meshoptimizer's own decoders, through
//! the `meshopt` crate) so that accessors read them like any view. The view's own buffer is
//! then only a fallback, which a file may leave without data (`"fallback": true`).

use super::Ctx;
use crate::error::SceneError;
use serde::Deserialize;
use std::borrow::Cow;
use std::collections::HashMap;
use std::os::raw::c_void;

/// The extension's name.
pub(crate) const EXTENSION: &str = "EXT_meshopt_compression";

/// The most bytes one decoded view may hold (the decoders write into a buffer of the size
/// the file claims: a lie must not exhaust memory).
const MAX_DECODED_BYTES: u64 = 1 << 30;

/// The extension's object on a buffer view.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct Compressed {
    buffer: usize,
    #[serde(default)]
    byte_offset: u64,
    byte_length: u64,
    byte_stride: u64,
    count: u64,
    mode: Mode,
    #[serde(default)]
    filter: Filter,
}

/// How the data was encoded.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
enum Mode {
    /// Vertex attributes (meshopt's vertex codec).
    Attributes,
    /// A triangle list's indices (the index buffer codec).
    Triangles,
    /// Other indices (the index sequence codec).
    Indices,
}

/// The filter applied after decoding attributes.
#[derive(Deserialize, Clone, Copy, Default, PartialEq, Eq)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
enum Filter {
    /// None.
    #[default]
    None,
    /// Octahedral unit vectors (normals, tangents).
    Octahedral,
    /// Unit quaternions.
    Quaternion,
    /// Exponent-and-mantissa floats.
    Exponential,
}

/// Whether buffer `buffer` is a fallback that a file may leave without data.
pub(crate) fn is_fallback(buffer: &gltf::Buffer) -> bool {
    buffer
        .extension_value(EXTENSION)
        .and_then(|v| v.get("fallback"))
        .and_then(serde_json::Value::as_bool)
        .unwrap_or(false)
}

/// Decodes every compressed buffer view of `doc`, by view index.
pub(crate) fn decode_views(
    doc: &gltf::Document,
    buffers: &[Cow<'_, [u8]>],
    ctx: &Ctx,
) -> Result<HashMap<usize, Vec<u8>>, SceneError> {
    let mut decoded = HashMap::new();
    for view in doc.views() {
        let Some(raw) = view.extension_value(EXTENSION) else {
            continue;
        };
        let failed = |reason: String| SceneError::CompressedView {
            file: ctx.file.clone(),
            view: view.index(),
            reason,
        };
        let c = Compressed::deserialize(raw).map_err(|e| failed(e.to_string()))?;
        let source = buffers
            .get(c.buffer)
            .ok_or_else(|| failed(format!("buffer {} does not exist", c.buffer)))?;
        let end = c.byte_offset.saturating_add(c.byte_length);
        let bytes = source
            .get(c.byte_offset as usize..end.min(source.len() as u64) as usize)
            .filter(|b| b.len() as u64 == c.byte_length)
            .ok_or_else(|| {
                failed(format!(
                    "bytes {}..{end} of buffer {}, which holds {}",
                    c.byte_offset,
                    c.buffer,
                    source.len()
                ))
            })?;
        decoded.insert(view.index(), decode(&c, bytes).map_err(failed)?);
    }
    Ok(decoded)
}

/// The decoded bytes of `c` from `bytes`: `count × byteStride` of them.
fn decode(c: &Compressed, bytes: &[u8]) -> Result<Vec<u8>, String> {
    let stride_ok = match (c.mode, c.filter) {
        (Mode::Attributes, Filter::Octahedral) => c.byte_stride == 4 || c.byte_stride == 8,
        (Mode::Attributes, Filter::Quaternion) => c.byte_stride == 8,
        (Mode::Attributes, _) => {
            c.byte_stride.is_multiple_of(4) && (4..=256).contains(&c.byte_stride)
        }
        (_, Filter::None) => c.byte_stride == 2 || c.byte_stride == 4,
        _ => return Err("a filter on indices".into()),
    };
    if !stride_ok {
        return Err(format!("byteStride {} is not allowed here", c.byte_stride));
    }
    if c.mode == Mode::Triangles && !c.count.is_multiple_of(3) {
        return Err(format!("{} indices are not whole triangles", c.count));
    }
    let size = c.count.saturating_mul(c.byte_stride);
    if size > MAX_DECODED_BYTES {
        return Err(format!(
            "{size} decoded bytes is more than ashlight accepts"
        ));
    }
    let (count, stride) = (c.count as usize, c.byte_stride as usize);
    let mut out = vec![0u8; size as usize];
    let dst = out.as_mut_ptr().cast::<c_void>();
    // SAFETY: `out` holds exactly `count × stride` bytes, which is what each decoder writes
    // at most (meshoptimizer's contract for `destination`); the decoders read only
    // `bytes.len()` bytes of `bytes` and are documented as safe for untrusted input. The
    // filters rewrite the same `count × stride` bytes in place, with the strides checked above.
    let status = unsafe {
        match c.mode {
            Mode::Attributes => meshopt::ffi::meshopt_decodeVertexBuffer(
                dst,
                count,
                stride,
                bytes.as_ptr(),
                bytes.len(),
            ),
            Mode::Triangles => meshopt::ffi::meshopt_decodeIndexBuffer(
                dst,
                count,
                stride,
                bytes.as_ptr(),
                bytes.len(),
            ),
            Mode::Indices => meshopt::ffi::meshopt_decodeIndexSequence(
                dst,
                count,
                stride,
                bytes.as_ptr(),
                bytes.len(),
            ),
        }
    };
    if status != 0 {
        return Err(format!(
            "meshoptimizer could not decode it (error {status})"
        ));
    }
    // SAFETY: as above.
    unsafe {
        match c.filter {
            Filter::None => {}
            Filter::Octahedral => meshopt::ffi::meshopt_decodeFilterOct(dst, count, stride),
            Filter::Quaternion => meshopt::ffi::meshopt_decodeFilterQuat(dst, count, stride),
            Filter::Exponential => meshopt::ffi::meshopt_decodeFilterExp(dst, count, stride),
        }
    }
    Ok(out)
}
