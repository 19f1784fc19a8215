//! `ashlight test`: run a render-test manifest (the format of `tests/render/manifest.toml`)
//! against the user's own scenes and goldens; one line per test, then `N passed, N failed`
//! (`, N missing` when there are any); exit code 0 when all pass, 3 otherwise.

use crate::failure::{self, Failure};
use ashlight::Renderer;
use ashlight_device::{Context, ContextDesc, DeviceSelector};
use ashlight_testkit::suite::{Manifest, RunConfig, Runner, SuiteError};
use std::path::PathBuf;

/// Arguments of `ashlight test`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Scene paths and the goldens folder (key `goldens`, default `goldens`) are relative to the
manifest. A missing golden fails when CI=true; otherwise it is reported as missing and
--bless creates it. Failing tests write NAME.actual.png and NAME.flip.png to --out.")]
pub struct TestArgs {
    /// The manifest (TOML).
    suite: PathBuf,
    /// Re-render and rewrite the goldens (and DRIVER.txt) instead of comparing.
    #[arg(long)]
    bless: bool,
    /// Only tests whose names contain this.
    #[arg(long)]
    filter: Option<String>,
    /// Where failing tests' images go (default: render-test-output/ beside the manifest).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Vulkan device by name substring or index (default: ASHLIGHT_DEVICE, else the best).
    #[arg(long)]
    device: Option<String>,
    /// Enable the Khronos validation layer (default: ASHLIGHT_VALIDATION).
    #[arg(long)]
    validation: bool,
}

impl From<SuiteError> for Failure {
    fn from(e: SuiteError) -> Self {
        match e {
            SuiteError::Render(e) => e.into(),
            SuiteError::Manifest { .. } | SuiteError::Image { .. } => {
                Failure::new(failure::BAD_INPUT, e.to_string())
            }
            SuiteError::Io { .. } => Failure::new(failure::OTHER, e.to_string()),
        }
    }
}

/// Runs `ashlight test`.
pub fn run(args: &TestArgs) -> Result<(), Failure> {
    let manifest = Manifest::load(&args.suite)?;
    let mut desc = ContextDesc::default();
    if let Some(d) = &args.device {
        desc.device = DeviceSelector::parse(d);
    }
    if args.validation {
        desc.validation = true;
    }
    let mut runner = Runner::new(Renderer::with_context(Context::new(desc)?)?);
    let config = RunConfig {
        out_dir: args
            .out
            .clone()
            .unwrap_or_else(|| manifest.dir.join("render-test-output")),
        filter: args.filter.clone(),
        bless: args.bless,
        ..RunConfig::new(PathBuf::new())
    };
    let report = runner.run_with(&manifest, &config, |r| println!("{}", r.line()))?;
    for line in report.closing_lines() {
        println!("{line}");
    }
    if report.success() {
        Ok(())
    } else {
        Err(Failure::new(
            failure::OVER_THRESHOLD,
            format!("render tests did not pass: {}", report.summary_line()),
        ))
    }
}
