//! [`SuiteError`]: what stops a suite from running (a bad manifest, an unreadable golden, a
//! file that cannot be written). A test whose render fails is a failed test, not an error.

use std::path::PathBuf;

/// A suite that cannot run, with the file (and line) at fault.
#[derive(Debug, thiserror::Error)]
pub enum SuiteError {
    /// The manifest is not valid TOML or does not follow the format.
    #[error("{path}:{line}: {message}")]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// The 1-based line the problem is on (0 when unknown).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A PNG could not be decoded or encoded.
    #[error("{path}: {detail}")]
    Image {
        /// The file (or `<png>` for an in-memory image).
        path: PathBuf,
        /// What went wrong.
        detail: String,
    },
    /// A report could not be produced.
    #[error("writing the {what}: {detail}")]
    Report {
        /// Which report.
        what: &'static str,
        /// What went wrong.
        detail: String,
    },
    /// The renderer could not be created or failed outside a test.
    #[error(transparent)]
    Render(#[from] ashlight::Error),
}

impl SuiteError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}
