//! `ashlight-passes`: the course's lighting as explicit passes of an `ashlight-graph` render
//! graph (docs/equations.md, docs/architecture.md): shadow maps, planar projected shadows,
//! Phong (flat, Gouraud, Phong shading), Cook-Torrance, the glTF BRDF, MSAA, the tone-map
//! compute pass — and what they draw with: the scene on the GPU, its textures and
//! environment maps ([`textures`]) and the pipeline cache on disk ([`pipeline_cache`]).
//! The graph core knows nothing of scenes; this crate is where scenes meet it.
//!
//! Use: upload a [`GpuScene`], make a [`LightingRenderer`], then per frame
//! [`LightingRenderer::prepare_frame`] and [`LightingRenderer::add_passes`] into an
//! [`ashlight_graph::Graph`]; once the frame has finished,
//! [`LightingRenderer::frame_finished`] lets later frames of the same scene and lights keep
//! its shadow maps (shadow_map.rs).
//!
//! The modules, by job:
//! - the passes, one file each: `shadow_map`, `forward` (with `shadow_projection` and
//!   `skybox` drawn inside it), `deferred/` (visibility, overlay, classify, shade), `aov`,
//!   `debug_normals`, `floor`, `tonemap`, and `image_pass` (resolve, downsample);
//! - what they share: `frame_resources` (the read-only context), `frame_plan` (the
//!   prepared frame), `scene_set` and `scene_bindings` (set 0 by name), `draw`,
//!   `forward_draw`, `pipeline_recipe` and `pipelines` (pipelines by key), `specialization`;
//! - the frame's composition: `renderer`;
//! - the scene on the GPU and the lights: `scene`, `gpu_types`, `lights`, `screen`,
//!   `settings`, `camera`;
//! - textures, mipmaps and environment maps: `textures/`; the option enums' names:
//!   `option_enum`.
#![deny(missing_docs)]

mod option_enum;
pub mod pipeline_cache;
pub mod textures;

mod aov;
mod camera;
mod debug_normals;
mod deferred;
mod deform;
mod draw;
mod floor;
mod formats;
mod forward;
mod forward_draw;
mod frame_plan;
mod frame_resources;
mod gpu_types;
mod image_pass;
mod image_pipelines;
mod lights;
mod pipeline_recipe;
mod pipelines;
mod renderer;
mod scene;
mod scene_bindings;
mod scene_set;
mod screen;
mod settings;
mod shadow_map;
mod shadow_projection;
mod skybox;
mod specialization;
mod tonemap;
mod tonemap_curves;

pub use aov::AovTargets;
pub use camera::{Camera, LookAt};
pub use formats::{
    AOV_DEPTH_FORMAT, AOV_FORMATS, DEPTH_FORMAT, HDR_FORMAT, LDR_FORMAT, SHADOW_FORMAT,
};
pub use frame_plan::PreparedFrame;
pub use gpu_types::{GpuDraw, GpuFrame, GpuLight, GpuMaterial, MAX_LIGHTS};
pub use lights::{
    directional_shadow, planar_shadow_allowed, planar_shadow_matrix, point_shadow, spot_shadow,
    LightDesc, LightKind, ShadowCamera,
};
pub use renderer::{FrameTargets, LightingRenderer};
pub use scene::{
    gpu_material, Deformable, DrawItem, DrawTopology, GpuScene, MeshVertex, ObjectPose,
    PendingScene, SceneInput, SceneLayout, SceneObject,
};
pub use settings::{
    LightingSettings, MsaaShading, PhongMode, ShadingModel, ShadowSettings, ShadowTechniques,
    SpecularForm, Tonemap, Viewer, DEFERRED_MIN_TEXTURE_SAMPLES,
};
pub use tonemap::{DrawnRegion, TonemapOutput, TonemapParams};
