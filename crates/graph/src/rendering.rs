//! Dynamic rendering for a graphics pass of a compiled graph: its attachments (a single-layer
//! view where it renders into one layer of its depth image), load and store ops, and the
//! render area, viewport and scissor.

use crate::error::GraphError;
use crate::graph::LoadOp;
use crate::pass_context::Resolved;
use crate::plan::PlannedPass;
use ash::vk;
use ashlight_device::{aspect_of, has_stencil, is_depth, Context};

/// A single-layer view for a pass that renders into one layer of its depth attachment.
pub(crate) fn layer_view(
    ctx: &Context,
    pass: &PlannedPass,
    resolved: &[Resolved],
) -> Result<Option<ashlight_device::ImageView>, GraphError> {
    let Some((d, layer)) = pass.depth.as_ref().and_then(|d| d.layer.map(|l| (d, l))) else {
        return Ok(None);
    };
    let Resolved::Image(i) = resolved[d.resource.0 as usize] else {
        return Ok(None);
    };
    let range = vk::ImageSubresourceRange {
        aspect_mask: aspect_of(i.format),
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: layer,
        layer_count: 1,
    };
    Ok(Some(ashlight_device::ImageView::of_raw_image(
        ctx,
        i.image,
        i.format,
        vk::ImageViewType::TYPE_2D,
        range,
    )?))
}

pub(crate) fn begin_rendering(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    pass: &PlannedPass,
    resolved: &[Resolved],
    depth_layer_view: Option<vk::ImageView>,
) {
    let Some(extent) = pass.extent else { return };
    let view = |r: u32| match resolved[r as usize] {
        Resolved::Image(i) => (i.view, i.format),
        _ => (vk::ImageView::null(), vk::Format::UNDEFINED),
    };
    let colors: Vec<vk::RenderingAttachmentInfo<'_>> = pass
        .colors
        .iter()
        .map(|c| {
            let (image_view, _) = view(c.resource.0);
            let (load_op, clear) = match c.load {
                LoadOp::Load => (vk::AttachmentLoadOp::LOAD, [0.0; 4]),
                LoadOp::Clear(v) => (vk::AttachmentLoadOp::CLEAR, v),
                LoadOp::DontCare => (vk::AttachmentLoadOp::DONT_CARE, [0.0; 4]),
            };
            vk::RenderingAttachmentInfo::default()
                .image_view(image_view)
                .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(load_op)
                .store_op(if c.store {
                    vk::AttachmentStoreOp::STORE
                } else {
                    vk::AttachmentStoreOp::DONT_CARE
                })
                .clear_value(vk::ClearValue {
                    color: vk::ClearColorValue { float32: clear },
                })
        })
        .collect();
    let depth = pass.depth.as_ref().map(|d| {
        let (whole, format) = view(d.resource.0);
        let image_view = depth_layer_view.unwrap_or(whole);
        let (load_op, (depth, stencil)) = match d.load {
            LoadOp::Load => (vk::AttachmentLoadOp::LOAD, (1.0, 0)),
            LoadOp::Clear(v) => (vk::AttachmentLoadOp::CLEAR, v),
            LoadOp::DontCare => (vk::AttachmentLoadOp::DONT_CARE, (1.0, 0)),
        };
        let info = vk::RenderingAttachmentInfo::default()
            .image_view(image_view)
            .image_layout(if d.write {
                vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL
            } else {
                vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL
            })
            .load_op(load_op)
            .store_op(match (d.write, d.store) {
                (false, _) => vk::AttachmentStoreOp::NONE,
                (true, true) => vk::AttachmentStoreOp::STORE,
                (true, false) => vk::AttachmentStoreOp::DONT_CARE,
            })
            .clear_value(vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue { depth, stencil },
            });
        (info, format)
    });
    let area = render_area(extent, pass.render_area);
    let mut rendering = vk::RenderingInfo::default()
        .render_area(area)
        .layer_count(1)
        .color_attachments(&colors);
    if let Some((info, format)) = &depth {
        if is_depth(*format) {
            rendering = rendering.depth_attachment(info);
        }
        if has_stencil(*format) {
            rendering = rendering.stencil_attachment(info);
        }
    }
    let d = ctx.device();
    // SAFETY: `cmd` is recording outside rendering; the attachments' views are live for
    // the frame and in the layouts the pass's barriers put them in.
    unsafe {
        d.cmd_begin_rendering(cmd, &rendering);
        d.cmd_set_viewport(
            cmd,
            0,
            &[vk::Viewport {
                x: 0.0,
                y: 0.0,
                width: extent.width as f32,
                height: extent.height as f32,
                min_depth: 0.0,
                max_depth: 1.0,
            }],
        );
        d.cmd_set_scissor(cmd, 0, &[area]);
    }
}

/// The render area of a pass with attachments of `extent`: all of them, or `confined`
/// clipped to them — at least one pixel (Vulkan asks for a non-empty area), the one nearest
/// a `confined` that misses them.
fn render_area(extent: vk::Extent2D, confined: Option<vk::Rect2D>) -> vk::Rect2D {
    let whole = vk::Rect2D {
        offset: vk::Offset2D::default(),
        extent,
    };
    let Some(r) = confined else { return whole };
    let clip = |start: i32, length: u32, size: u32| {
        let last = size.max(1) as i64 - 1;
        let lo = (start as i64).clamp(0, last);
        let hi = (start as i64 + length as i64).clamp(lo + 1, last + 1);
        (lo as i32, (hi - lo) as u32)
    };
    let (x, width) = clip(r.offset.x, r.extent.width, extent.width);
    let (y, height) = clip(r.offset.y, r.extent.height, extent.height);
    vk::Rect2D {
        offset: vk::Offset2D { x, y },
        extent: vk::Extent2D { width, height },
    }
}

/// A rectangle from its corner and size (for tests).
#[cfg(test)]
pub(crate) fn rect(x: i32, y: i32, width: u32, height: u32) -> vk::Rect2D {
    vk::Rect2D {
        offset: vk::Offset2D { x, y },
        extent: vk::Extent2D { width, height },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_render_area_is_clipped_to_the_attachments_and_never_empty() {
        let extent = vk::Extent2D {
            width: 64,
            height: 32,
        };
        assert_eq!(render_area(extent, None), rect(0, 0, 64, 32));
        assert_eq!(
            render_area(extent, Some(rect(8, 4, 16, 8))),
            rect(8, 4, 16, 8)
        );
        assert_eq!(
            render_area(extent, Some(rect(-8, 30, 100, 10))),
            rect(0, 30, 64, 2)
        );
        // Empty, or wholly outside: the nearest pixel.
        assert_eq!(
            render_area(extent, Some(rect(10, 10, 0, 5))),
            rect(10, 10, 1, 5)
        );
        assert_eq!(
            render_area(extent, Some(rect(100, -50, 4, 4))),
            rect(63, 0, 1, 1)
        );
    }
}
