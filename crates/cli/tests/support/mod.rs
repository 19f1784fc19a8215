//! What the `ashlight` command's test files share: the debug binary with validation on, the
//! test assets, and PNG and EXR readers. (Each test file uses some of it.)
#![allow(dead_code)]

use assert_cmd::Command;
use std::path::{Path, PathBuf};

pub fn ashlight() -> Command {
    let mut c = Command::cargo_bin("ashlight").expect("the ashlight binary is built");
    c.env("ASHLIGHT_VALIDATION", "1")
        .env_remove("ASHLIGHT_DEVICE");
    c
}

/// Panics with the command's standard error unless it succeeded.
#[track_caller]
pub fn assert_success(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `cmd` and panics with its standard error unless it exited with `code`; returns its
/// output.
#[track_caller]
pub fn assert_exit(cmd: &mut Command, code: i32) -> std::process::Output {
    let out = cmd.output().expect("the command runs");
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

pub fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets")
}

pub fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// All channels of an EXR file by name.
pub fn read_exr(path: &Path) -> (usize, usize, std::collections::HashMap<String, Vec<f32>>) {
    use exr::prelude::*;
    let image = read_all_flat_layers_from_file(path).unwrap();
    let layer = &image.layer_data[0];
    let (w, h) = (layer.size.width(), layer.size.height());
    let mut out = std::collections::HashMap::new();
    for c in &layer.channel_data.list {
        out.insert(c.name.to_string(), c.sample_data.values_as_f32().collect());
    }
    (w, h, out)
}
