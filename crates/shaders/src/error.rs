//! [`ShaderError`]: a WGSL problem with the file, line and column it is at.
//!
//! This file is compiled twice: into the library and into its build script.

/// What went wrong with a shader, and where.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShaderError {
    /// The WGSL does not parse.
    #[error("{file}:{line}:{column}: WGSL parse error: {message}")]
    Parse {
        /// The file (after resolving includes: the included file).
        file: String,
        /// 1-based line in that file.
        line: u32,
        /// 1-based column.
        column: u32,
        /// naga's message.
        message: String,
    },
    /// The module parses but naga's validator rejects it.
    #[error("{file}:{line}:{column}: WGSL validation error: {message}")]
    Validation {
        /// The file.
        file: String,
        /// 1-based line (0 when naga gives no location).
        line: u32,
        /// 1-based column.
        column: u32,
        /// naga's message, with its causes.
        message: String,
    },
    /// An `#include` names a file that does not exist, or includes form a cycle.
    #[error("{file}:{line}: {message}")]
    Include {
        /// The file with the directive.
        file: String,
        /// Its line.
        line: u32,
        /// What is wrong.
        message: String,
    },
    /// naga could not write SPIR-V for an entry point.
    #[error("{file}: SPIR-V generation for entry point {entry_point:?} failed: {message}")]
    Spirv {
        /// The module.
        file: String,
        /// The entry point.
        entry_point: String,
        /// naga's message.
        message: String,
    },
    /// An `override` constant was given a value it cannot take, or one the module lacks.
    #[error("{file}: pipeline constants: {message}")]
    Override {
        /// The module.
        file: String,
        /// naga's message.
        message: String,
    },
    /// The shader needs more push-constant bytes than the portable limit.
    #[error("{file}: entry point {entry_point:?} uses {size} bytes of push constants; the limit is {limit}")]
    PushConstantsTooLarge {
        /// The module.
        file: String,
        /// The entry point.
        entry_point: String,
        /// Bytes it uses.
        size: u32,
        /// The limit (128 on lavapipe, and the Vulkan minimum).
        limit: u32,
    },
}

impl ShaderError {
    /// The 1-based line the error is at (0 when unknown).
    pub fn line(&self) -> u32 {
        match self {
            ShaderError::Parse { line, .. }
            | ShaderError::Validation { line, .. }
            | ShaderError::Include { line, .. } => *line,
            _ => 0,
        }
    }

    /// The file the error is in.
    pub fn file(&self) -> &str {
        match self {
            ShaderError::Parse { file, .. }
            | ShaderError::Validation { file, .. }
            | ShaderError::Include { file, .. }
            | ShaderError::Spirv { file, .. }
            | ShaderError::Override { file, .. }
            | ShaderError::PushConstantsTooLarge { file, .. } => file,
        }
    }
}
