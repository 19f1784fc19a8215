//! [`GraphError`]: everything a graph declaration or compilation can get wrong.

/// A mistake in a graph, found while declaring passes or compiling; never a panic.
#[derive(Debug, thiserror::Error)]
pub enum GraphError {
    /// A pass reads a resource version that nothing wrote (a transient before any write).
    #[error("pass {pass:?} reads {resource:?}, which nothing has written")]
    ReadBeforeWrite {
        /// The pass.
        pass: String,
        /// The resource.
        resource: String,
    },
    /// A pass writes a version of a resource that is no longer the latest.
    #[error("pass {pass:?} writes {resource:?} version {version}, but version {latest} exists: writes must build on the latest version")]
    StaleVersion {
        /// The pass.
        pass: String,
        /// The resource.
        resource: String,
        /// The version written.
        version: u32,
        /// The latest version.
        latest: u32,
    },
    /// A handle from a different graph.
    #[error("pass {pass:?} uses a handle from another graph")]
    ForeignHandle {
        /// The pass (or `export`).
        pass: String,
    },
    /// Attachments of one pass disagree in extent, sample count or format.
    #[error("pass {pass:?}: attachment {resource:?} conflicts with the pass's other attachments: {detail}")]
    AttachmentConflict {
        /// The pass.
        pass: String,
        /// The attachment.
        resource: String,
        /// What differs.
        detail: String,
    },
    /// One pass uses an image both as an attachment and as a shader input.
    #[error("pass {pass:?} uses {resource:?} both as an attachment and as a shader input")]
    AttachmentAndSampled {
        /// The pass.
        pass: String,
        /// The image.
        resource: String,
    },
    /// One pass uses a resource in two ways that cannot share a layout or a barrier.
    #[error("pass {pass:?} uses {resource:?} as {first} and as {second}")]
    ConflictingAccess {
        /// The pass.
        pass: String,
        /// The resource.
        resource: String,
        /// The first use.
        first: String,
        /// The second use.
        second: String,
    },
    /// A compute pass declared attachments.
    #[error("compute pass {pass:?} declares attachment {resource:?}; only graphics passes have attachments")]
    ComputeAttachment {
        /// The pass.
        pass: String,
        /// The attachment.
        resource: String,
    },
    /// An attachment that is not a single-level, single-layer view.
    #[error("pass {pass:?}: attachment {resource:?} has {mips} mip levels and {layers} layers; attachments need one of each")]
    UnsupportedAttachment {
        /// The pass.
        pass: String,
        /// The image.
        resource: String,
        /// Its mip levels.
        mips: u32,
        /// Its layers.
        layers: u32,
    },
    /// The passes' dependencies form a cycle.
    #[error("the passes form a dependency cycle: {passes}")]
    Cycle {
        /// The passes involved.
        passes: String,
    },
    /// An invalid description (zero size, ...).
    #[error("resource {resource:?}: {detail}")]
    InvalidResource {
        /// The resource.
        resource: String,
        /// What is wrong.
        detail: String,
    },
    /// The device lacks an extension the passes need.
    #[error("{what} need {extension}, which the device does not offer")]
    MissingExtension {
        /// The passes.
        what: &'static str,
        /// The extension.
        extension: &'static str,
    },
    /// A built-in shader does not have what a pass expects of it (a build problem).
    #[error("built-in shader {shader}: {detail}")]
    BuiltinShader {
        /// The shader.
        shader: String,
        /// What is missing or wrong.
        detail: String,
    },
    /// The scene cannot be drawn as given.
    #[error("the scene cannot be drawn: {detail}")]
    Scene {
        /// Why.
        detail: String,
    },
    /// The passes were used out of order (a bug in the caller, reported rather than
    /// panicking).
    #[error("{what} used out of order: {detail}")]
    OutOfOrder {
        /// What was used.
        what: String,
        /// What should have come first.
        detail: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {detail}")]
    File {
        /// The file.
        path: String,
        /// What failed.
        detail: String,
    },
    /// A pass's execute closure failed.
    #[error("pass {pass:?} failed: {source}")]
    Pass {
        /// The pass.
        pass: String,
        /// The cause.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A Vulkan operation failed.
    #[error(transparent)]
    Device(#[from] ashlight_device::DeviceError),
}
