//! End-to-end tests of the `ashlight` command on lavapipe. The debug binary runs with the
//! validation layer on and exits non-zero if it reported any error.

mod support;

use support::{ashlight, assert_exit, assert_success, assets, read_exr, read_png};

#[test]
fn devices_lists_llvmpipe_as_chosen() {
    let out = ashlight().args(["devices", "--json"]).output().unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let chosen: Vec<_> = v
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["chosen"] == true)
        .collect();
    assert_eq!(chosen.len(), 1);
    assert!(chosen[0]["name"].as_str().unwrap().contains("llvmpipe"));
    assert_eq!(
        chosen[0]["api_version"].as_str().unwrap().get(..3),
        Some("1.3")
    );
}

#[test]
fn render_with_no_input_draws_the_default_scene_to_png_and_meta() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("default.png");
    let meta = dir.path().join("meta.json");
    let out = ashlight()
        .args(["render", "--size", "96x64", "-o"])
        .arg(&png)
        .arg("--meta")
        .arg(&meta)
        .output()
        .unwrap();
    assert_success(&out);
    let (w, h, px) = read_png(&png);
    assert_eq!((w, h), (96, 64));
    // The teapot covers the centre; the background the corners.
    let at = |x: u32, y: u32| &px[((y * w + x) * 4) as usize..((y * w + x) * 4 + 4) as usize];
    assert_ne!(at(48, 34), at(0, 0));
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&meta).unwrap()).unwrap();
    assert!(m["device"]["name"].as_str().unwrap().contains("llvmpipe"));
    assert_eq!(m["camera"]["position"], serde_json::json!([0.0, 2.5, 9.0]));
    assert_eq!(m["camera"]["projection"], "perspective");
    assert!((m["camera"]["fov_y_degrees"].as_f64().unwrap() - 40.0).abs() < 1e-4);
    assert_eq!(
        m["camera"]["camera_from_world"].as_array().unwrap().len(),
        16
    );
    assert!(m["camera"]["convention"].as_str().unwrap().contains("-Z"));
    assert!(m["timings_ms"]["passes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p["name"] == "lighting"));
}

#[test]
fn exr_holds_the_analytic_linear_colours_of_the_face_normal_cube() {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("cube.exr");
    let out = ashlight()
        .args([
            "render",
            "--builtin",
            "cube-face-normals",
            "--size",
            "128x128",
            "--exr-float",
            "-o",
        ])
        .arg(&exr)
        .output()
        .unwrap();
    assert_success(&out);
    let (w, h, ch) = read_exr(&exr);
    assert_eq!((w, h), (128, 128));
    // Project the face centres with the scene's camera (docs/scenes.md RS-07).
    let scene = ashlight::builtin::load("cube-face-normals").unwrap();
    let cam = ashlight::camera::resolve(&scene, &Default::default(), 128, 128).unwrap();
    let clip = cam.camera.clip_from_view * cam.camera.view_from_world;
    for (centre, expected) in [
        (
            glam::Vec3::new(1.0, 0.0, 0.0),
            [0.373809, 0.046726, 0.046726],
        ),
        (
            glam::Vec3::new(0.0, 1.0, 0.0),
            [0.587618, 0.073452, 0.073452],
        ),
        (
            glam::Vec3::new(0.0, 0.0, 1.0),
            [0.801427, 0.100178, 0.100178],
        ),
    ] {
        let ndc = clip.project_point3(centre);
        let (x, y) = (
            ((ndc.x + 1.0) * 64.0) as usize,
            ((ndc.y + 1.0) * 64.0) as usize,
        );
        let i = y * w + x;
        let got = [ch["R"][i], ch["G"][i], ch["B"][i]];
        for c in 0..3 {
            assert!(
                (got[c] - expected[c]).abs() < 2e-3,
                "face at {centre}: {got:?} vs {expected:?}"
            );
        }
        assert_eq!(ch["A"][i], 1.0);
    }
}

#[test]
fn aov_depth_equals_the_analytic_depth_of_the_wall() {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("wall.exr");
    let out = ashlight()
        .args([
            "render",
            "--builtin",
            "spotlight-wall",
            "--size",
            "64x64",
            "--msaa",
            "4",
            "--aov",
            "depth,normal,instance",
            "-o",
        ])
        .arg(&exr)
        .output()
        .unwrap();
    assert_success(&out);
    let (_, _, ch) = read_exr(&exr);
    // The wall z = −5 fills the 90° view of a camera at the origin looking down −z.
    let z = &ch["Z"];
    assert!(
        z.iter().all(|d| (d - 5.0).abs() < 1e-3),
        "depths {:?}",
        &z[..8]
    );
    assert!(ch["N.Z"].iter().all(|n| (n - 1.0).abs() < 1e-3));
    assert!(ch["instance"].iter().all(|i| *i == 1.0));
}

#[test]
fn msaa_shading_picks_the_deferred_or_the_forward_passes_and_graph_writes_them_as_dot() {
    let dir = tempfile::tempdir().unwrap();
    let passes = |shading: &str| -> Vec<String> {
        let meta = dir.path().join(format!("{shading}.json"));
        let graph = dir.path().join(format!("{shading}.dot"));
        let out = ashlight()
            .args([
                "render",
                "--builtin",
                "tori",
                "--size",
                "64x64",
                "--msaa",
                "4",
            ])
            .args(["--msaa-shading", shading, "--meta"])
            .arg(&meta)
            .arg("--graph")
            .arg(&graph)
            .arg("-o")
            .arg(dir.path().join(format!("{shading}.png")))
            .output()
            .unwrap();
        assert_success(&out);
        let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&meta).unwrap()).unwrap();
        let names: Vec<String> = m["timings_ms"]["passes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["name"].as_str().unwrap().to_owned())
            .collect();
        // The DOT file holds every pass that ran, as a box, and is a whole digraph.
        let dot = std::fs::read_to_string(&graph).unwrap();
        assert!(
            dot.starts_with("digraph frame {") && dot.ends_with("}\n"),
            "{dot}"
        );
        for name in &names {
            assert!(
                dot.contains(&format!("label=\"{name}\\n")),
                "{name} in {dot}"
            );
        }
        names
    };
    let deferred = passes("deferred");
    assert!(
        deferred.iter().any(|p| p == "visibility") && !deferred.iter().any(|p| p == "lighting"),
        "{deferred:?}"
    );
    let forward = passes("forward");
    assert!(
        forward.iter().any(|p| p == "lighting") && !forward.iter().any(|p| p == "visibility"),
        "{forward:?}"
    );
}

