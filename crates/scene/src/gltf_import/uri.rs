//! Resolving glTF URIs: base64 data URIs and files relative to the glTF file.

use std::path::{Path, PathBuf};

use base64::Engine as _;

/// Reads the bytes a URI names. Errors are plain messages; callers wrap them with context.
pub(crate) fn read_uri(uri: &str, base_dir: Option<&Path>) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((header, data)) = rest.split_once(',') else {
            return Err("data URI without a ','".into());
        };
        if !header.ends_with(";base64") {
            return Err(format!(
                "data URI '{}' is not base64-encoded",
                truncate(header)
            ));
        }
        return base64::engine::general_purpose::STANDARD
            .decode(data.trim())
            .map_err(|e| format!("bad base64 in data URI: {e}"));
    }
    if uri.contains("://") {
        return Err(format!(
            "URI '{}' is not a relative file path",
            truncate(uri)
        ));
    }
    let Some(base) = base_dir else {
        return Err(format!(
            "external URI '{}' but no base directory was given",
            truncate(uri)
        ));
    };
    let path: PathBuf = base.join(percent_decode(uri));
    std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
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

/// Decodes `%XX` escapes (invalid escapes are kept verbatim).
pub(crate) fn percent_decode(s: &str) -> String {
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
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.bin"), "a b.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }

    #[test]
    fn data_uris() {
        assert_eq!(
            read_uri("data:application/octet-stream;base64,AAEC", None).unwrap(),
            vec![0, 1, 2]
        );
        assert!(read_uri("data:text/plain,hello", None).is_err());
        assert!(read_uri("x.bin", None).is_err());
    }
}
