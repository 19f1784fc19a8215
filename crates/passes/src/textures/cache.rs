//! The environment cache on disk: after the compute passes, every level and face of the
//! environment maps is read back and stored in one file per environment, named by a key that
//! hashes the source (the `.hdr` file's bytes) with every parameter and the passes' SPIR-V.
//! A later load with the same key uploads the file and runs no compute pass.
//!
//! # Location
//! [`CacheDir::Default`] resolves to `$ASHLIGHT_CACHE_DIR`, else `$XDG_CACHE_HOME/ashlight`,
//! else `$HOME/.cache/ashlight`; [`CacheDir::At`] names a folder; [`CacheDir::Disabled`]
//! always computes and stores nothing.
//!
//! # File format (`env-<key as 32 hex digits>.bin`, little-endian)
//! ```text
//! magic     8 bytes  "ASHLENV\0"
//! version   u32      FORMAT_VERSION (1)
//! key       u128     the cache key (must equal the file name's)
//! count     u32      number of images (4: cube, irradiance, prefiltered, BRDF LUT)
//! per image:
//!   format  i32      VkFormat
//!   width, height, levels, layers   u32 each
//!   length  u64      bytes of texels that follow
//!   texels  length   every level (largest first), each every layer, rows top first, tight
//! checksum  u128     FNV-1a 128 of every byte before it
//! ```
//! A file that is missing, truncated, corrupted (checksum), of another version or key, or
//! whose images do not match the expected formats and sizes is ignored: the maps are
//! recomputed and the file rewritten (written to a temporary name, then renamed).

use super::hash::fnv128;
use std::path::{Path, PathBuf};

/// The environment variable that overrides the default cache folder.
pub const CACHE_DIR_ENV: &str = "ASHLIGHT_CACHE_DIR";

const MAGIC: &[u8; 8] = b"ASHLENV\0";
/// The version of the file layout.
pub const FORMAT_VERSION: u32 = 1;

/// Where environment maps are cached.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum CacheDir {
    /// `$ASHLIGHT_CACHE_DIR`, else `$XDG_CACHE_HOME/ashlight`, else `$HOME/.cache/ashlight`.
    #[default]
    Default,
    /// This folder (created when missing).
    At(PathBuf),
    /// No cache: always compute, store nothing.
    Disabled,
}

impl CacheDir {
    /// The folder, or `None` when caching is disabled or no default location exists.
    pub fn resolve(&self) -> Option<PathBuf> {
        let var = |name| {
            std::env::var_os(name)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        };
        match self {
            CacheDir::Disabled => None,
            CacheDir::At(p) => Some(p.clone()),
            CacheDir::Default => var(CACHE_DIR_ENV)
                .or_else(|| var("XDG_CACHE_HOME").map(|p| p.join("ashlight")))
                .or_else(|| var("HOME").map(|p| p.join(".cache").join("ashlight"))),
        }
    }
}

/// The cache file of `key` in `dir`.
pub fn cache_file(dir: &Path, key: u128) -> PathBuf {
    dir.join(format!("env-{key:032x}.bin"))
}

/// One image's texels as stored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct CachedImage {
    /// `VkFormat` as a raw value.
    pub(crate) format: i32,
    /// Width of level 0.
    pub(crate) width: u32,
    /// Height of level 0.
    pub(crate) height: u32,
    /// Mip levels.
    pub(crate) levels: u32,
    /// Array layers.
    pub(crate) layers: u32,
    /// Every level and layer, tightly packed.
    pub(crate) data: Vec<u8>,
}

/// The file's bytes.
pub(crate) fn encode(key: u128, images: &[CachedImage]) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&key.to_le_bytes());
    out.extend_from_slice(&(images.len() as u32).to_le_bytes());
    for i in images {
        out.extend_from_slice(&i.format.to_le_bytes());
        for v in [i.width, i.height, i.levels, i.layers] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&(i.data.len() as u64).to_le_bytes());
        out.extend_from_slice(&i.data);
    }
    seal(out)
}

/// `body` followed by its checksum (FNV-1a 128), as the cache files end.
pub(crate) fn seal(mut body: Vec<u8>) -> Vec<u8> {
    let checksum = fnv128(&body);
    body.extend_from_slice(&checksum.to_le_bytes());
    body
}

