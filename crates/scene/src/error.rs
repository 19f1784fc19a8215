//! The one error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong while importing or building a scene.
///
/// Every variant names the file it came from (`file`; `<memory>` for
/// [`Scene::from_slice`](crate::Scene::from_slice) without a path) and, where it applies, the
/// glTF index of the offending mesh, primitive, accessor, buffer, image, material or node.
/// [`SceneError::kind`] gives a stable short name for each variant (used by the broken-file
/// corpus test and handy for command-line tools).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// Reading a file failed.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file that could not be read.
        file: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },

    /// The input holds no bytes at all.
    #[error("{file}: the file is empty")]
    Empty {
        /// The empty file.
        file: PathBuf,
    },

    /// A binary glTF (`.glb`) container is shorter than its header or chunks claim.
    #[error("{file}: truncated binary glTF: {what}")]
    Truncated {
        /// The file.
        file: PathBuf,
        /// What was cut short.
        what: String,
    },

    /// A `.glb` file that does not start with the `glTF` magic.
    #[error("{file}: not a binary glTF file (magic {found:?}, expected \"glTF\")")]
    BadMagic {
        /// The file.
        file: PathBuf,
        /// The first four bytes found.
        found: [u8; 4],
    },

    /// A binary glTF container whose version is not 2, or whose chunks are malformed.
    #[error("{file}: malformed binary glTF: {what}")]
    BadContainer {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        what: String,
    },

    /// The glTF JSON could not be parsed (syntax error or a value of the wrong type).
    #[error("{file}: invalid glTF JSON: {source}")]
    Json {
        /// The file.
        file: PathBuf,
        /// The JSON error, with line and column.
        #[source]
        source: serde_json::Error,
    },

    /// The glTF JSON parsed but breaks the glTF 2.0 rules (dangling indices, missing required
    /// properties, invalid enum values, ...).
    #[error("{file}: invalid glTF: {}", problems.join("; "))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// One line per problem, each naming its JSON path (`meshes[0].primitives[1].indices`).
        problems: Vec<String>,
    },

    /// The file requires a glTF extension that ashlight does not implement.
    #[error("{file}: requires unsupported glTF extension {extension}")]
    UnsupportedExtension {
        /// The file.
        file: PathBuf,
        /// The extension's name, e.g. `KHR_draco_mesh_compression`.
        extension: String,
    },

    /// `LoadOptions::scene` names a scene the file does not have.
    #[error("{file}: scene {scene} requested but the file has {count} scene(s)")]
    NoSuchScene {
        /// The file.
        file: PathBuf,
        /// The requested scene index.
        scene: usize,
        /// How many scenes the file has.
        count: usize,
    },

    /// A buffer could not be resolved (no GLB `BIN` chunk, external file without a base
    /// directory, unreadable file, bad data URI).
    #[error("{file}: buffer {buffer}: {reason}")]
    MissingBuffer {
        /// The file.
        file: PathBuf,
        /// The glTF buffer index.
        buffer: usize,
        /// Why it is missing.
        reason: String,
    },

    /// A buffer holds fewer bytes than its `byteLength`.
    #[error("{file}: buffer {buffer} holds {actual} bytes but declares byteLength {expected}")]
    BufferTooShort {
        /// The file.
        file: PathBuf,
        /// The glTF buffer index.
        buffer: usize,
        /// The declared `byteLength`.
        expected: u64,
        /// The bytes actually present.
        actual: u64,
    },

    /// An `EXT_meshopt_compression` buffer view cannot be decoded.
    #[error("{file}: bufferView {view} (EXT_meshopt_compression): {reason}")]
    CompressedView {
        /// The file.
        file: PathBuf,
        /// The glTF buffer view index.
        view: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A buffer view reaches past the end of its buffer.
    #[error("{file}: bufferView {view} ends at byte {end} but buffer {buffer} holds {len} bytes")]
    ViewOutOfBounds {
        /// The file.
        file: PathBuf,
        /// The glTF buffer view index.
        view: usize,
        /// The buffer it refers to.
        buffer: usize,
        /// One past the view's last byte.
        end: u64,
        /// The buffer's length.
        len: u64,
    },

    /// An accessor's elements (count × stride) overrun its buffer view.
    #[error(
        "{file}: accessor {accessor} needs {needed} bytes of bufferView {view}, which holds {available}"
    )]
    AccessorOutOfBounds {
        /// The file.
        file: PathBuf,
        /// The glTF accessor index.
        accessor: usize,
        /// The buffer view index.
        view: usize,
        /// Bytes the accessor needs (offset + stride × (count − 1) + element size).
        needed: u64,
        /// Bytes the view holds.
        available: u64,
    },

    /// An accessor claims more elements or bytes than the import limits allow.
    #[error("{file}: accessor {accessor} claims {count} elements, over the limit of {limit}")]
    AccessorTooLarge {
        /// The file.
        file: PathBuf,
        /// The glTF accessor index.
        accessor: usize,
        /// The claimed element count.
        count: u64,
        /// The limit it broke (elements).
        limit: u64,
    },

    /// An accessor is malformed or has a type its use does not allow (e.g. `VEC2` positions,
    /// float indices, a byte stride smaller than an element, sparse indices out of range).
    #[error("{file}: accessor {accessor}: {reason}")]
    BadAccessor {
        /// The file.
        file: PathBuf,
        /// The glTF accessor index.
        accessor: usize,
        /// What is wrong.
        reason: String,
    },

    /// A primitive's attributes do not all have the same number of elements.
    #[error(
        "{file}: mesh {mesh} primitive {primitive}: attribute {attribute} has {found} elements, POSITION has {expected}"
    )]
    AttributeCountMismatch {
        /// The file.
        file: PathBuf,
        /// The glTF mesh index.
        mesh: usize,
        /// The primitive's index within the mesh.
        primitive: usize,
        /// The attribute's semantic name.
        attribute: String,
        /// The POSITION count.
        expected: usize,
        /// This attribute's count.
        found: usize,
    },

    /// A vertex index refers past the end of the vertex arrays.
    #[error(
        "{file}: mesh {mesh} primitive {primitive}: index {value} at position {position} is out of range for {vertex_count} vertices"
    )]
    IndexOutOfRange {
        /// The file.
        file: PathBuf,
        /// The glTF mesh index.
        mesh: usize,
        /// The primitive's index within the mesh.
        primitive: usize,
        /// Where in the index array.
        position: usize,
        /// The offending index value.
        value: u32,
        /// The number of vertices.
        vertex_count: usize,
    },

    /// A vertex position is NaN or infinite.
    #[error(
        "{file}: mesh {mesh} primitive {primitive}: vertex {vertex} has a non-finite position"
    )]
    NonFinitePosition {
        /// The file.
        file: PathBuf,
        /// The glTF mesh index.
        mesh: usize,
        /// The primitive's index within the mesh.
        primitive: usize,
        /// The vertex index.
        vertex: usize,
    },

    /// An image could not be found or read.
    #[error("{file}: image {image}: {reason}")]
    MissingImage {
        /// The file.
        file: PathBuf,
        /// The glTF image index.
        image: usize,
        /// Why.
        reason: String,
    },

    /// An image's bytes could not be decoded (corrupt, unsupported format, over the size limits).
    #[error("{file}: image {image}: cannot decode: {reason}")]
    ImageDecode {
        /// The file.
        file: PathBuf,
        /// The glTF image index.
        image: usize,
        /// The decoder's message.
        reason: String,
    },

    /// The node hierarchy is not a forest: a node is its own ancestor or has two parents.
    #[error("{file}: node {node}: {reason}")]
    BadHierarchy {
        /// The file.
        file: PathBuf,
        /// The glTF node index where the problem was found.
        node: usize,
        /// `"is part of a cycle"` or `"has more than one parent"`.
        reason: String,
    },

    /// An animation breaks a rule of glTF 2.0 §3.11: key times not increasing, outputs that
    /// do not fit the property or the interpolation, a channel on a node given by `matrix`.
    #[error("{file}: animation {animation}: {reason}")]
    BadAnimation {
        /// The file.
        file: PathBuf,
        /// The glTF animation index.
        animation: usize,
        /// What is wrong, naming the sampler or channel.
        reason: String,
    },

    /// A skin breaks a rule of glTF 2.0 §3.7.3: a vertex names a joint the skin lacks.
    #[error("{file}: skin {skin}: {reason}")]
    BadSkin {
        /// The file.
        file: PathBuf,
        /// The glTF skin index.
        skin: usize,
        /// What is wrong, naming the mesh and primitive.
        reason: String,
    },

    /// A curves-and-surfaces scene file (`.toml`, docs/curves.md §6) that cannot be read or
    /// breaks a rule.
    #[error("{file}: {reason}")]
    BadCurveFile {
        /// The file.
        file: PathBuf,
        /// What is wrong, naming the item.
        reason: String,
    },

    /// A material's `extras.ashlight` override is malformed.
    #[error("{file}: material {material}: bad extras.ashlight override: {reason}")]
    BadMaterialOverride {
        /// The file.
        file: PathBuf,
        /// The glTF material index.
        material: usize,
        /// What is wrong (from the JSON parser or a range check).
        reason: String,
    },

    /// `LoadOptions::variant` names a material variant the file does not define.
    #[error("{file}: no material variant {variant:?} (the file has: {available})")]
    NoSuchVariant {
        /// The file.
        file: PathBuf,
        /// The name asked for.
        variant: String,
        /// The file's variants, comma separated (or "none").
        available: String,
    },

    /// The importer (or a library it calls) panicked on this file: a bug, reported as a
    /// refusal of the file rather than a crash.
    #[error("{file}: the importer failed on this file ({message}); this is a bug in ashlight")]
    ImporterPanic {
        /// The file.
        file: PathBuf,
        /// The panic's message.
        message: String,
    },

    /// Bézier patch data (the teapot format) could not be parsed.
    #[error("patch data line {line}: {reason}")]
    BadPatchData {
        /// One-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

impl SceneError {
    /// A stable short name for the variant, e.g. `"AccessorOutOfBounds"`.
    pub fn kind(&self) -> &'static str {
        match self {
            SceneError::Io { .. } => "Io",
            SceneError::Empty { .. } => "Empty",
            SceneError::Truncated { .. } => "Truncated",
            SceneError::BadMagic { .. } => "BadMagic",
            SceneError::BadContainer { .. } => "BadContainer",
            SceneError::Json { .. } => "Json",
            SceneError::Invalid { .. } => "Invalid",
            SceneError::UnsupportedExtension { .. } => "UnsupportedExtension",
            SceneError::NoSuchScene { .. } => "NoSuchScene",
            SceneError::MissingBuffer { .. } => "MissingBuffer",
            SceneError::BufferTooShort { .. } => "BufferTooShort",
            SceneError::ViewOutOfBounds { .. } => "ViewOutOfBounds",
            SceneError::CompressedView { .. } => "CompressedView",
            SceneError::AccessorOutOfBounds { .. } => "AccessorOutOfBounds",
            SceneError::AccessorTooLarge { .. } => "AccessorTooLarge",
            SceneError::BadAccessor { .. } => "BadAccessor",
            SceneError::AttributeCountMismatch { .. } => "AttributeCountMismatch",
            SceneError::IndexOutOfRange { .. } => "IndexOutOfRange",
            SceneError::NonFinitePosition { .. } => "NonFinitePosition",
            SceneError::MissingImage { .. } => "MissingImage",
            SceneError::ImageDecode { .. } => "ImageDecode",
            SceneError::BadHierarchy { .. } => "BadHierarchy",
            SceneError::BadAnimation { .. } => "BadAnimation",
            SceneError::BadSkin { .. } => "BadSkin",
            SceneError::BadCurveFile { .. } => "BadCurveFile",
            SceneError::BadMaterialOverride { .. } => "BadMaterialOverride",
            SceneError::NoSuchVariant { .. } => "NoSuchVariant",
            SceneError::ImporterPanic { .. } => "ImporterPanic",
            SceneError::BadPatchData { .. } => "BadPatchData",
        }
    }
}
