//! `cargo run --release -p xtask -- suite-bench [JOBS...]`: how long a suite of 100 render
//! tests at 128² takes against what its frames cost. It writes the suite to
//! `target/suite-bench/` (16 built-in scenes × 6 views, 4 of them again with 4× MSAA),
//! blesses it, measures each test's steady frame in this process (the median of five renders
//! with read-back, after a warm-up), the start-up of `ashlight test` (a one-test run less
//! that test's frame), and then the whole suite with `target/release/ashlight test --jobs J`
//! for each J (median of three runs). The goal (docs/performance.md): the suite takes at
//! most 1.3 × the sum of its steady frames plus one start-up.

use ashlight::device::{Context, ContextDesc};
use ashlight_testkit::suite::{Manifest, RunConfig, Runner};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

const VIEWS: [f32; 6] = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0];
const RUNS: usize = 3;

/// The suite's manifest: every built-in from six azimuths, the first four also with MSAA.
fn manifest_text() -> String {
    let mut text = String::from("# Written by `cargo run --release -p xtask -- suite-bench`.\n");
    for (i, builtin) in ashlight::builtin::BUILTINS.iter().enumerate() {
        for azimuth in VIEWS {
            text.push_str(&format!(
                "\n[[test]]\nname = \"{0}-{azimuth}\"\nscene = \"builtin:{0}\"\nsize = [128, 128]\nazimuth = {azimuth}\n",
                builtin.name
            ));
        }
        if i < 4 {
            text.push_str(&format!(
                "\n[[test]]\nname = \"{0}-msaa\"\nscene = \"builtin:{0}\"\nsize = [128, 128]\nmsaa = 4\n",
                builtin.name
            ));
        }
    }
    text
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Wall seconds of `ashlight test ARGS` (the median of [`RUNS`]), failing unless it passes.
fn timed_test_run(bin: &Path, suite: &Path, args: &[&str]) -> Result<f64> {
    let mut walls = Vec::new();
    for _ in 0..RUNS {
        let start = Instant::now();
        let out = Command::new(bin)
            .arg("test")
            .arg(suite)
            .args(args)
            .env("ASHLIGHT_VALIDATION", "0")
            .env_remove("CI")
            .output()?;
        walls.push(start.elapsed().as_secs_f64());
        if !out.status.success() {
            return Err(format!(
                "ashlight test {args:?} failed:\n{}",
                String::from_utf8_lossy(&out.stdout)
            )
            .into());
        }
    }
    Ok(median(walls))
}

/// Each test's steady frame in seconds: render and read back, median of five after one
/// warm-up.
fn steady_frames(manifest: &Manifest) -> Result<Vec<f64>> {
    let desc = ContextDesc {
        validation: false,
        ..ContextDesc::default()
    };
    let mut runner = Runner::new(ashlight::Renderer::with_context(Context::new(desc)?)?);
    let mut frames = Vec::new();
    for test in &manifest.tests {
        let scene = runner.scene(test)?;
        runner.render(test, &scene)?;
        let mut walls = Vec::new();
        for _ in 0..5 {
            let start = Instant::now();
            runner
                .renderer_mut()
                .render(&scene, &test.options, ashlight::Readback::Ldr8)?;
            walls.push(start.elapsed().as_secs_f64());
        }
        frames.push(median(walls));
    }
    Ok(frames)
}

/// Where a one-job run's time goes beyond the frames: tests that are the first of their
/// scene and settings (loading, uploading, compiling pipelines) and the rest, each against
/// its steady frame; and the judging.
fn breakdown(manifest: &Manifest, frames: &[f64], out_dir: &Path) -> Result<()> {
    let desc = ContextDesc {
        validation: false,
        ..ContextDesc::default()
    };
    let mut runner = Runner::new(ashlight::Renderer::with_context(Context::new(desc)?)?);
    let report = runner.run(manifest, &RunConfig::new(out_dir))?;
    let mut seen = std::collections::HashSet::new();
    let (mut first, mut first_frames, mut repeat, mut repeat_frames, mut judge) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut firsts = 0;
    for ((result, test), frame) in report.results.iter().zip(&manifest.tests).zip(frames) {
        let variant = format!("{} {:?}", test.scene, test.settings.msaa);
        if seen.insert(variant) {
            firsts += 1;
            first += result.render_ms / 1e3;
            first_frames += frame;
        } else {
            repeat += result.render_ms / 1e3;
            repeat_frames += frame;
        }
        judge += result.judge_ms / 1e3;
    }
    println!(
        "in process, one job: {firsts} first renders of a scene and settings {first:.3} s (their steady frames {first_frames:.3} s); the other {} renders {repeat:.3} s (steady {repeat_frames:.3} s, {:.2}x); judging {judge:.3} s",
        report.results.len() - firsts,
        repeat / repeat_frames
    );
    Ok(())
}

/// Runs the benchmark; `jobs` lists the `--jobs` values to time (default 1 and 2).
pub fn run(root: &Path, jobs: &[usize]) -> Result<()> {
    let bin = root.join("target/release/ashlight");
    if !bin.is_file() {
        return Err("build the command first: cargo build --release -p ashlight-cli".into());
    }
    let dir = root.join("target/suite-bench");
    std::fs::create_dir_all(&dir)?;
    let suite: PathBuf = dir.join("suite.toml");
    std::fs::write(&suite, manifest_text())?;
    timed_test_run(&bin, &suite, &["--bless"])?;
    let manifest = Manifest::load(&suite)?;
    let frames = steady_frames(&manifest)?;
    let sum: f64 = frames.iter().sum();
    let first = &manifest.tests[0].name;
    let one = timed_test_run(&bin, &suite, &["--filter", first, "--exact"])?;
    let startup = one - frames[0];
    println!(
        "{} tests at 128x128: sum of steady frames {:.3} s (median {:.1} ms), start-up {:.3} s",
        frames.len(),
        sum,
        median(frames.clone()) * 1e3,
        startup
    );
    println!("budget 1.3 x sum + start-up = {:.3} s", 1.3 * sum + startup);
    breakdown(&manifest, &frames, &dir.join("out"))?;
    for j in jobs {
        let wall = timed_test_run(&bin, &suite, &["--jobs", &j.to_string()])?;
        println!(
            "--jobs {j}: {wall:.3} s = start-up + {:.2} x the sum of steady frames",
            (wall - startup) / sum
        );
    }
    Ok(())
}
