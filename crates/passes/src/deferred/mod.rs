//! Deferred multisampled shading from a visibility buffer: with MSAA, lavapipe runs fragment
//! shaders once per sample, so the lit frame is drawn as (docs/deferred-msaa.md has the
//! design)
//!
//! 1. `visibility` (visibility.rs, multisampled): per sample, which draw and triangle is
//!    nearest;
//! 2. `overlay` (overlay.rs, multisampled, only with blended draws): the blended draws
//!    through the forward pipelines, over the visibility pass's depth, into a
//!    colour-and-transmittance image;
//! 3. `deferred classify` (classify.rs, one sample): each pixel's colour needing no
//!    lighting, its samples' transmittance and the range of shading groups it shows;
//! 4. `deferred shading` (shade.rs, one sample): per shading group full-screen triangles
//!    that the classification limits to the pixels the group can be in (groups.rs).
//!
//! The result is the resolved HDR image the forward path's resolve pass would give, but at
//! a few edge pixels. Frames this path does not cover (see [`possible`]) take the forward
//! path.

mod classify;
mod full_screen;
mod groups;
mod overlay;
mod shade;
mod visibility;

pub(super) use groups::frame_surface_passes;

use super::draw::sample_count;
use super::forward_draw::forward_kind;
use super::frame_plan::PreparedFrame;
use super::frame_resources::FrameResources;
use super::pipeline_recipe::AnyKey;
use super::scene::{SceneInput, SceneLayout};
use super::scene_set::SceneSet;
use super::screen::screen_rect;
use super::settings::{LightingSettings, MsaaShading, PhongMode, DEFERRED_MIN_TEXTURE_SAMPLES};
use super::specialization::FrameConstants;
use ashlight_graph::Graph;
use ashlight_graph::GraphError;
use ashlight_graph::{Handle, Image};
use classify::ClassifyPipeline;
use full_screen::DeferredFrame;
use groups::{has_overlay, mean_texture_samples, opaque_draws_by_group, GroupStencil};
use shade::ShadeInputs;
use visibility::VisibilityPipeline;

/// Whether a frame with `settings` of `scene` takes the deferred path: asked for (see
/// [`MsaaShading`]), MSAA, Phong shading of filled triangles, no alpha-masked material (the
/// visibility pass does not test alpha), no planar shadows and no environment background
/// (both are drawn into the forward pass's multisampled colour), and a device that exposes
/// the primitive index to fragment shaders and lets them write the stencil reference
/// (`VK_EXT_shader_stencil_export`).
pub(super) fn possible(
    resources: &FrameResources,
    settings: &LightingSettings,
    scene: &SceneLayout,
    planar_shadows: bool,
) -> bool {
    let masked = scene.draws.iter().any(|d| {
        !d.blended
            && scene
                .material_constants
                .get(d.material as usize)
                .is_some_and(|m| m.alpha_masked())
    });
    let wanted = match settings.msaa_shading {
        MsaaShading::Forward => false,
        MsaaShading::Deferred => true,
        MsaaShading::Auto => mean_texture_samples(scene) >= DEFERRED_MIN_TEXTURE_SAMPLES,
    };
    let capabilities = resources.ctx.capabilities();
    wanted
        && sample_count(settings) > 1
        && capabilities.primitive_id
        && settings.mode == PhongMode::Phong
        && !settings.wireframe
        && !planar_shadows
        && !resources.background()
        && !masked
        && capabilities.stencil_export
        && scene.group_materials.len() < 1 << 16
        && scene.deferred_geometry
}

/// Every pipeline a deferred frame of `scene` binds.
pub(super) fn pipelines(
    settings: &LightingSettings,
    frame: FrameConstants,
    scene: &SceneLayout,
    surface_passes: u32,
) -> Vec<AnyKey> {
    let group_bits = GroupStencil::of(scene) == GroupStencil::Bits;
    let classify = |overlay| {
        AnyKey::new(ClassifyPipeline {
            overlay,
            surface_passes,
            group_bits,
        })
    };
    let mut kinds = vec![AnyKey::new(VisibilityPipeline), classify(false)];
    if has_overlay(scene) {
        kinds.push(classify(true));
    }
    kinds.extend(
        opaque_draws_by_group(scene)
            .into_iter()
            .map(|(g, _)| AnyKey::new(shade::shade_kind(scene, frame, g, surface_passes))),
    );
    kinds.extend(
        (0..scene.draws.len())
            .filter(|&i| scene.draws[i].blended)
            .map(|i| AnyKey::new(forward_kind(settings, frame, scene, i, true))),
    );
    kinds
}

/// Makes what a deferred frame of `scene` binds besides its pipelines (once): the blank
/// overlay of frames without blended draws.
pub(super) fn prepare(
    resources: &mut FrameResources,
    scene: &SceneLayout,
    samples: u32,
) -> Result<(), GraphError> {
    overlay::prepare_blank(resources, scene, samples)
}

/// Adds the visibility, overlay and deferred shading passes sampling the shadow maps
/// `shadow` (2D array, cubes); returns the resolved HDR image.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    frame: &PreparedFrame,
    input: SceneInput<'a>,
    shadow: (Handle<Image>, Handle<Image>),
) -> Handle<Image> {
    // Scenes whose vertices move are shaded forward (scene/mod.rs), so no pass here
    // declares reading what the deformation pass wrote.
    debug_assert!(input.deform.is_none());
    let scene = input.scene();
    let samples = sample_count(&frame.settings);
    let set = SceneSet::graphics(resources, scene, frame.slot);
    // The pixels any draw can reach: the visibility pass clears only these, and every later
    // pass reads its images only here.
    let rect = frame.viewport_rect();
    let drawn = screen_rect(&frame.draw_bounds, 0..scene.draws.len(), rect);
    let (visibility, depth) =
        visibility::add(graph, set, (frame.extent, samples), drawn, frame.viewport);
    // Without blended draws the shaders never read the overlay (HAS_OVERLAY): a blank
    // stand-in is bound instead and no overlay pass runs. With them, the overlay covers only
    // the pixels the blended draws can reach.
    let region = overlay::region(scene, &frame.draw_bounds, rect);
    let overlay = has_overlay(scene)
        .then(|| overlay::add(graph, set, frame, (shadow, depth), (region, samples)));
    let deferred_frame = DeferredFrame {
        extent: frame.extent,
        samples,
        settings: frame.settings,
        forward: frame.forward,
        viewport: rect,
        drawn,
        draw_bounds: frame.draw_bounds.clone(),
        overlay_origin: region.offset,
        overlay_region: overlay.map(|_| region),
        surface_passes: frame.surface_passes,
        group_stencil: GroupStencil::of(scene),
    };
    let classified = classify::add(graph, set, deferred_frame.clone(), (visibility, overlay));
    let inputs = ShadeInputs {
        visibility,
        overlay,
        shadow,
    };
    shade::add(graph, set, deferred_frame, classified, inputs)
}
