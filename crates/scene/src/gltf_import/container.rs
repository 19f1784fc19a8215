//! Splitting the input into glTF JSON and the optional GLB `BIN` chunk.
//!
//! The binary container is parsed here (not by the `gltf` crate) so that every malformed
//! header gives a typed error with checked arithmetic.

use std::path::Path;

use crate::error::SceneError;

/// The JSON text and the binary chunk of a glTF input.
pub(crate) struct Container<'a> {
    pub json: &'a [u8],
    pub bin: Option<&'a [u8]>,
}

const MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits `bytes`: binary glTF when it starts with the `glTF` magic (or when `expect_glb`,
/// which turns other bytes into [`SceneError::BadMagic`]), JSON otherwise.
pub(crate) fn split<'a>(
    bytes: &'a [u8],
    file: &Path,
    expect_glb: bool,
) -> Result<Container<'a>, SceneError> {
    if bytes.is_empty() {
        return Err(SceneError::Empty { file: file.into() });
    }
    if !bytes.starts_with(MAGIC) {
        if expect_glb {
            if bytes.len() < 4 {
                return Err(truncated(file, "shorter than the 12-byte header"));
            }
            let mut found = [0u8; 4];
            found.copy_from_slice(&bytes[..4]);
            return Err(SceneError::BadMagic {
                file: file.into(),
                found,
            });
        }
        return Ok(Container {
            json: bytes,
            bin: None,
        });
    }
    let (Some(version), Some(length)) = (u32_at(bytes, 4), u32_at(bytes, 8)) else {
        return Err(truncated(file, "shorter than the 12-byte header"));
    };
    if version != 2 {
        return Err(SceneError::BadContainer {
            file: file.into(),
            what: format!("version {version}, only 2 is supported"),
        });
    }
    let length = length as usize;
    if length > bytes.len() {
        return Err(truncated(
            file,
            &format!("header says {length} bytes, input has {}", bytes.len()),
        ));
    }
    let bytes = &bytes[..length];
    let (Some(json_len), Some(json_type)) = (u32_at(bytes, 12), u32_at(bytes, 16)) else {
        return Err(truncated(file, "no JSON chunk header"));
    };
    if json_type != CHUNK_JSON {
        return Err(SceneError::BadContainer {
            file: file.into(),
            what: format!("first chunk has type {json_type:#010x}, expected JSON"),
        });
    }
    let json_end = 20usize
        .checked_add(json_len as usize)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| {
            truncated(
                file,
                &format!("JSON chunk of {json_len} bytes is cut short"),
            )
        })?;
    let json = &bytes[20..json_end];
    let mut at = json_end;
    let mut bin = None;
    // Further chunks: the first BIN chunk is the binary buffer; unknown chunks are skipped.
    while at < bytes.len() {
        let (Some(len), Some(ty)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else {
            return Err(truncated(file, "chunk header cut short"));
        };
        let start = at + 8;
        let end = start
            .checked_add(len as usize)
            .filter(|&e| e <= bytes.len())
            .ok_or_else(|| truncated(file, &format!("chunk of {len} bytes is cut short")))?;
        if ty == CHUNK_BIN && bin.is_none() {
            bin = Some(&bytes[start..end]);
        }
        at = end;
    }
    Ok(Container { json, bin })
}

fn truncated(file: &Path, what: &str) -> SceneError {
    SceneError::Truncated {
        file: file.into(),
        what: what.to_owned(),
    }
}
