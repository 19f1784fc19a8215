//! [`RunConfig`]: how a suite is run — where failure images go, which tests, bless or
//! compare, CI or not, how many at once.

use std::path::PathBuf;

/// How to run a suite.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunConfig {
    /// Where failing tests' actual and difference images go.
    pub out_dir: PathBuf,
    /// Only tests whose names contain this (equal it, with [`RunConfig::exact`]).
    pub filter: Option<String>,
    /// The filter is a whole test name.
    pub exact: bool,
    /// Rewrite goldens (and `DRIVER.txt`) instead of comparing.
    pub bless: bool,
    /// Running in CI: a missing golden is a failure.
    pub ci: bool,
    /// How many tests render at once, each with its own renderer on the one device.
    pub jobs: usize,
}

impl RunConfig {
    /// Compare (no bless, no filter, one job), writing failures under `out_dir`; in CI when
    /// the environment has `CI=true` (or `CI=1`).
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            filter: None,
            exact: false,
            bless: false,
            ci: ci_from_env(),
            jobs: 1,
        }
    }
}

/// Whether `CI` says this is a CI run (`true`/`1`, any case).
pub fn ci_from_env() -> bool {
    std::env::var("CI").is_ok_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}
