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

/// Renders the Fox's Survey, frames `frames`, at 64² into `dir` with `more` arguments.
fn survey(dir: &std::path::Path, frames: &str, more: &[&str]) -> std::process::Output {
    let mut cmd = ashlight();
    cmd.current_dir(dir)
        .arg("render")
        .arg(fox())
        .args([
            "--animation",
            "Survey",
            "--frames",
            frames,
            "--size",
            "64x64",
        ])
        .args(more);
    cmd.output().unwrap()
}

#[test]
fn a_sixty_frame_sequence_is_byte_identical_between_two_runs() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for dir in [&a, &b] {
        assert_success(&survey(
            dir.path(),
            "0-59",
            &["-o", "survey_{frame:03}.png"],
        ));
    }
    let mut names: Vec<_> = std::fs::read_dir(a.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names.len(), 60);
    assert_eq!(names[0], "survey_000.png");
    assert_eq!(names[59], "survey_059.png");
    for name in &names {
        let (x, y) = (a.path().join(name), b.path().join(name));
        assert!(
            std::fs::read(&x).unwrap() == std::fs::read(&y).unwrap(),
            "{name:?} differs"
        );
    }
    // The fox moves over the sequence.
    let first = read_png(&a.path().join("survey_000.png")).2;
    let last = read_png(&a.path().join("survey_059.png")).2;
    assert!(first != last);
}

#[test]
fn video_goes_through_ffmpeg_with_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = survey(dir.path(), "0-23:2", &["--video", "survey.mp4"]);
    assert_success(&out);
    let probe = std::process::Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=nb_read_frames,width,height,codec_name",
        ])
        .args(["-of", "csv=p=0"])
        .arg(dir.path().join("survey.mp4"))
        .output()
        .expect("ffprobe is installed (tools/setup.sh installs ffmpeg)");
    let text = String::from_utf8_lossy(&probe.stdout);
    assert_eq!(text.trim(), "h264,64,64,12", "ffprobe says {text}");
    // Only the video: no -o template with {frame}, so no images.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn video_without_ffmpeg_is_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = ashlight();
    cmd.env("PATH", dir.path())
        .arg("render")
        .arg(fox())
        .args(["--frames", "0-3", "--video"])
        .arg(dir.path().join("x.mp4"));
    let err = String::from_utf8_lossy(&assert_exit(&mut cmd, 1).stderr).into_owned();
    assert!(
        err.contains("ffmpeg is not installed (Debian/Ubuntu: apt-get install ffmpeg)"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn frames_past_the_end_or_without_a_frame_template_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = ashlight();
    cmd.current_dir(dir.path()).arg("render").arg(fox());
    cmd.args([
        "--animation",
        "Walk",
        "--frames",
        "0-40",
        "-o",
        "w{frame}.png",
    ]);
    let err = String::from_utf8_lossy(&assert_exit(&mut cmd, 2).stderr).into_owned();
    assert!(
        err.contains(r#"past the end of animation 1 "Walk" (0.708 s: frames 0-21); use --loop"#),
        "{err}"
    );
    // With --loop the same frames wrap around.
    let out = survey(dir.path(), "100-104", &["--loop", "-o", "s{frame}.png"]);
    assert_success(&out);
    assert!(dir.path().join("s104.png").exists());
    let out = survey(dir.path(), "0-3", &["-o", "one.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("must name the frame"));
}
