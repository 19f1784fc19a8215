//! The course's lighting as explicit graph passes (docs/equations.md): shadow maps, planar
//! projected shadows, Phong (flat, Gouraud, Phong shading), Cook-Torrance, the glTF BRDF,
//! MSAA and the tone-map compute pass.
//!
//! Use: upload a [`GpuScene`], make a [`LightingRenderer`], then per frame
//! [`LightingRenderer::prepare_frame`] and [`LightingRenderer::add_passes`] into a
//! [`crate::Graph`]; once the frame has finished, [`LightingRenderer::frame_finished`] lets
//! later frames of the same scene and lights keep its shadow maps (shadow_maps.rs).

mod deferred;
mod frame;
mod gpu_types;
mod lights;
mod pipelines;
mod scene;
mod screen;
mod settings;
mod shadow_maps;
mod specialization;
mod tonemap;
mod tonemap_curves;

pub use frame::{AovTargets, Camera, FrameTargets, LightingRenderer, PreparedFrame};
pub use gpu_types::{GpuDraw, GpuFrame, GpuLight, GpuMaterial, MAX_LIGHTS};
pub use lights::{
    directional_shadow, planar_shadow_allowed, planar_shadow_matrix, point_shadow, spot_shadow,
    LightDesc, LightKind, ShadowCamera,
};
pub use pipelines::{
    AOV_DEPTH_FORMAT, AOV_FORMATS, DEPTH_FORMAT, HDR_FORMAT, LDR_FORMAT, SHADOW_FORMAT,
};
pub use scene::{
    gpu_material, DrawItem, GpuScene, MeshVertex, PendingScene, SceneLayout, SceneObject,
};
pub use settings::{
    LightingSettings, MsaaShading, PhongMode, ShadingModel, ShadowSettings, ShadowTechniques,
    SpecularForm, Tonemap, DEFERRED_MIN_TEXTURE_SAMPLES,
};
pub use tonemap::{DrawnRegion, TonemapOutput, TonemapParams};
