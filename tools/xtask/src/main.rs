//! Developer tasks: `cargo run -p xtask -- bless [FILTER]` re-renders the render-test suite
//! (`tests/render/manifest.toml`) with the same runner as its test and rewrites the goldens
//! and `DRIVER.txt` for review in `git diff`; `cargo run -p xtask -- render-tests [FILTER]`
//! compares without writing goldens; `cargo run --release -p xtask -- suite-bench [JOBS...]`
//! times a 100-test suite against the sum of its frames (see `suite_bench.rs`);
//! `cargo run --release -p xtask -- skinning-bench [VERTICES]` times the deformation pass
//! (`skinning_bench.rs`).

mod skinning_bench;
mod suite_bench;

use ashlight::device::{Context, ContextDesc};
use ashlight_testkit::suite::{Manifest, RunConfig, Runner};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str =
    "usage: cargo run -p xtask -- bless [FILTER] | render-tests [FILTER] | suite-bench [JOBS...] | skinning-bench [VERTICES]";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn suite(bless: bool, filter: Option<String>) -> Result<bool, Box<dyn std::error::Error>> {
    let root = workspace_root();
    let manifest = Manifest::load(&root.join("tests/render/manifest.toml"))?;
    let mut runner = Runner::new(ashlight::Renderer::with_context(Context::new(
        ContextDesc::for_tests(),
    )?)?);
    let config = RunConfig {
        filter,
        bless,
        ..RunConfig::new(root.join("target/render-tests"))
    };
    if bless && config.ci {
        return Err("refusing to bless goldens in CI (CI=true)".into());
    }
    let report = runner.run_with(&manifest, &config, |r| println!("{}", r.line()))?;
    for line in report.closing_lines() {
        println!("{line}");
    }
    println!("({:.1} s)", report.elapsed.as_secs_f64());
    Ok(report.success())
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (task, filter) = (args.next(), args.next());
    if task.as_deref() == Some("skinning-bench") {
        let Ok(vertices) = filter.as_deref().unwrap_or("100000").parse::<usize>() else {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        };
        return match skinning_bench::run(vertices) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask: error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    if task.as_deref() == Some("suite-bench") {
        let jobs: Result<Vec<usize>, _> = filter
            .iter()
            .cloned()
            .chain(args)
            .map(|j| j.parse())
            .collect();
        let Ok(mut jobs) = jobs else {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        };
        if jobs.is_empty() {
            jobs = vec![1, 2];
        }
        return match suite_bench::run(&workspace_root(), &jobs) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask: error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    if args.next().is_some() {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    }
    let bless = match task.as_deref() {
        Some("bless") => true,
        Some("render-tests") => false,
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match suite(bless, filter) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(3),
        Err(e) => {
            eprintln!("xtask: error: {e}");
            ExitCode::FAILURE
        }
    }
}
