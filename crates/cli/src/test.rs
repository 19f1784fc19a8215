//! `ashlight test`: run a render-test manifest (the format of `tests/render/manifest.toml`)
//! against the user's own scenes and goldens; one line per test, then `N passed, N failed`
//! (`, N missing` when there are any); exit code 0 when all pass, 3 otherwise. `--junit` and
//! `--html` write the reports CI servers and people read (see `docs/render-tests.md`).

use crate::failure::{self, Failure};
use ashlight::Renderer;
use ashlight_device::{Context, ContextDesc, DeviceSelector};
use ashlight_testkit::suite::{
    write_html_report, write_junit, Manifest, Report, RunConfig, Runner, SuiteError,
};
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
    /// Only tests whose names contain this (no test matching is a usage error).
    #[arg(long)]
    filter: Option<String>,
    /// `--filter` names one test exactly.
    #[arg(long, requires = "filter")]
    exact: bool,
    /// Tests rendered at once, each with its own renderer on the one device.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=64))]
    jobs: u16,
    /// Also write a JUnit XML report to this file.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Also write a self-contained HTML report, DIR/index.html.
    #[arg(long, value_name = "DIR")]
    html: Option<PathBuf>,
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
            SuiteError::Io { .. } | SuiteError::Report { .. } => {
                Failure::new(failure::OTHER, e.to_string())
            }
        }
    }
}

/// A usage error when `--filter` selects nothing, naming the tests there are.
fn check_filter(manifest: &Manifest, args: &TestArgs) -> Result<(), Failure> {
    let Some(filter) = &args.filter else {
        return Ok(());
    };
    if manifest.selected(Some(filter), args.exact).next().is_some() {
        return Ok(());
    }
    let names: Vec<&str> = manifest.tests.iter().map(|t| t.name.as_str()).collect();
    let how = if args.exact {
        "is the name of"
    } else {
        "matches"
    };
    Err(Failure::new(
        failure::USAGE,
        format!(
            "--filter {filter:?} {how} no test of {} (its tests: {})",
            args.suite.display(),
            if names.is_empty() {
                "none".to_owned()
            } else {
                names.join(", ")
            }
        ),
    ))
}

/// Prints one line of the run's progress. A closed standard output (`ashlight test … |
/// head`) is no reason to stop: the run goes on, writes its reports and exits as its
/// tests say.
fn say(line: impl std::fmt::Display) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout().lock(), "{line}");
}

/// Writes the reports asked for.
fn write_reports(report: &Report, args: &TestArgs) -> Result<(), Failure> {
    if let Some(path) = &args.junit {
        write_junit(report, path)?;
        say(format_args!("JUnit report: {}", path.display()));
    }
    if let Some(dir) = &args.html {
        let page = write_html_report(report, dir)?;
        say(format_args!("HTML report: {}", page.display()));
    }
    Ok(())
}

/// Runs `ashlight test`.
pub fn run(args: &TestArgs) -> Result<(), Failure> {
    let manifest = Manifest::load(&args.suite)?;
    check_filter(&manifest, args)?;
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
        exact: args.exact,
        bless: args.bless,
        jobs: usize::from(args.jobs),
        ..RunConfig::new(PathBuf::new())
    };
    let report = runner.run_with(&manifest, &config, |r| say(r.line()))?;
    for line in report.closing_lines() {
        say(line);
    }
    write_reports(&report, args)?;
    if report.success() {
        Ok(())
    } else {
        Err(Failure::new(
            failure::OVER_THRESHOLD,
            format!("render tests did not pass: {}", report.summary_line()),
        ))
    }
}
