//! The render-test suite (`tests/render/manifest.toml`) on lavapipe with validation and
//! synchronization validation: every test against its golden, byte-exact determinism within
//! and across processes, a changed material constant rejected, and the missing-golden and
//! bless behaviour.

use ashlight::device::{Context, ContextDesc};
use ashlight_testkit::suite::{
    judge, write_html_report, write_junit, DriverRecord, Manifest, Outcome, Rgba8Image, RunConfig,
    Runner, TestCase,
};
use std::path::{Path, PathBuf};

/// Set in the child process of the determinism test: where it writes its PNG.
const CHILD_OUT: &str = "ASHLIGHT_RENDER_SUITE_CHILD_OUT";
/// The test the determinism check renders.
const DETERMINISM_TEST: &str = "tori";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn manifest() -> Manifest {
    Manifest::load(&root().join("tests/render/manifest.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn runner() -> Runner {
    let ctx = Context::new(ContextDesc::for_tests())
        .unwrap_or_else(|e| panic!("render tests need lavapipe and validation layers: {e}"));
    Runner::new(ashlight::Renderer::with_context(ctx).unwrap())
}

fn out_dir(sub: &str) -> PathBuf {
    root().join("target/render-tests").join(sub)
}

fn test_case<'a>(manifest: &'a Manifest, name: &str) -> &'a TestCase {
    manifest
        .tests
        .iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("the manifest has no test {name:?}"))
}

fn assert_no_validation_errors(runner: &Runner) {
    let v = runner.renderer().context().validation();
    assert_eq!(
        v.errors(),
        0,
        "validation errors:\n{}",
        v.messages().join("\n")
    );
}

#[test]
fn every_test_in_the_manifest_matches_its_golden() {
    let manifest = manifest();
    let mut runner = runner();
    let config = RunConfig::new(out_dir(""));
    let report = runner
        .run_with(&manifest, &config, |r| eprintln!("{}", r.line()))
        .unwrap_or_else(|e| panic!("{e}"));
    for line in report.closing_lines() {
        eprintln!("{line}");
    }
    eprintln!("suite wall time {:.2} s", report.elapsed.as_secs_f64());
    // The reports a CI keeps: target/render-tests/{junit.xml,html/index.html}.
    write_junit(&report, &out_dir("junit.xml")).unwrap_or_else(|e| panic!("{e}"));
    let page = write_html_report(&report, &out_dir("html")).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "reports: {} and {}",
        out_dir("junit.xml").display(),
        page.display()
    );
    assert_eq!(report.results.len(), manifest.tests.len());
    let failures: Vec<String> = report
        .results
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Failed { .. }))
        .map(|r| r.line())
        .collect();
    assert!(
        failures.is_empty() && report.validation_errors == 0,
        "{}\n{}\n{}",
        failures.join("\n"),
        report.closing_lines().join("\n"),
        if config.ci {
            ""
        } else {
            "(outside CI a missing golden is reported, not failed)"
        }
    );
    assert_no_validation_errors(&runner);
}

#[test]
fn renders_are_byte_identical_twice_in_one_process_and_in_another() {
    let manifest = manifest();
    let test = test_case(&manifest, DETERMINISM_TEST);
    let mut runner = runner();
    let scene = runner.scene(test).unwrap();
    if let Some(path) = std::env::var_os(CHILD_OUT) {
        // The second process: render once and hand the bytes back.
        let (_, png) = runner.render(test, &scene).unwrap();
        std::fs::write(path, png).unwrap();
        assert_no_validation_errors(&runner);
        return;
    }
    let (_, first) = runner.render(test, &scene).unwrap();
    let (_, second) = runner.render(test, &scene).unwrap();
    assert!(first == second, "two renders in one process differ");

    let dir = tempfile::tempdir().unwrap();
    let child_png = dir.path().join("child.png");
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "renders_are_byte_identical_twice_in_one_process_and_in_another",
            "--test-threads=1",
        ])
        .env(CHILD_OUT, &child_png)
        .status()
        .unwrap();
    assert!(status.success(), "the child process failed: {status}");
    let third = std::fs::read(&child_png).unwrap();
    assert!(first == third, "a render in a second process differs");

    // On the driver the goldens were made with, the golden has the very same pixels (its
    // bytes depend on the PNG encoder's version and settings too).
    if DriverRecord::read(&manifest.goldens_dir).unwrap() == Some(runner.driver()) {
        if let Ok(golden) = std::fs::read(manifest.golden_path(test)) {
            let pixels = |png: &[u8]| Rgba8Image::decode_png(png, Path::new("png")).unwrap();
            assert!(
                pixels(&golden) == pixels(&first),
                "the render differs from its golden's pixels"
            );
        }
    }
    assert_no_validation_errors(&runner);
}