#[test]
fn transparent_background_has_alpha_zero_where_nothing_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("t.png");
    let out = ashlight()
        .args(["render", "--no-background", "--size", "64x64", "-o"])
        .arg(&png)
        .output()
        .unwrap();
    assert_success(&out);
    let (w, _, px) = read_png(&png);
    assert_eq!(px[3], 0, "corner alpha");
    let centre = ((32 * w + 32) * 4 + 3) as usize;
    assert_eq!(px[centre], 255, "teapot alpha");
}

#[test]
fn png16_holds_the_8_bit_render_in_16_bits() {
    let dir = tempfile::tempdir().unwrap();
    let render = |name: &str, extra: &[&str]| {
        let png = dir.path().join(name);
        let out = ashlight()
            .args(["render", "--size", "64x64", "-o"])
            .arg(&png)
            .args(extra)
            .output()
            .unwrap();
        assert_success(&out);
        read_png(&png)
    };
    let (_, _, eight) = render("8.png", &[]);
    let (w, h, sixteen) = render("16.png", &["--png16"]);
    assert_eq!(
        sixteen.len(),
        (w * h * 4 * 2) as usize,
        "16 bits per channel"
    );
    // Big-endian 16-bit channels; the same colours within half an 8-bit step.
    let mut worst = 0.0f64;
    for (i, c) in eight.iter().enumerate() {
        let v = u16::from_be_bytes([sixteen[2 * i], sixteen[2 * i + 1]]) as f64 / 65535.0;
        worst = worst.max((v - *c as f64 / 255.0).abs());
    }
    assert!(worst <= 0.5 / 255.0 + 1e-9, "worst difference {worst}");
    // The background and the teapot are there (not a blank image).
    let centre = (32 * w + 32) as usize * 4;
    assert_ne!(eight[..3], eight[centre..centre + 3]);
}

