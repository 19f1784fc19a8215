//! Resolving glTF URIs: data URIs (base64 or percent-encoded, RFC 2397) and files relative
//! to the glTF file — which must lie inside the asset root (the glTF file's own folder
//! unless the caller names another, `LoadOptions::asset_root`): a file that batch-renders
//! other people's models must not read, and show in its images, whatever else the process
//! can read.

use std::path::{Component, Path, PathBuf};

use base64::Engine as _;

/// Where external URIs are looked up, and the tree they must resolve inside.
#[derive(Clone, Copy, Debug)]
pub(crate) struct UriBase<'a> {
    /// The folder relative URIs start from (the glTF file's).
    pub dir: Option<&'a Path>,
    /// The tree every external file must resolve inside, after `..` and symlinks; `None`:
    /// `dir` itself.
    pub root: Option<&'a Path>,
}

/// Reads the bytes a URI names. Errors are plain messages; callers wrap them with context.
pub(crate) fn read_uri(uri: &str, base: UriBase<'_>) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        return decode_data_uri(rest);
    }
    if uri.contains("://") {
        return Err(format!(
            "URI '{}' is not a relative file path",
            truncate(uri)
        ));
    }
    let Some(dir) = base.dir else {
        return Err(format!(
            "external URI '{}' but no base directory was given",
            truncate(uri)
        ));
    };
    let path = resolve_inside(uri, dir, base.root.unwrap_or(dir))?;
    std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// The file a relative `uri` names from `dir`, refused unless it resolves (after
/// percent-decoding, `..` and symlinks) to a file inside `root`.
fn resolve_inside(uri: &str, dir: &Path, root: &Path) -> Result<PathBuf, String> {
    let decoded = percent_decode(uri);
    let relative = Path::new(&decoded);
    if relative.is_absolute()
        || relative
            .components()
            .any(|c| matches!(c, Component::Prefix(_) | Component::RootDir))
    {
        return Err(format!(
            "URI '{}' is an absolute path; glTF URIs are relative to the file",
            truncate(uri)
        ));
    }
    let joined = dir.join(relative);
    let resolved = joined
        .canonicalize()
        .map_err(|e| format!("cannot read {}: {e}", joined.display()))?;
    let root = root
        .canonicalize()
        .map_err(|e| format!("asset root {}: {e}", root.display()))?;
    if !resolved.starts_with(&root) {
        return Err(format!(
            "URI '{}' resolves to {}, outside the asset root {} (allow another tree with --asset-root)",
            truncate(uri),
            resolved.display(),
            root.display()
        ));
    }
    Ok(resolved)
}

/// The bytes of a data URI after its `data:`: base64 with `;base64`, else percent-encoded.
fn decode_data_uri(rest: &str) -> Result<Vec<u8>, String> {
    let Some((header, data)) = rest.split_once(',') else {
        return Err("data URI without a ','".into());
    };
    if header.ends_with(";base64") {
        return base64::engine::general_purpose::STANDARD
            .decode(data.trim())
            .map_err(|e| format!("bad base64 in data URI: {e}"));
    }
    Ok(percent_decode_bytes(data))
}

/// A short, printable form of `s` for messages.
fn truncate(s: &str) -> String {
    if s.chars().count() > 64 {
        let head: String = s.chars().take(64).collect();
        format!("{head}...")
    } else {
        s.to_owned()
    }
}

/// Decodes `%XX` escapes into bytes (invalid escapes are kept verbatim).
fn percent_decode_bytes(s: &str) -> Vec<u8> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3])
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    out
}

/// Decodes `%XX` escapes (invalid escapes are kept verbatim, invalid UTF-8 replaced).
pub(crate) fn percent_decode(s: &str) -> String {
    String::from_utf8_lossy(&percent_decode_bytes(s)).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.bin"), "a b.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
        assert_eq!(percent_decode("x%41"), "xA");
        assert_eq!(percent_decode_bytes("%00%ff"), vec![0, 255]);
    }

    #[test]
    fn data_uris() {
        let none = UriBase {
            dir: None,
            root: None,
        };
        assert_eq!(
            read_uri("data:application/octet-stream;base64,AAEC", none).unwrap(),
            vec![0, 1, 2]
        );
        // RFC 2397: without `;base64` the data is percent-encoded.
        assert_eq!(read_uri("data:text/plain,hello", none).unwrap(), b"hello");
        assert_eq!(
            read_uri("data:application/octet-stream,%00%01%02", none).unwrap(),
            vec![0, 1, 2]
        );
        assert!(read_uri("data:text/plain", none).is_err());
        assert!(read_uri("x.bin", none).is_err());
    }

    /// A model folder inside a scratch folder, with a file beside the model and one outside.
    fn scratch() -> (tempfile::TempDir, PathBuf) {
        let tmp = tempfile::tempdir().unwrap();
        let model = tmp.path().join("model");
        std::fs::create_dir_all(model.join("textures")).unwrap();
        std::fs::write(model.join("textures/a b.bin"), [1u8, 2]).unwrap();
        std::fs::write(tmp.path().join("secret.txt"), b"secret").unwrap();
        (tmp, model)
    }

    /// URIs relative to `model`, confined to it.
    fn inside(model: &Path) -> UriBase<'_> {
        UriBase {
            dir: Some(model),
            root: None,
        }
    }

    #[test]
    fn files_inside_the_models_folder_are_read() {
        let (_tmp, model) = scratch();
        let base = inside(&model);
        assert_eq!(read_uri("textures/a%20b.bin", base).unwrap(), vec![1, 2]);
        assert_eq!(
            read_uri("textures/../textures/a b.bin", base).unwrap(),
            vec![1, 2]
        );
    }

    #[test]
    fn escapes_absolute_paths_and_symlinks_out_are_refused() {
        let (tmp, model) = scratch();
        let base = inside(&model);
        let secret = tmp.path().join("secret.txt");
        let absolute = secret.to_string_lossy().into_owned();
        std::os::unix::fs::symlink(&secret, model.join("link.txt")).unwrap();
        for uri in [
            "../secret.txt",
            "%2e%2e/secret.txt",
            "textures/../../secret.txt",
            "link.txt",
            &absolute,
            "/etc/hostname",
        ] {
            let err = read_uri(uri, base).unwrap_err();
            assert!(
                err.contains("outside the asset root") || err.contains("absolute path"),
                "{uri}: {err}"
            );
        }
        // A wider asset root allows what lies inside it.
        let wider = UriBase {
            dir: Some(&model),
            root: Some(tmp.path()),
        };
        assert_eq!(read_uri("../secret.txt", wider).unwrap(), b"secret");
        assert_eq!(read_uri("link.txt", wider).unwrap(), b"secret");
        assert!(read_uri("/etc/hostname", wider).is_err());
    }
}