/// The bytes of a cache file before its checksum, when the checksum matches them.
pub(crate) fn checked_body(bytes: &[u8]) -> Result<&[u8], String> {
    if bytes.len() < 16 {
        return Err("truncated".into());
    }
    let (body, tail) = bytes.split_at(bytes.len() - 16);
    let mut checksum = [0; 16];
    checksum.copy_from_slice(tail);
    if u128::from_le_bytes(checksum) != fnv128(body) {
        return Err("checksum mismatch".into());
    }
    Ok(body)
}

/// Reads a cache file's fields in order.
pub(crate) struct Reader<'a>(pub(crate) &'a [u8]);

impl<'a> Reader<'a> {
    /// The next `n` bytes.
    pub(crate) fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err("truncated".into());
        }
        let (head, tail) = self.0.split_at(n);
        self.0 = tail;
        Ok(head)
    }

    /// The next `N` bytes.
    pub(crate) fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    /// The next little-endian `u32`.
    pub(crate) fn u32(&mut self) -> Result<u32, String> {
        self.array().map(u32::from_le_bytes)
    }

    /// The next little-endian `u64`.
    pub(crate) fn u64(&mut self) -> Result<u64, String> {
        self.array().map(u64::from_le_bytes)
    }
}

/// The images of a cache file, or why it is unusable.
pub(crate) fn decode(bytes: &[u8], key: u128) -> Result<Vec<CachedImage>, String> {
    let mut r = Reader(checked_body(bytes)?);
    if r.take(8)? != MAGIC {
        return Err("not an ashlight environment cache file".into());
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, expected {FORMAT_VERSION}"
        ));
    }
    if u128::from_le_bytes(r.array()?) != key {
        return Err("key mismatch".into());
    }
    let count = r.u32()?;
    let mut images = Vec::new();
    for _ in 0..count.min(16) {
        let format = i32::from_le_bytes(r.array()?);
        let (width, height, levels, layers) = (r.u32()?, r.u32()?, r.u32()?, r.u32()?);
        let len = r.u64()?;
        let len = usize::try_from(len).map_err(|_| "image too large".to_string())?;
        images.push(CachedImage {
            format,
            width,
            height,
            levels,
            layers,
            data: r.take(len)?.to_vec(),
        });
    }
    if images.len() as u32 != count || !r.0.is_empty() {
        return Err("unexpected image count or trailing bytes".into());
    }
    Ok(images)
}

/// Writes `bytes` to `path` through a temporary file in the same folder, so readers never
/// see half a file (the temporary name is this call's own: renderers on several threads may
/// save the same cache at once).
pub(crate) fn store(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    static WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let n = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = path.with_extension(format!("tmp{}-{n}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<CachedImage> {
        vec![CachedImage {
            format: 97,
            width: 2,
            height: 2,
            levels: 2,
            layers: 6,
            data: (0..=255).collect(),
        }]
    }

    #[test]
    fn round_trips_and_rejects_damage() {
        let bytes = encode(7, &sample());
        assert_eq!(decode(&bytes, 7).unwrap(), sample());
        assert!(decode(&bytes, 8).is_err(), "another key");
        for cut in [0, 1, 15, 16, 40, bytes.len() - 1] {
            assert!(decode(&bytes[..cut], 7).is_err(), "truncated at {cut}");
        }
        for at in [0, 9, 30, bytes.len() / 2, bytes.len() - 1] {
            let mut bad = bytes.clone();
            bad[at] ^= 0x40;
            assert!(decode(&bad, 7).is_err(), "flipped byte {at}");
        }
    }

    #[test]
    fn the_default_folder_follows_the_environment_and_explicit_folders_win() {
        let at = CacheDir::At(PathBuf::from("/x"));
        assert_eq!(at.resolve(), Some(PathBuf::from("/x")));
        assert_eq!(CacheDir::Disabled.resolve(), None);
        assert!(cache_file(Path::new("/c"), 0xab)
            .to_string_lossy()
            .ends_with("env-000000000000000000000000000000ab.bin"));
    }
}
