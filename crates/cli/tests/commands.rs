//! The `ashlight` command's other subcommands and its exit codes: `inspect`, `compare`, bad
//! input (4), a missing device or extension (4, 5) and usage errors (2), on lavapipe with the
//! validation layer on.

mod support;

use support::{ashlight, assert_exit, assert_success, assets, read_png};

#[test]
fn inspect_reports_counts_without_rendering() {
    let out = ashlight()
        .arg("inspect")
        .arg(assets().join("Box/Box.glb"))
        .arg("--json")
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["mesh_count"], 1);
    assert_eq!(v["primitive_count"], 1);
    assert_eq!(v["vertex_count"], 24);
    assert_eq!(v["triangle_count"], 12);
    assert_eq!(v["materials"].as_array().unwrap().len(), 1);
    let text = ashlight()
        .arg("inspect")
        .arg(assets().join("Box/Box.glb"))
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&text.stdout).contains("12 triangles"));
}

#[test]
fn bad_input_exits_4_with_one_line_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.gltf");
    std::fs::write(&bad, b"{ this is not json").unwrap();
    let png = dir.path().join("out.png");
    let out = ashlight()
        .arg("render")
        .arg(&bad)
        .arg("-o")
        .arg(&png)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("bad.gltf"), "{stderr}");
    assert!(!png.exists());
    assert!(std::fs::read_dir(dir.path()).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains("tmp")));

    assert_exit(ashlight().args(["render", "no-such-file.glb"]), 4);
}

#[test]
fn a_required_unsupported_extension_exits_4_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("draco.gltf");
    std::fs::write(
        &file,
        br#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"],"scenes":[{"nodes":[]}],"scene":0}"#,
    )
    .unwrap();
    let out = ashlight()
        .arg("render")
        .arg(&file)
        .arg("-o")
        .arg(dir.path().join("o.png"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&out.stderr).contains("KHR_draco_mesh_compression"));
}

#[test]
fn no_matching_device_exits_5() {
    let dir = tempfile::tempdir().unwrap();
    let out = ashlight()
        .env("ASHLIGHT_DEVICE", "no-such-gpu")
        .args(["render", "--size", "16x16", "-o"])
        .arg(dir.path().join("o.png"))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(5),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("llvmpipe"));
}

#[test]
fn usage_errors_exit_2() {
    let misuses: [&[&str]; 5] = [
        &["render", "--msaa", "3"],
        &["render", "--size", "abc"],
        &["render", "--builtin", "nope"],
        &["render", "-o", "out.bmp"],
        &["frobnicate"],
    ];
    for args in misuses {
        let code = ashlight().args(args).output().unwrap().status.code();
        assert_eq!(code, Some(2), "ashlight {}", args.join(" "));
    }
}

#[test]
fn compare_passes_identical_images_and_exits_3_over_the_threshold() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let b = dir.path().join("b.png");
    for (path, mode) in [(&a, "phong"), (&b, "flat")] {
        let out = ashlight()
            .args([
                "render",
                "--builtin",
                "teapot-gouraud-specular",
                "--size",
                "64x64",
                "--phong-mode",
                mode,
                "-o",
            ])
            .arg(path)
            .output()
            .unwrap();
        assert!(out.status.success());
    }
    let same = ashlight().arg("compare").arg(&a).arg(&a).output().unwrap();
    assert!(same.status.success());
    assert!(String::from_utf8_lossy(&same.stdout).contains("FLIP mean 0.000000"));
    let diff = dir.path().join("diff.png");
    let different = ashlight()
        .arg("compare")
        .arg(&a)
        .arg(&b)
        .args(["--threshold", "0.0001", "--diff"])
        .arg(&diff)
        .output()
        .unwrap();
    assert_eq!(
        different.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&different.stdout)
    );
    assert_eq!(read_png(&diff).0, 64);
}

/// A one-triangle glTF in `dir/model/` whose buffer is the external file `uri`, and that
/// buffer's 36 bytes written at `buffer_at`.
fn triangle_with_external_buffer(
    dir: &std::path::Path,
    uri: &str,
    buffer_at: &std::path::Path,
) -> std::path::PathBuf {
    let positions: Vec<u8> = [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    std::fs::create_dir_all(dir.join("model")).unwrap();
    std::fs::write(buffer_at, &positions).unwrap();
    let gltf = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"buffers":[{{"uri":"{uri}","byteLength":36}}]}}"#
    );
    let file = dir.join("model/triangle.gltf");
    std::fs::write(&file, gltf).unwrap();
    file
}

