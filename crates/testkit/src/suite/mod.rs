//! The render-test suite: a TOML manifest of scenes, render settings and per-test
//! thresholds; goldens as PNGs beside it; a [`Runner`] that renders every test with one
//! [`Renderer`](ashlight::Renderer), compares it with its golden by FLIP (and, where a test asks
//! for it, an exact per-pixel check), blesses new goldens, writes the actual and difference
//! images of a failing test, and a [`Report`] with one line per test and a summary.
//!
//! The same runner serves the repository's own suite (`tests/render/manifest.toml`, the
//! `render_suite` test and `cargo run -p xtask -- bless`) and users' suites
//! (`ashlight test SUITE.toml`).
//!
//! ```no_run
//! use ashlight_testkit::suite::{Manifest, RunConfig, Runner};
//! let manifest = Manifest::load(std::path::Path::new("tests/render/manifest.toml"))?;
//! let mut runner = Runner::new(ashlight::Renderer::new()?);
//! let report = runner.run(&manifest, &RunConfig::new("target/render-tests"))?;
//! println!("{}", report.summary_line());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod compare;
mod config;
mod driver;
mod error;
mod flip;
mod html;
mod image;
mod judge;
mod junit;
mod manifest;
mod report;
mod runner;
mod settings;

pub use compare::{compare, Comparison, Thresholds};
pub use config::{ci_from_env, RunConfig};
pub use driver::{DriverRecord, DRIVER_FILE};
pub use error::SuiteError;
pub use flip::{flip, FlipResult};
pub use html::{html_page, write_html_report, HTML_FILE};
pub use image::Rgba8Image;
pub use judge::{judge, Judged};
pub use junit::{junit_xml, write_junit};
pub use manifest::{Manifest, SceneSource, TestCase, MAX_SIZE};
pub use report::{FailureKind, Outcome, Report, TestResult};
pub use runner::Runner;
pub use settings::Settings;