/// Renders `name` with one material constant changed and asserts the suite rejects it.
fn assert_rejected(
    runner: &mut Runner,
    manifest: &Manifest,
    name: &str,
    change: impl FnOnce(&mut ashlight::RenderScene),
) {
    let test = test_case(manifest, name);
    let golden = manifest.golden_path(test);
    assert!(
        golden.exists(),
        "{}: no golden; run `cargo run -p xtask -- bless`",
        golden.display()
    );
    let mut scene = runner.scene(test).unwrap();
    change(&mut scene);
    let (image, png) = runner.render(test, &scene).unwrap();
    let config = RunConfig::new(out_dir("must-fail"));
    let judged = judge(manifest, test, &image, &png, &config).unwrap();
    match judged.outcome {
        Outcome::Failed {
            comparison: Some(c),
            ..
        } => {
            eprintln!("{name} with a changed material: {}", c.figures());
            let written = [judged.actual, judged.difference];
            assert!(
                written
                    .iter()
                    .all(|p| p.as_ref().is_some_and(|p| p.exists())),
                "the actual and FLIP images are written: {written:?}"
            );
        }
        other => panic!("{name}: a changed material was not rejected: {other:?}"),
    }
}

#[test]
fn a_changed_material_constant_is_rejected() {
    let manifest = manifest();
    let mut runner = runner();
    // The teapot's specular exponent 30 → 45.
    assert_rejected(&mut runner, &manifest, "teapot-gouraud-specular", |s| {
        s.materials[0].phong.shininess = 45.0;
    });
    // The gold torus's Cook-Torrance roughness m 0.4 → 0.3.
    assert_rejected(&mut runner, &manifest, "tori", |s| {
        s.materials[0].cook_torrance.m = 0.3;
    });
    assert_no_validation_errors(&runner);
}

#[test]
fn a_missing_golden_fails_in_ci_is_reported_outside_and_bless_creates_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("suite.toml");
    std::fs::write(
        &path,
        "[[test]]\nname = \"cube\"\nscene = \"builtin:cube-face-normals\"\nsize = [32, 32]\n",
    )
    .unwrap();
    let manifest = Manifest::load(&path).unwrap();
    let mut runner = runner();
    let config = |ci, bless| RunConfig {
        out_dir: dir.path().join("out"),
        bless,
        ci,
        ..RunConfig::new(dir.path().join("out"))
    };

    let in_ci = runner.run(&manifest, &config(true, false)).unwrap();
    assert_eq!(in_ci.summary_line(), "0 passed, 1 failed");
    assert!(!manifest.golden_path(&manifest.tests[0]).exists());

    let outside = runner.run(&manifest, &config(false, false)).unwrap();
    assert_eq!(outside.summary_line(), "0 passed, 0 failed, 1 missing");
    assert!(!outside.success());
    assert!(
        outside.driver_warning.is_some(),
        "no DRIVER.txt is reported"
    );
    assert!(dir.path().join("out/cube.actual.png").exists());

    let blessed = runner.run(&manifest, &config(false, true)).unwrap();
    assert_eq!(blessed.summary_line(), "1 passed, 0 failed");
    assert_eq!(
        DriverRecord::read(&manifest.goldens_dir).unwrap(),
        Some(runner.driver())
    );

    let again = runner.run(&manifest, &config(true, false)).unwrap();
    assert_eq!(again.summary_line(), "1 passed, 0 failed");
    assert!(again.success() && again.driver_warning.is_none());
    match &again.results[0].outcome {
        Outcome::Passed(c) => assert_eq!((c.flip.mean, c.max_abs_diff), (0.0, 0)),
        other => panic!("{other:?}"),
    }
    assert_no_validation_errors(&runner);
}
