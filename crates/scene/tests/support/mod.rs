//! What the scene crate's tests share: a builder of small glTF files with one embedded
//! buffer. (Each test file uses some of it.)
#![allow(dead_code)]

use base64::Engine as _;

/// Builds a glTF file with one buffer from float arrays.
#[derive(Default)]
pub struct Gltf {
    pub bytes: Vec<u8>,
    pub accessors: Vec<String>,
    pub views: Vec<String>,
}

impl Gltf {
    /// Adds an accessor of `kind` ("SCALAR", "VEC3", ...) over `values`; `bounds` adds its
    /// min and max (POSITION needs them).
    pub fn floats(&mut self, kind: &str, values: &[f32], bounds: Option<(&str, &str)>) -> usize {
        let components = match kind {
            "SCALAR" => 1,
            "VEC3" => 3,
            "VEC4" => 4,
            _ => 16,
        };
        let offset = self.bytes.len();
        self.bytes
            .extend(values.iter().flat_map(|v| v.to_le_bytes()));
        self.views.push(format!(
            r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{}}}"#,
            values.len() * 4
        ));
        let minmax = bounds.map_or(String::new(), |(lo, hi)| {
            format!(r#","min":{lo},"max":{hi}"#)
        });
        self.accessors.push(format!(
            r#"{{"bufferView":{},"componentType":5126,"count":{},"type":"{kind}"{minmax}}}"#,
            self.views.len() - 1,
            values.len() / components
        ));
        self.accessors.len() - 1
    }

    /// The whole file, with `body` (top-level members, each followed by a comma).
    pub fn file(&self, body: &str) -> Vec<u8> {
        let data = base64::engine::general_purpose::STANDARD.encode(&self.bytes);
        format!(
            r#"{{"asset":{{"version":"2.0"}},{body}
"accessors":[{}],"bufferViews":[{}],
"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{data}"}}]}}"#,
            self.accessors.join(","),
            self.views.join(","),
            self.bytes.len()
        )
        .into_bytes()
    }
}