#[test]
fn external_files_outside_the_models_folder_are_refused_unless_the_asset_root_allows_them() {
    let dir = tempfile::tempdir().unwrap();
    let outside = dir.path().join("outside.bin");
    let render = |file: &std::path::Path, extra: &[&std::ffi::OsStr]| {
        ashlight()
            .arg("render")
            .arg(file)
            .args(["--size", "16x16", "-o"])
            .arg(dir.path().join("out.png"))
            .args(extra)
            .output()
            .unwrap()
    };
    // Inside the model's folder: read.
    let inside =
        triangle_with_external_buffer(dir.path(), "tri.bin", &dir.path().join("model/tri.bin"));
    assert_success(&render(&inside, &[]));
    // `..`, percent-encoded `..`, an absolute path and a symlink pointing out: refused.
    std::os::unix::fs::symlink(&outside, dir.path().join("model/link.bin")).unwrap();
    let absolute = outside.to_string_lossy().into_owned();
    for uri in [
        "../outside.bin",
        "%2e%2e/outside.bin",
        "link.bin",
        absolute.as_str(),
    ] {
        let file = triangle_with_external_buffer(dir.path(), uri, &outside);
        let out = render(&file, &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(4), "{uri}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{uri}: {stderr}");
        assert!(
            stderr.contains(uri),
            "{uri}: the message names the URI: {stderr}"
        );
    }
    // --asset-root widens the tree: the escapes inside it are read, absolute paths never.
    let root = dir.path().as_os_str();
    for uri in ["../outside.bin", "%2e%2e/outside.bin", "link.bin"] {
        let file = triangle_with_external_buffer(dir.path(), uri, &outside);
        assert_success(&render(&file, &["--asset-root".as_ref(), root]));
    }
    let file = triangle_with_external_buffer(dir.path(), &absolute, &outside);
    assert_eq!(
        render(&file, &["--asset-root".as_ref(), root])
            .status
            .code(),
        Some(4)
    );
}

#[test]
fn log_lines_carry_no_colour_escapes_into_a_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let out = ashlight()
        .args(["-v", "render", "--builtin", "tori", "--size", "16x16", "-o"])
        .arg(dir.path().join("t.png"))
        .output()
        .unwrap();
    assert_success(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("INFO"), "-v logs at info level: {stderr}");
    assert!(
        !stderr.contains('\u{1b}'),
        "no ANSI escapes in a pipe: {stderr:?}"
    );
}

#[test]
fn inspect_json_reports_every_extension_as_used_required_and_implemented() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scene/tests/corpus/valid_features.gltf");
    let out = ashlight()
        .args(["inspect", "--json"])
        .arg(&file)
        .output()
        .unwrap();
    assert_success(&out);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let report = json["extensions"].as_array().unwrap();
    let find = |name: &str| {
        report
            .iter()
            .find(|e| e["name"] == name)
            .unwrap_or_else(|| panic!("{name} missing from {report:?}"))
    };
    let quantization = find("KHR_mesh_quantization");
    assert_eq!(quantization["required"], true);
    assert_eq!(quantization["implemented"], true);
    let unknown = find("EXT_ashlight_unknown");
    assert_eq!(
        (
            unknown["used"].clone(),
            unknown["required"].clone(),
            unknown["implemented"].clone()
        ),
        (true.into(), false.into(), false.into())
    );
}

#[test]
fn variant_draws_a_files_material_variant_and_an_unknown_one_exits_4_listing_them() {
    let dir = tempfile::tempdir().unwrap();
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scene/tests/corpus/valid_material_variants.gltf");
    // Pixels that are mostly red, green and blue in a render of `variant`.
    let colours = |variant: Option<&str>| {
        let png = dir.path().join("v.png");
        let mut cmd = ashlight();
        cmd.arg("render")
            .arg(&file)
            .args(["--size", "32x32", "--tonemap", "none", "-o"])
            .arg(&png);
        if let Some(v) = variant {
            cmd.args(["--variant", v]);
        }
        assert_success(&cmd.output().unwrap());
        let (_, _, rgba) = read_png(&png);
        let count = |c: usize| {
            rgba.chunks(4)
                .filter(|p| p[c] > 90 && (0..3).all(|o| o == c || p[o] < 30))
                .count()
        };
        [count(0), count(1), count(2)]
    };
    let [r, g, b] = colours(None);
    assert!(
        r > 50 && g == 0 && b == 0,
        "default: red {r}, green {g}, blue {b}"
    );
    let [r, g, b] = colours(Some("sky"));
    assert!(
        b > 50 && r == 0 && g == 0,
        "sky: red {r}, green {g}, blue {b}"
    );
    let out = ashlight()
        .arg("render")
        .arg(&file)
        .args(["--variant", "mud", "-o"])
        .arg(dir.path().join("m.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("grass, sky"), "{stderr}");
    let inspect = ashlight().arg("inspect").arg(&file).output().unwrap();
    assert!(String::from_utf8_lossy(&inspect.stdout).contains("material variants: grass, sky"));
}

/// clap checks a command's arguments (unique names among them) when it is first parsed, in
/// debug builds: every subcommand's help must come out, not that check's panic.
#[test]
fn every_subcommand_describes_itself() {
    for command in ["render", "bench", "test", "inspect", "compare", "devices"] {
        let out = ashlight().args([command, "--help"]).output().unwrap();
        assert_success(&out);
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Usage: ashlight"),
            "{command}"
        );
    }
}