#[test]
fn bench_measures_each_kind_of_frame_as_often_as_asked() {
    let out = ashlight()
        .args([
            "bench",
            "--builtin",
            "shadows-map",
            "--frames",
            "3",
            "--size",
            "64x64",
            "--json",
        ])
        .output()
        .unwrap();
    assert_success(&out);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let passes = json["report"]["passes"].as_array().unwrap();
    let frames_of = |name: &str| {
        passes
            .iter()
            .find(|p| p["name"] == name)
            .map(|p| p["frames"].as_u64().unwrap())
    };
    // The point light's six cube faces are drawn only in the frames that redraw them; the
    // steady frames, interleaved with those, keep them.
    assert_eq!(frames_of("shadow map 0 layer 5"), Some(3));
    assert_eq!(frames_of("lighting"), Some(6));
    assert_eq!(frames_of("tonemap"), Some(6));
    for ratio in [
        "ratio_gpu_to_floor",
        "ratio_redrawn_gpu_to_floor",
        "ratio_wall_to_floor",
        "ratio_cpu_to_floor",
    ] {
        assert!(json[ratio].as_f64().unwrap() > 0.0, "{ratio}");
    }
    // --list-builtins lists instead of measuring.
    let out = ashlight()
        .args(["bench", "--list-builtins"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let listed = String::from_utf8_lossy(&out.stdout);
    assert!(
        listed.contains("shadows-map") && listed.contains("(default)"),
        "{listed}"
    );
}

#[test]
fn png_goes_to_stdout_with_dash() {
    let out = ashlight()
        .args([
            "render",
            "--builtin",
            "teapot-unlit",
            "--size",
            "32x32",
            "-o",
            "-",
        ])
        .output()
        .unwrap();
    assert_success(&out);
    assert_eq!(&out.stdout[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn several_inputs_share_a_device_and_fill_the_template() {
    let dir = tempfile::tempdir().unwrap();
    let template = dir.path().join("{model}-{index}.png");
    let out = ashlight()
        .arg("render")
        .arg(assets().join("Box/Box.glb"))
        .arg(assets().join("sphere/sphere.gltf"))
        .args(["--size", "48x48", "-o"])
        .arg(&template)
        .output()
        .unwrap();
    assert_success(&out);
    assert!(dir.path().join("Box-0.png").exists());
    assert!(dir.path().join("sphere-1.png").exists());
    // `{n}` is an alias of `{index}`.
    let out = ashlight()
        .arg("render")
        .arg(assets().join("Box/Box.glb"))
        .arg(assets().join("sphere/sphere.gltf"))
        .args(["--size", "32x32", "-o"])
        .arg(dir.path().join("n{n}.png"))
        .output()
        .unwrap();
    assert_success(&out);
    assert!(dir.path().join("n0.png").exists() && dir.path().join("n1.png").exists());
    // Without a template, several inputs are a usage error.
    assert_exit(
        ashlight()
            .arg("render")
            .arg(assets().join("Box/Box.glb"))
            .arg(assets().join("sphere/sphere.gltf"))
            .args(["-o", "x.png"]),
        2,
    );
}

#[test]
fn hdri_lights_the_scene_and_fills_the_background_and_a_bad_one_exits_4() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("env.png");
    let out = ashlight()
        .env("ASHLIGHT_CACHE_DIR", dir.path().join("cache"))
        .args(["render", "--builtin", "tori", "--size", "48x64", "--hdri"])
        .arg(assets().join("environment/spiaggia_di_mondello_1k.hdr"))
        .arg("-o")
        .arg(&png)
        .output()
        .unwrap();
    assert_success(&out);
    let (w, _, px) = read_png(&png);
    // The corner shows the environment, not the dark default background.
    assert!(
        px[..3].iter().map(|c| *c as u32).sum::<u32>() > 150,
        "corner {:?}",
        &px[..4]
    );
    assert_eq!(w, 48);
    assert!(
        std::fs::read_dir(dir.path().join("cache")).unwrap().count() > 0,
        "maps cached"
    );

    let bad = dir.path().join("bad.hdr");
    std::fs::write(&bad, b"#?RADIANCE\nnot really").unwrap();
    let out = ashlight()
        .args(["render", "--size", "16x16", "--hdri"])
        .arg(&bad)
        .arg("-o")
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
