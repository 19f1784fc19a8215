//! Deferred shading's classification (deferred.wgsl `fs_classify`), one sample per pixel:
//! a full-screen triangle that writes each pixel's colour needing no lighting, its samples'
//! transmittance (the overlay read once, and only over the overlay's region) and the range
//! of shading groups it shows (as depth and stencil; groups.rs).

use super::full_screen::{full_screen_recipe, DeferredFrame, DeferredInputs, FullScreen};
use super::groups::GroupStencil;
use crate::draw::set_scissor;
use crate::formats::{GROUP_RANGE_FORMAT, HDR_FORMAT};
use crate::pipeline_recipe::{PipelineKey, PipelineRecipe};
use crate::scene_set::SceneSet;
use crate::screen::{difference, intersection};
use crate::specialization::ForwardConstants;
use ash::vk;
use ashlight_device::{Blend, DepthState, GraphicsPipelineDesc, ShaderStages};
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};

/// The classification's pipeline (deferred.wgsl `fs_classify`), one sample per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct ClassifyPipeline {
    /// It reads the blended draws' overlay (drawn over the overlay's region only; the rest
    /// of a frame's pixels take the variant without).
    pub(super) overlay: bool,
    /// The passes each shading group takes (groups.rs `surface_passes`).
    pub(super) surface_passes: u32,
    /// The stencil names the groups a pixel shows a bit each, not by the highest
    /// (groups.rs `GroupStencil`).
    pub(super) group_bits: bool,
}

impl PipelineKey for ClassifyPipeline {
    fn recipe(&self) -> PipelineRecipe {
        let values = ForwardConstants::default().deferred_values(
            self.overlay,
            self.surface_passes,
            self.group_bits,
        );
        full_screen_recipe(
            "fs_classify",
            values,
            GraphicsPipelineDesc {
                // Each pixel's range of shading groups as depth (the lowest's code) and
                // stencil (the highest, and the count of surfaces).
                depth: Some(DepthState {
                    compare: vk::CompareOp::ALWAYS,
                    write: true,
                }),
                // The shader's stencil reference (its highest group and surface count)
                // replaces the value.
                stencil: Some(vk::StencilOpState {
                    fail_op: vk::StencilOp::REPLACE,
                    pass_op: vk::StencilOp::REPLACE,
                    depth_fail_op: vk::StencilOp::REPLACE,
                    compare_op: vk::CompareOp::ALWAYS,
                    compare_mask: 0xff,
                    write_mask: 0xff,
                    reference: 0,
                }),
                // The colour needing no lighting, and each sample's transmittance (one
                // channel a sample).
                color_attachments: &[(HDR_FORMAT, Blend::Replace), (HDR_FORMAT, Blend::Replace)],
                depth_format: Some(GROUP_RANGE_FORMAT),
                ..Default::default()
            },
        )
    }
}

/// The classification's outputs: the resolved colour so far, the samples' transmittance
/// and each pixel's shading-group codes.
#[derive(Clone, Copy)]
pub(super) struct Classified {
    pub(super) hdr: Handle<Image>,
    pub(super) transmittance: Handle<Image>,
    pub(super) codes: Handle<Image>,
}

/// Adds the pass reading `visibility` and, with blended draws, `overlay` (else the blank
/// stand-in is bound).
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    set: SceneSet<'a>,
    frame: DeferredFrame,
    (visibility, overlay): (Handle<Image>, Option<Handle<Image>>),
) -> Classified {
    let (w, h) = (frame.extent.width, frame.extent.height);
    let hdr = graph.create_image(ImageInfo::d2("hdr resolved", HDR_FORMAT, w, h));
    let transmittance = graph.create_image(ImageInfo::d2("sample transmittance", HDR_FORMAT, w, h));
    let codes = graph.create_image(ImageInfo::d2("shading groups", GROUP_RANGE_FORMAT, w, h));
    let mut pass = graph.add_pass("deferred classify", PassKind::Graphics);
    pass.sampled(visibility, ShaderStages::GRAPHICS);
    if let Some(overlay) = overlay {
        pass.sampled(overlay, ShaderStages::GRAPHICS);
    }
    let hdr = pass.color_attachment(hdr, LoadOp::Clear(frame.settings.background));
    // Written at every pixel any draw can reach, the only ones the shading passes read:
    // nothing to clear (the colour's clear is the background the tone map finds outside).
    let transmittance = pass.color_attachment(transmittance, LoadOp::DontCare);
    let codes = pass.depth_attachment(codes, LoadOp::DontCare);
    pass.execute(move |pc| {
        let inputs = DeferredInputs {
            shadow_views: None,
            visibility: pc.image(visibility)?.view,
            overlay: super::overlay::view_or_blank(pc, set.resources, overlay)?,
            transmittance: None,
        };
        record(pc, set, &frame, &inputs)
    });
    Classified {
        hdr,
        transmittance,
        codes,
    }
}

/// Full-screen triangles over the pixels any draw can cover — with blended draws, those of
/// the overlay's region with the variant that reads it, the others with the variant that
/// does not (each pixel once).
fn record(
    pc: &PassContext<'_>,
    set: SceneSet<'_>,
    frame: &DeferredFrame,
    inputs: &DeferredInputs,
) -> Result<(), GraphError> {
    let full_screen = FullScreen::new(set, pc, frame);
    let all = frame.drawn;
    let region = frame.overlay_region.map(|r| intersection(all, r));
    let kind = |overlay| ClassifyPipeline {
        overlay,
        surface_passes: frame.surface_passes,
        group_bits: frame.group_stencil == GroupStencil::Bits,
    };
    full_screen.bind(kind(false))?;
    set.bind(pc, None)?;
    full_screen.push_inputs(inputs)?;
    let plain = match region {
        Some(region) => difference(all, region),
        None => vec![all],
    };
    for rect in plain {
        set_scissor(pc, rect);
        full_screen.draw(&full_screen.push);
    }
    if let Some(region) = region.filter(|r| r.extent.width > 0) {
        full_screen.bind(kind(true))?;
        set_scissor(pc, region);
        full_screen.draw(&full_screen.push);
    }
    Ok(())
}
