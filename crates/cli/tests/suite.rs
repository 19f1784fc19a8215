//! `ashlight test` as a project adopting it in CI uses it: bless a suite, rerun it, break
//! tests in each way users do (a changed render, a golden of another size, a scene file that
//! is missing, goldens from another driver), and read the JUnit report (validated against
//! `junit.xsd` with xmllint) and the HTML report (loaded in headless Chromium, which checks
//! that every image loads and that the golden/actual toggle works).

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use support::{ashlight, assert_exit, assert_success};

const SUITE: &str = r#"
[[test]]
name = "cube"
scene = "builtin:cube-face-normals"
size = [64, 48]

[[test]]
name = "teapot"
scene = "builtin:teapot-gouraud"
size = [64, 64]

[[test]]
name = "resized"
scene = "builtin:tori"
size = [48, 48]
"#;

/// A test whose scene file does not exist.
const MISSING_SCENE: &str = r#"
[[test]]
name = "missing-scene"
scene = "models/nowhere.gltf"
size = [32, 32]
"#;

fn test_cmd(dir: &Path) -> assert_cmd::Command {
    let mut c = ashlight();
    c.current_dir(dir)
        .env_remove("CI")
        .arg("test")
        .arg("suite.toml");
    c
}

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `cmd`, killing it after `limit`; panics when it does not finish.
fn run_with_limit(cmd: &mut Command, limit: Duration) -> std::process::Output {
    let child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    wait_with_limit(child, &format!("{cmd:?}"), limit)
}

