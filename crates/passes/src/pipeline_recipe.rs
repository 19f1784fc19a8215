//! How a pass describes its pipelines: a [`PipelineKey`] of its own type whose
//! [`PipelineKey::recipe`] names the shader entry points and the fixed-function state, the
//! type-erased keys the cache stores (`pipelines.rs`), and the fixed-function states the
//! scene passes share.

use super::formats::{AOV_DEPTH_FORMAT, DEPTH_FORMAT, HDR_FORMAT};
use ash::vk;
use ashlight_device::{Blend, DepthState, GraphicsPipelineDesc};
use ashlight_shaders::ShaderModule;
use std::any::Any;
use std::hash::{Hash, Hasher};

/// The dynamic state of the pipelines drawn inside the forward pass (forward draws, planar
/// shadows, the skybox), which set it draw by draw.
pub(super) const FORWARD_DYNAMIC: [vk::DynamicState; 9] = [
    vk::DynamicState::CULL_MODE,
    vk::DynamicState::FRONT_FACE,
    vk::DynamicState::DEPTH_BIAS,
    vk::DynamicState::DEPTH_BIAS_ENABLE,
    vk::DynamicState::STENCIL_TEST_ENABLE,
    vk::DynamicState::STENCIL_OP,
    vk::DynamicState::STENCIL_COMPARE_MASK,
    vk::DynamicState::STENCIL_WRITE_MASK,
    vk::DynamicState::STENCIL_REFERENCE,
];

/// A scene pipeline as its pass describes it.
pub(super) struct PipelineRecipe {
    /// The built-in shader (one of the scene shaders).
    pub(super) shader: &'static ShaderModule,
    /// Its vertex entry point.
    pub(super) vertex: &'static str,
    /// Its fragment entry point (none for depth-only passes).
    pub(super) fragment: Option<&'static str>,
    /// Values of the shader's `override` constants, for which its SPIR-V is specialized
    /// (`None`: the built-in SPIR-V with the defaults).
    pub(super) constants: Option<Vec<(&'static str, f64)>>,
    /// Reads the scene's vertex buffer (else it makes its vertices, e.g. a full-screen
    /// triangle).
    pub(super) scene_vertices: bool,
    /// Has the frame's sample count (else one sample).
    pub(super) multisampled: bool,
    /// The fixed-function state; its name, shader stages, vertex input and samples are
    /// filled in from the fields above.
    pub(super) state: GraphicsPipelineDesc<'static>,
}

/// The dynamic state of pipelines that set each draw's facing (cull mode, front face).
pub(super) const FACING_DYNAMIC: [vk::DynamicState; 2] =
    [vk::DynamicState::CULL_MODE, vk::DynamicState::FRONT_FACE];

impl PipelineRecipe {
    /// `shader`'s `vs_main` and `fs_main` over the scene's vertices, with the frame's
    /// samples, the built-in SPIR-V and `state`.
    pub(super) fn scene(
        shader: &'static ShaderModule,
        state: GraphicsPipelineDesc<'static>,
    ) -> Self {
        Self {
            shader,
            vertex: "vs_main",
            fragment: Some("fs_main"),
            constants: None,
            scene_vertices: true,
            multisampled: true,
            state,
        }
    }

    /// `shader`'s `vs_main` and `fs_main` over the scene's vertices, one sample per pixel,
    /// into `targets` with a depth test (`AOV_DEPTH_FORMAT`) and per-draw facing: the
    /// pipeline of a pass that looks at the scene's surfaces rather than lights them.
    pub(super) fn single_sample_scene(
        shader: &'static ShaderModule,
        targets: &'static [(vk::Format, Blend)],
    ) -> Self {
        Self {
            multisampled: false,
            ..Self::scene(
                shader,
                GraphicsPipelineDesc {
                    depth: depth_test(vk::CompareOp::LESS, true),
                    color_attachments: targets,
                    depth_format: Some(AOV_DEPTH_FORMAT),
                    extra_dynamic_states: &FACING_DYNAMIC,
                    ..Default::default()
                },
            )
        }
    }
}

/// A depth test with `compare`, writing the depth when `write`.
pub(super) fn depth_test(compare: vk::CompareOp, write: bool) -> Option<DepthState> {
    Some(DepthState { compare, write })
}

/// The frame's HDR colour as a pipeline's one target, blended `blend`.
pub(super) fn hdr_target(blend: Blend) -> &'static [(vk::Format, Blend)] {
    match blend {
        Blend::Replace => &[(HDR_FORMAT, Blend::Replace)],
        Blend::Alpha => &[(HDR_FORMAT, Blend::Alpha)],
        Blend::AlphaTransmittance => &[(HDR_FORMAT, Blend::AlphaTransmittance)],
        Blend::Add => &[(HDR_FORMAT, Blend::Add)],
        Blend::Premultiplied => &[(HDR_FORMAT, Blend::Premultiplied)],
        Blend::Multiply => &[(HDR_FORMAT, Blend::Multiply)],
    }
}

/// The state of a pipeline drawn inside the forward pass: `depth` against its depth and
/// stencil attachment, its HDR colour blended `blend`, the forward pass's dynamic state.
pub(super) fn forward_pass_state(
    depth: Option<DepthState>,
    blend: Blend,
) -> GraphicsPipelineDesc<'static> {
    GraphicsPipelineDesc {
        depth,
        stencil: Some(vk::StencilOpState::default()),
        color_attachments: hdr_target(blend),
        depth_format: Some(DEPTH_FORMAT),
        extra_dynamic_states: &FORWARD_DYNAMIC,
        ..Default::default()
    }
}

/// What a pass keys its pipelines by: every value that changes the pipeline.
pub(super) trait PipelineKey:
    Copy + Eq + Hash + std::fmt::Debug + Send + Sync + 'static
{
    /// The pipeline this key stands for.
    fn recipe(&self) -> PipelineRecipe;

    /// A rough rank of how long lavapipe takes to create it (for scheduling
    /// `prepare_all`'s threads: the lighting fragment shaders dominate).
    fn creation_cost(&self) -> u32 {
        1
    }
}

/// A [`PipelineKey`] of any pass, for lists of the pipelines a frame needs.
pub(super) struct AnyKey(pub(super) Box<dyn ErasedKey>);

impl AnyKey {
    /// `key`, erased.
    pub(super) fn new(key: impl PipelineKey) -> Self {
        Self(Box::new(key))
    }
}

/// A [`PipelineKey`] behind a pointer: what the cache stores and compares.
pub(super) trait ErasedKey: Send + Sync {
    fn as_any(&self) -> &dyn Any;
    fn hash_code(&self) -> u64;
    fn recipe(&self) -> PipelineRecipe;
    fn creation_cost(&self) -> u32;
    fn name(&self) -> String;
    fn eq_dyn(&self, other: &dyn Any) -> bool;
}

impl<K: PipelineKey> ErasedKey for K {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn hash_code(&self) -> u64 {
        hash_code(self)
    }
    fn recipe(&self) -> PipelineRecipe {
        PipelineKey::recipe(self)
    }
    fn creation_cost(&self) -> u32 {
        PipelineKey::creation_cost(self)
    }
    fn name(&self) -> String {
        format!("{self:?}")
    }
    fn eq_dyn(&self, other: &dyn Any) -> bool {
        other.downcast_ref::<K>() == Some(self)
    }
}

pub(super) fn hash_code<K: Hash>(key: &K) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    key.hash(&mut h);
    h.finish()
}
