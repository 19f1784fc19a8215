//! `ashlight render FILE.surfaces.toml`: the curves-and-surfaces scene format
//! (docs/curves.md §6) rendered, and broken files refused with exit 4 and one line naming
//! the item and the rule.

mod support;
use support::*;

fn showcase() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/curves/showcase.surfaces.toml")
}

#[test]
fn the_showcase_renders_its_surfaces_and_curves() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("showcase.png");
    let mut cmd = ashlight();
    cmd.arg("render")
        .arg(showcase())
        .args(["--size", "96x64", "-o"])
        .arg(&out);
    assert_success(&cmd.output().unwrap());
    let (w, h, pixels) = read_png(&out);
    assert_eq!((w, h), (96, 64));
    let background = pixels[..4].to_vec();
    let drawn = pixels
        .chunks(4)
        .filter(|p| *p != background.as_slice())
        .count();
    assert!(drawn > 300, "only {drawn} pixels drawn");
}

#[test]
fn broken_scene_files_are_bad_input_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("[[curve]]\ndegree = 2\nknots = [0, 0, 1, 0.5, 1, 1]\npoints = [[0,0,0],[1,0,0],[2,0,0]]\n", "curve 0: knot 3 (0.5) is smaller than the knot before it"),
        ("[[revolution]]\ndegree = 3\nknots = [0, 0, 0, 0, 1, 1, 1]\npoints = [[1,0],[1,1],[1,2],[1,3]]\n", "revolution 0: 7 knots for 4 control points of degree 3: needs 8"),
        ("[[curve]]\ndegree = 1\nknots = [0, 0, 1, 1]\npoints = [[0,0,0,-1],[1,0,0,1]]\n", "curve 0: control point 0 has weight -1: weights must be positive"),
        ("not toml at all [", "bad3.surfaces.toml: expected"),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("bad{i}.surfaces.toml"));
        std::fs::write(&file, text).unwrap();
        let mut cmd = ashlight();
        cmd.arg("render")
            .arg(&file)
            .arg("-o")
            .arg(dir.path().join("x.png"));
        let err = String::from_utf8_lossy(&assert_exit(&mut cmd, 4).stderr).into_owned();
        assert!(err.contains(want), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
}

#[test]
fn inspect_counts_the_surfaces_and_curves() {
    let out = ashlight().arg("inspect").arg(showcase()).output().unwrap();
    assert_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("2 surfaces (at most 6144 triangles), 2 curves, 3 materials"),
        "{text}"
    );
    let out = ashlight()
        .args(["inspect", "--json"])
        .arg(showcase())
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The [[surface]] (3 × 4), then the revolved profile (6 points × the circle's 9).
    assert_eq!(
        json["surfaces"][0]["control_points"],
        serde_json::json!([3, 4])
    );
    assert_eq!(
        json["surfaces"][1]["control_points"],
        serde_json::json!([6, 9])
    );
    assert_eq!(json["curves"][1]["degree"], 3);
}
