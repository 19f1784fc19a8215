//! The pipeline cache on disk: what the driver compiled for one device and driver, saved so
//! that a later process creates the same pipelines without compiling them again (on a GPU
//! driver, most of a start-up; lavapipe keeps nothing in its cache before Mesa 23.1, and
//! llvmpipe has its own shader cache).
//!
//! # Location
//! `pipelines-<vendor>-<device>-<pipelineCacheUUID>.bin` in the [`CacheDir`] the environment
//! maps use.
//!
//! # File format (little-endian)
//! ```text
//! magic     8 bytes  "ASHLPSO\0"
//! version   u32      FORMAT_VERSION (1)
//! length    u64      bytes of cache data that follow
//! data      length   vkGetPipelineCacheData's bytes
//! checksum  u128     FNV-1a 128 of every byte before it
//! ```
//! A file that is missing, too large, truncated, corrupted (checksum), of another version,
//! or whose Vulkan header names another device or driver is ignored: the pipelines are
//! compiled and the file rewritten (through a temporary name, then renamed).

use crate::textures::cache::{checked_body, seal, store, CacheDir, Reader};
use crate::textures::hash::fnv128;
use ashlight_device::pipeline_cache::HEADER_LEN;
use ashlight_device::Context;
use ashlight_graph::GraphError;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"ASHLPSO\0";
/// The version of the file layout.
pub const FORMAT_VERSION: u32 = 1;
/// Files larger than this are not read (no driver's cache of ashlight's pipelines comes
/// near it; a damaged file must not exhaust memory).
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// The file's bytes for cache data `data`.
pub fn encode(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(data.len() + 36);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(data.len() as u64).to_le_bytes());
    out.extend_from_slice(data);
    seal(out)
}

/// The cache data of a file's bytes, or why they are unusable.
pub fn decode(bytes: &[u8]) -> Result<&[u8], String> {
    let mut r = Reader(checked_body(bytes)?);
    if r.take(8)? != MAGIC {
        return Err("not an ashlight pipeline cache file".into());
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, expected {FORMAT_VERSION}"
        ));
    }
    if r.u64()? != r.0.len() as u64 {
        return Err("length mismatch".into());
    }
    Ok(r.0)
}

/// What became of the file when the cache was loaded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PipelineCacheStatus {
    /// No cache folder (caching disabled, or no default location).
    Disabled,
    /// No file yet.
    Missing,
    /// Its data went into the context's cache.
    Loaded {
        /// Bytes of cache data.
        bytes: usize,
    },
    /// Unreadable or unusable, and why.
    Rejected(String),
}

/// The context's pipeline cache and its file: [`PipelineCacheFile::load`] after creating
/// the context and before its pipelines, [`PipelineCacheFile::save`] when they are made.
#[derive(Debug)]
pub struct PipelineCacheFile {
    path: Option<PathBuf>,
    status: PipelineCacheStatus,
    /// The checksum of the data last loaded or saved: saving the same again writes nothing.
    written: Option<u128>,
}

impl PipelineCacheFile {
    /// Reads `ctx`'s device's file in `dir`, if there is a usable one, into `ctx`'s
    /// pipeline cache. Never fails: an unusable file is reported in
    /// [`PipelineCacheFile::status`] (and the log) and later overwritten.
    pub fn load(ctx: &Context, dir: &CacheDir) -> Self {
        let Some(dir) = dir.resolve() else {
            return Self {
                path: None,
                status: PipelineCacheStatus::Disabled,
                written: None,
            };
        };
        let path = dir.join(format!("pipelines-{}.bin", ctx.pipeline_cache_id()));
        let (status, written) = match read(&path) {
            Ok(None) => (PipelineCacheStatus::Missing, None),
            Ok(Some(bytes)) => match decode(&bytes) {
                Ok(data) => match ctx.merge_pipeline_cache_data(data) {
                    Ok(true) => (
                        PipelineCacheStatus::Loaded { bytes: data.len() },
                        Some(fnv128(data)),
                    ),
                    Ok(false) => (
                        PipelineCacheStatus::Rejected("made for another device or driver".into()),
                        None,
                    ),
                    Err(e) => (PipelineCacheStatus::Rejected(e.to_string()), None),
                },
                Err(why) => (PipelineCacheStatus::Rejected(why), None),
            },
            Err(e) => (PipelineCacheStatus::Rejected(e.to_string()), None),
        };
        match &status {
            PipelineCacheStatus::Rejected(why) => {
                tracing::warn!("pipeline cache {} ignored: {why}", path.display())
            }
            s => tracing::debug!("pipeline cache {}: {s:?}", path.display()),
        }
        Self {
            path: Some(path),
            status,
            written,
        }
    }

    /// What loading found.
    pub fn status(&self) -> &PipelineCacheStatus {
        &self.status
    }

    /// The file, unless caching is disabled.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Writes `ctx`'s pipeline cache to the file when it holds more than a header and is not
    /// what was loaded or saved last. Returns whether it wrote.
    pub fn save(&mut self, ctx: &Context) -> Result<bool, GraphError> {
        let Some(path) = &self.path else {
            return Ok(false);
        };
        let data = ctx.pipeline_cache_data()?;
        let checksum = fnv128(&data);
        if data.len() <= HEADER_LEN || self.written == Some(checksum) {
            return Ok(false);
        }
        store(path, &encode(&data)).map_err(|e| GraphError::File {
            path: path.display().to_string(),
            detail: format!("writing the pipeline cache: {e}"),
        })?;
        self.written = Some(checksum);
        Ok(true)
    }
}

/// The file's bytes, `None` when it does not exist; an error when it is not a regular file
/// (a folder, a FIFO that would block, a device), cannot be read, or is larger than
/// [`MAX_FILE_BYTES`] (read no further than that).
fn read(path: &Path) -> std::io::Result<Option<Vec<u8>>> {
    use std::io::Read;
    // Asked before opening: opening a FIFO for reading waits for a writer.
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => {}
        Ok(_) => return Err(std::io::Error::other("not a regular file")),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
    }
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(std::io::Error::other(format!(
            "more than the {MAX_FILE_BYTES} bytes read"
        )));
    }
    Ok(Some(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_survives_encoding() {
        for data in [&b""[..], &[1, 2, 3], &[0xab; 1000]] {
            assert_eq!(decode(&encode(data)), Ok(data));
        }
    }

    #[test]
    fn damaged_files_are_rejected() {
        let good = encode(&[5; 64]);
        assert!(decode(&good[..good.len() - 1]).is_err(), "truncated");
        assert!(decode(&good[..10]).is_err(), "truncated header");
        for at in [0, 9, 13, 30, good.len() - 1] {
            let mut bad = good.clone();
            bad[at] ^= 0x40;
            assert!(decode(&bad).is_err(), "byte {at} flipped");
        }
        // A consistent checksum over a wrong length, magic or version.
        let reseal = |mut body: Vec<u8>| {
            body.truncate(body.len() - 16);
            seal(body)
        };
        let mut long = good.clone();
        long[12] = 65;
        assert_eq!(decode(&reseal(long)), Err("length mismatch".into()));
        let mut magic = good.clone();
        magic[0] = b'X';
        assert!(decode(&reseal(magic)).is_err());
        let mut version = good.clone();
        version[8] = 2;
        assert!(decode(&reseal(version)).is_err());
    }
}