/// Waits for `child` (`what`), killing it after `limit`; panics when it does not finish.
fn wait_with_limit(
    mut child: std::process::Child,
    what: &str,
    limit: Duration,
) -> std::process::Output {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{what} did not finish in {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// The program that validates XML against a schema.
fn xmllint() -> Command {
    let found = Command::new("xmllint").arg("--version").output();
    assert!(
        found.is_ok(),
        "validating the JUnit report needs xmllint (Debian's libxml2-utils): run tools/setup.sh"
    );
    Command::new("xmllint")
}

/// Headless Chromium: `ASHLIGHT_TEST_BROWSER`, else the first of the usual names on PATH.
fn chromium() -> Command {
    let names = ["chromium", "chromium-browser", "google-chrome"];
    let program = std::env::var("ASHLIGHT_TEST_BROWSER").ok().or_else(|| {
        names
            .iter()
            .find(|n| Command::new(n).arg("--version").output().is_ok())
            .map(|n| (*n).to_owned())
    });
    let program = program.unwrap_or_else(|| {
        panic!(
            "the HTML report test needs Chromium (tools/setup.sh installs Debian's chromium; \
             or set ASHLIGHT_TEST_BROWSER)"
        )
    });
    let profile = tempfile::tempdir().unwrap().keep();
    let mut c = Command::new(program);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

/// What the report page found when opened with `#self-test` (see its script).
fn self_test(page: &Path) -> serde_json::Value {
    let url = format!(
        "file://{}#self-test",
        page.canonicalize().unwrap().display()
    );
    let out = run_with_limit(
        chromium()
            .arg("--virtual-time-budget=10000")
            .arg("--dump-dom")
            .arg(&url),
        Duration::from_secs(120),
    );
    let dom = stdout(&out);
    let start = dom.find(r#"<pre id="self-test">"#).unwrap_or_else(|| {
        panic!(
            "Chromium printed no report page:\n{}",
            String::from_utf8_lossy(&out.stderr)
        )
    }) + r#"<pre id="self-test">"#.len();
    let json = &dom[start..start + dom[start..].find("</pre>").unwrap()];
    serde_json::from_str(json).unwrap_or_else(|e| panic!("self-test output {json:?}: {e}"))
}

/// A screenshot of the report, kept beside the test's other outputs for people to look at.
fn screenshot(page: &Path, to: &Path) {
    let out = run_with_limit(
        chromium()
            .arg(format!("--screenshot={}", to.display()))
            .arg("--window-size=1100,1600")
            .arg(format!("file://{}", page.canonicalize().unwrap().display())),
        Duration::from_secs(120),
    );
    assert!(to.exists(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The value of attribute `name` on the first `element` tag of `xml`.
fn attribute(xml: &str, element: &str, name: &str) -> String {
    let tag = &xml[xml.find(&format!("<{element} ")).unwrap()..];
    let tag = &tag[..tag.find('>').unwrap()];
    let value = &tag[tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3..];
    value[..value.find('"').unwrap()].to_owned()
}

/// Blesses [`SUITE`] in `dir`, then changes it so that `teapot` renders differently,
/// `resized` at another size, and adds a test whose scene is missing.
fn broken_suite(dir: &Path) {
    std::fs::write(dir.join("suite.toml"), SUITE).unwrap();
    let blessed = test_cmd(dir).arg("--bless").output().unwrap();
    assert_success(&blessed);
    assert!(
        stdout(&blessed).contains("3 passed, 0 failed"),
        "{}",
        stdout(&blessed)
    );
    let rerun = test_cmd(dir).arg("--jobs").arg("2").output().unwrap();
    assert_success(&rerun);
    let changed = SUITE
        .replace("teapot-gouraud", "teapot-flat")
        .replace("[48, 48]", "[40, 40]");
    std::fs::write(dir.join("suite.toml"), changed + MISSING_SCENE).unwrap();
}

fn report_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("html-report");
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn a_broken_suite_fails_each_test_its_own_way_in_junit_and_html_and_the_rest_still_run() {
    let dir = tempfile::tempdir().unwrap();
    broken_suite(dir.path());
    let html = report_dir();
    let out = assert_exit(
        test_cmd(dir.path())
            .args(["--jobs", "2", "--junit", "report.xml", "--html"])
            .arg(&html),
        3,
    );
    let text = stdout(&out);
    for line in [
        "ok      cube",
        "FAILED  teapot  FLIP mean",
        "FAILED  resized  the golden is 48x48, the render 40x40",
        "FAILED  missing-scene  render failed:",
        "1 passed, 3 failed",
    ] {
        assert!(text.contains(line), "no {line:?} in:\n{text}");
    }

    let junit = dir.path().join("report.xml");
    let xsd = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/junit.xsd");
    let valid = xmllint()
        .arg("--noout")
        .arg("--schema")
        .arg(&xsd)
        .arg(&junit)
        .output()
        .unwrap();
    assert!(
        valid.status.success(),
        "{}",
        String::from_utf8_lossy(&valid.stderr)
    );
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(attribute(&xml, "testsuite", "tests"), "4");
    assert_eq!(attribute(&xml, "testsuite", "failures"), "2");
    assert_eq!(attribute(&xml, "testsuite", "errors"), "1");
    assert!(xml.contains(r#"type="over-threshold""#), "{xml}");
    assert!(
        xml.contains("(max 0.01)"),
        "thresholds in the message: {xml}"
    );
    assert!(xml.contains(r#"type="size-mismatch""#), "{xml}");
    assert!(xml.contains(r#"<error message="render failed:"#), "{xml}");
    assert!(
        xml.contains("ashlight test suite.toml --bless --filter teapot --exact"),
        "{xml}"
    );

    let page = html.join("index.html");
    let found = self_test(&page);
    assert_eq!(found["broken"], serde_json::json!([]), "{found}");
    // cube passed (its golden), teapot (golden, actual, FLIP map), resized (golden,
    // actual side by side), missing-scene (none).
    assert_eq!(found["images"], 6, "{found}");
    assert_eq!(
        found["compares"], 1,
        "only teapot's images are the same size: {found}"
    );
    let toggle = &found["toggles"][0];
    assert_eq!(toggle["name"], "teapot");
    assert_eq!(toggle["first"][0], "golden", "{found}");
    assert_eq!(toggle["first"][1], "inset(0px 0px 0px 100%)", "{found}");
    assert_eq!(toggle["second"][0], "actual", "{found}");
    assert_eq!(toggle["second"][1], "inset(0px 0px 0px 0%)", "{found}");
    let html_text = std::fs::read_to_string(&page).unwrap();
    assert!(!html_text.contains("http://") && !html_text.contains("https://"));
    screenshot(&page, &html.join("screenshot.png"));
    eprintln!("HTML report and its screenshot: {}", html.display());
}

#[test]
fn goldens_from_another_driver_are_a_warning_in_both_reports() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("suite.toml"), SUITE).unwrap();
    assert_success(&test_cmd(dir.path()).arg("--bless").output().unwrap());
    std::fs::write(
        dir.path().join("goldens/DRIVER.txt"),
        "device: Some GPU\ndriver: other\ninfo: Other 1.0\n",
    )
    .unwrap();
    let out = test_cmd(dir.path())
        .args(["--junit", "r.xml", "--html", "html"])
        .output()
        .unwrap();
    assert_success(&out);
    assert!(stdout(&out).contains("warning: the goldens were rendered on Some GPU"));
    let xml = std::fs::read_to_string(dir.path().join("r.xml")).unwrap();
    assert!(
        xml.contains(
            r#"<property name="driver-warning" value="the goldens were rendered on Some GPU"#
        ),
        "{xml}"
    );
    let html = std::fs::read_to_string(dir.path().join("html/index.html")).unwrap();
    assert!(html
        .contains(r#"<p class="banner warning">warning: the goldens were rendered on Some GPU"#));
}

#[test]
fn a_filter_that_matches_nothing_is_a_usage_error_naming_the_tests() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("suite.toml"), SUITE).unwrap();
    let out = assert_exit(test_cmd(dir.path()).args(["--filter", "sphere"]), 2);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            r#"--filter "sphere" matches no test of suite.toml (its tests: cube, teapot, resized)"#
        ),
        "{err}"
    );
    let exact = assert_exit(test_cmd(dir.path()).args(["--filter", "cub", "--exact"]), 2);
    assert!(String::from_utf8_lossy(&exact.stderr).contains("is the name of no test"));
}

#[test]
fn a_closed_standard_output_neither_hangs_nor_stops_the_run() {
    // `ashlight test … | head -1`: the reader goes away before the first line.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("suite.toml"), SUITE).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlight"))
        .current_dir(dir.path())
        .env("ASHLIGHT_VALIDATION", "1")
        .env_remove("CI")
        .args(["test", "suite.toml", "--bless", "--jobs", "2"])
        .args(["--junit", "report.xml"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = wait_with_limit(
        child,
        "ashlight test with its output closed",
        Duration::from_secs(120),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{}: {stderr}", out.status);
    let report = std::fs::read_to_string(dir.path().join("report.xml")).unwrap();
    assert_eq!(attribute(&report, "testsuites", "tests"), "3", "{report}");
}
