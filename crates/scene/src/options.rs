//! Import options and limits.

use crate::normals::NormalWeighting;

/// Options for [`Scene::load`](crate::Scene::load) and
/// [`Scene::from_slice`](crate::Scene::from_slice).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// Which glTF scene to load; `None` loads the file's default scene (`scene`), else its
    /// first scene, else every parentless node.
    pub scene: Option<usize>,
    /// How to compute normals for triangle primitives that have none. `true` (the default,
    /// as glTF 2.0 requires and docs/equations.md §S3.12 repeats) gives flat per-face normals by
    /// splitting every triangle into its own vertices; `false` averages the face normals
    /// around each shared vertex index with [`LoadOptions::normal_weighting`].
    pub flat_normals: bool,
    /// The weighting used for smooth normals when `flat_normals` is `false`
    /// (default [`NormalWeighting::Area`], the common "area-weighted" average).
    pub normal_weighting: NormalWeighting,
    /// Generate MikkTSpace tangents for normal-mapped primitives that have none (default on).
    pub generate_tangents: bool,
    /// Decode several images at once, and beside the meshes, on the rayon thread pool
    /// (default on).
    pub parallel_images: bool,
    /// The largest accepted image width or height in pixels (default 16384).
    pub max_image_dimension: u32,
    /// The most bytes one image decode may allocate (default 1 GiB).
    pub max_image_bytes: u64,
    /// The most elements any accessor may claim (default 2²⁶). Accessors backed by a buffer
    /// view are also checked against the view's real length before anything is allocated.
    pub max_accessor_elements: u64,
    /// The folder tree external URIs (buffers, images) must resolve inside — after
    /// percent-decoding, `..` and symlinks; absolute paths are always refused. `None` (the
    /// default): the glTF file's own folder. Widen it for models that keep their textures
    /// beside, not below, the file.
    pub asset_root: Option<std::path::PathBuf>,
    /// The material variant (`KHR_materials_variants`) to draw, by name; `None`: every
    /// primitive's default material. A name the file does not define is an error.
    pub variant: Option<String>,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            scene: None,
            flat_normals: true,
            normal_weighting: NormalWeighting::Area,
            generate_tangents: true,
            parallel_images: true,
            max_image_dimension: 16384,
            max_image_bytes: 1 << 30,
            max_accessor_elements: 1 << 26,
            asset_root: None,
            variant: None,
        }
    }
}
