//! Deferred shading's overlay (multisampled, only in frames with blended draws): the blended
//! draws, back to front, through the forward pipelines over the visibility pass's depth,
//! into colour over black and transmittance — in images of the region the blended draws
//! can reach only. Frames without blended draws bind a blank 1×1 stand-in the shaders never
//! read (`HAS_OVERLAY` in deferred.wgsl).

use super::groups::has_overlay;
use crate::draw::blended_back_to_front;
use crate::formats::{DEFERRED_DEPTH_FORMAT, HDR_FORMAT};
use crate::forward_draw::{ForwardDraw, ForwardState, ForwardTarget};
use crate::frame_plan::PreparedFrame;
use crate::frame_resources::FrameResources;
use crate::scene::{GpuScene, SceneLayout};
use crate::scene_set::SceneSet;
use crate::screen::{screen_rect, NdcBounds};
use ash::vk;
use ashlight_device::ShaderStages;
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};

/// The pixels of `viewport` the blended draws of `scene` can cover, at least one (the
/// overlay's images are this big).
pub(super) fn region(scene: &GpuScene, bounds: &[NdcBounds], viewport: vk::Rect2D) -> vk::Rect2D {
    let blended = (0..scene.draws.len()).filter(|&i| scene.draws[i].blended);
    let rect = screen_rect(bounds, blended, viewport);
    vk::Rect2D {
        offset: rect.offset,
        extent: vk::Extent2D {
            width: rect.extent.width.max(1),
            height: rect.extent.height.max(1),
        },
    }
}

/// Adds the overlay over `region` of the visibility pass's `depth` (copied, so the draws
/// go through a viewport shifted by the region's origin), sampling the shadow maps
/// `shadow`; returns the overlay image.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    set: SceneSet<'a>,
    frame: &PreparedFrame,
    (shadow, depth): ((Handle<Image>, Handle<Image>), Handle<Image>),
    (region, samples): (vk::Rect2D, u32),
) -> Handle<Image> {
    let (maps, cubes) = shadow;
    let settings = frame.settings;
    let forward = frame.forward;
    let full = frame.viewport_rect();
    let viewport = Some(vk::Rect2D {
        offset: vk::Offset2D {
            x: full.offset.x - region.offset.x,
            y: full.offset.y - region.offset.y,
        },
        extent: full.extent,
    });
    let view_from_world = frame.view_from_world;
    let region_depth = add_depth_copy(graph, depth, region, samples);
    let (w, h) = (region.extent.width, region.extent.height);
    let overlay =
        graph.create_image(ImageInfo::d2("overlay", HDR_FORMAT, w, h).with_samples(samples));
    let mut pass = graph.add_pass("overlay", PassKind::Graphics);
    pass.depth_sampled(maps, ShaderStages::GRAPHICS);
    pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
    let overlay = pass.color_attachment(overlay, LoadOp::Clear([0.0, 0.0, 0.0, 1.0]));
    pass.depth_read_only(region_depth);
    let target = ForwardTarget {
        settings,
        forward,
        viewport,
        overlay: true,
        receivers: false,
    };
    pass.execute(move |pc| {
        let draws = ForwardDraw::bind(pc, set, (maps, cubes), target)?;
        let mut state = ForwardState::default();
        for i in blended_back_to_front(set.scene, view_from_world) {
            draws.draw(pc, i, &mut state)?;
        }
        Ok(())
    });
    overlay
}

/// Adds a copy of `region` of the multisampled `depth` into a new image of the region's
/// size; returns it.
fn add_depth_copy(
    graph: &mut Graph<'_>,
    depth: Handle<Image>,
    region: vk::Rect2D,
    samples: u32,
) -> Handle<Image> {
    let (w, h) = (region.extent.width, region.extent.height);
    let region_depth = graph.create_image(
        ImageInfo::d2("overlay depth", DEFERRED_DEPTH_FORMAT, w, h).with_samples(samples),
    );
    let mut copy = graph.add_pass("overlay depth", PassKind::Compute);
    copy.transfer_src(depth);
    let region_depth = copy.transfer_dst(region_depth);
    copy.execute(move |pc| {
        let (from, to) = (pc.image(depth)?, pc.image(region_depth)?);
        let layers = vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::DEPTH,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        };
        let copy = vk::ImageCopy {
            src_subresource: layers,
            src_offset: vk::Offset3D {
                x: region.offset.x,
                y: region.offset.y,
                z: 0,
            },
            dst_subresource: layers,
            dst_offset: vk::Offset3D::default(),
            extent: vk::Extent3D::default().width(w).height(h).depth(1),
        };
        // SAFETY: recording outside rendering; both images are in the layouts the pass
        // declared (TRANSFER_SRC_OPTIMAL, TRANSFER_DST_OPTIMAL), have the same format and
        // sample count, and the region lies within both.
        unsafe {
            pc.device().cmd_copy_image(
                pc.cmd,
                from.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                to.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[copy],
            )
        };
        Ok(())
    });
    region_depth
}

/// Makes the blank overlay a frame of `scene` without blended draws binds (once).
pub(super) fn prepare_blank(
    resources: &mut FrameResources,
    scene: &SceneLayout,
    samples: u32,
) -> Result<(), GraphError> {
    if has_overlay(scene) || resources.blank_overlay.is_some() {
        return Ok(());
    }
    let ctx = &resources.ctx;
    let image = ashlight_device::Image::new(
        ctx,
        &ashlight_device::ImageDesc {
            samples,
            ..ashlight_device::ImageDesc::d2(
                "blank overlay",
                HDR_FORMAT,
                1,
                1,
                vk::ImageUsageFlags::SAMPLED,
            )
        },
    )?;
    ctx.submit_and_wait(|cmd| {
        ctx.cmd_image_transition(
            cmd,
            &image,
            ashlight_device::Access::Nothing,
            crate::textures::TEXTURE_ACCESS,
        );
        Ok(())
    })?;
    resources.blank_overlay = Some(image);
    Ok(())
}

/// The blank overlay's view (made by `prepare_blank` when the frame was prepared).
pub(super) fn blank_view(resources: &FrameResources) -> Result<vk::ImageView, GraphError> {
    resources
        .blank_overlay
        .as_ref()
        .map(|i| i.view())
        .ok_or_else(|| GraphError::OutOfOrder {
            what: "a deferred frame".into(),
            detail: "recorded before prepare_frame made its blank overlay".into(),
        })
}

/// The view a deferred pass binds as the overlay: `overlay`'s, or the blank stand-in's in a
/// frame without one.
pub(super) fn view_or_blank(
    pc: &PassContext<'_>,
    resources: &FrameResources,
    overlay: Option<Handle<Image>>,
) -> Result<vk::ImageView, GraphError> {
    match overlay {
        Some(overlay) => Ok(pc.image(overlay)?.view),
        None => blank_view(resources),
    }
}
