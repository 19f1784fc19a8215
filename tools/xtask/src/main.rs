//! Developer tasks: `cargo run -p xtask -- bless [FILTER]` re-renders the render-test suite
//! (`tests/render/manifest.toml`) with the same runner as its test and rewrites the goldens
//! and `DRIVER.txt` for review in `git diff`; `cargo run -p xtask -- render-tests [FILTER]`
//! compares without writing goldens.

use ashlight::device::{Context, ContextDesc};
use ashlight_testkit::suite::{Manifest, RunConfig, Runner};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage: cargo run -p xtask -- bless [FILTER] | render-tests [FILTER]";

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
