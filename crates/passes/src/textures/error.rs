//! [`TextureError`]: what uploading textures or preparing environment maps can get wrong.

use ash::vk;
use std::path::PathBuf;

/// A failure of texture upload or environment-map preparation; never a panic.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// A texture's pixels do not match its size (they must be `width × height × 4` bytes).
    #[error("texture {name:?}: {detail}")]
    InvalidTexture {
        /// The texture's name, or its index when it has none.
        name: String,
        /// What is wrong.
        detail: String,
    },
    /// A format lacks a feature a pass needs (mip generation by blits, sampling, storage).
    #[error("format {format:?} lacks {missing} on this device")]
    UnsupportedFormat {
        /// The format.
        format: vk::Format,
        /// The missing format features.
        missing: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A Radiance `.hdr` file (or an in-memory equirectangular image) is not usable.
    #[error("environment {name}: {detail}")]
    BadEnvironment {
        /// The file or image name.
        name: String,
        /// What is wrong.
        detail: String,
    },
    /// The device lacks an extension the passes need.
    #[error("{what} needs {extension}")]
    MissingExtension {
        /// The pass or resource.
        what: &'static str,
        /// The extension.
        extension: &'static str,
    },
    /// A built-in shader lacks an expected entry point (a build problem).
    #[error("built-in shader {shader} has no entry point {entry:?}")]
    MissingEntryPoint {
        /// The shader module.
        shader: String,
        /// The entry point.
        entry: &'static str,
    },
    /// A built-in shader could not be specialized (a build problem).
    #[error(transparent)]
    Shader(Box<ashlight_shaders::ShaderError>),
    /// A Vulkan operation failed.
    #[error(transparent)]
    Device(#[from] ashlight_device::DeviceError),
}

/// The render passes that use the texture code's compute kernels (passes/image_pass.rs)
/// report its errors as theirs.
impl From<TextureError> for ashlight_graph::GraphError {
    fn from(e: TextureError) -> Self {
        use ashlight_graph::GraphError as G;
        match e {
            TextureError::Device(e) => G::Device(e),
            TextureError::Shader(e) => G::BuiltinShader {
                shader: "a texture compute kernel".into(),
                detail: e.to_string(),
            },
            TextureError::MissingExtension { what, extension } => {
                G::MissingExtension { what, extension }
            }
            TextureError::MissingEntryPoint { shader, entry } => G::BuiltinShader {
                shader,
                detail: format!("no entry point {entry:?}"),
            },
            other => G::Scene {
                detail: other.to_string(),
            },
        }
    }
}
