//! `--animation` and `--time`: a glTF file rendered at a moment of one of its animations,
//! `inspect` listing them, and the usage errors for animations that are not there.

mod support;
use support::*;

fn fox() -> std::path::PathBuf {
    assets().join("Fox/Fox.glb")
}

/// The Fox's Walk at `time`, rendered at 96² into `dir`.
fn walk_at(dir: &std::path::Path, time: &str) -> Vec<u8> {
    let out = dir.join(format!("walk-{time}.png"));
    let mut cmd = ashlight();
    cmd.arg("render")
        .arg(fox())
        .args(["--animation", "Walk", "--time", time, "--size", "96x96"]);
    assert_success(&cmd.arg("-o").arg(&out).output().unwrap());
    read_png(&out).2
}

#[test]
fn the_fox_moves_between_two_times_of_its_walk_and_holds_after_the_last_key() {
    let dir = tempfile::tempdir().unwrap();
    let start = walk_at(dir.path(), "0");
    let middle = walk_at(dir.path(), "0.35");
    let differing = start
        .chunks(4)
        .zip(middle.chunks(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differing > 100,
        "only {differing} pixels changed between 0 s and 0.35 s"
    );
    // The walk lasts 0.708 s: later times all hold its last pose.
    assert!(
        walk_at(dir.path(), "5") == walk_at(dir.path(), "50"),
        "5 s and 50 s differ"
    );
}

#[test]
fn unknown_animations_and_bad_times_are_usage_errors_that_list_what_there_is() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let mut cmd = ashlight();
    cmd.arg("render")
        .arg(fox())
        .args(["--animation", "Fly", "-o"])
        .arg(&out);
    let err = String::from_utf8_lossy(&assert_exit(&mut cmd, 2).stderr).into_owned();
    assert!(err.contains(r#"no animation "Fly"; available: 0 "Survey" (3.42 s), 1 "Walk" (0.71 s), 2 "Run" (1.16 s)"#), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let mut cmd = ashlight();
    cmd.args(["render", "--builtin", "tori", "--animation", "0", "-o"])
        .arg(&out);
    let err = String::from_utf8_lossy(&assert_exit(&mut cmd, 2).stderr).into_owned();
    assert!(err.contains("no animation \"0\"; available: none"), "{err}");
    let mut cmd = ashlight();
    cmd.arg("render")
        .arg(fox())
        .args(["--time", "nan", "-o"])
        .arg(&out);
    assert_exit(&mut cmd, 2);
    assert!(!out.exists());
}

#[test]
fn inspect_lists_the_animations_with_their_durations() {
    let out = ashlight().arg("inspect").arg(fox()).output().unwrap();
    assert_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(r#"animation 1 "Walk": 0.708 s, 21 channels"#),
        "{text}"
    );
    let out = ashlight()
        .arg("inspect")
        .arg("--json")
        .arg(fox())
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let run = &json["animations"][2];
    assert_eq!(run["name"], "Run");
    assert!(
        (run["duration_seconds"].as_f64().unwrap() - 1.1583).abs() < 1e-3,
        "{run}"
    );
}
