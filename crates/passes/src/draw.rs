//! Recording helpers every drawing pass shares: binding a graphics pipeline with the frame's
//! viewport, a draw's facing, its indexed triangles, and the order blended draws go in.

use super::scene::{DrawItem, GpuScene};
use super::settings::LightingSettings;
use ash::vk;
use ashlight_graph::PassContext;
use glam::Mat4;

/// The sample count of a frame's multisampled images: 4 with MSAA, else 1.
pub(super) fn sample_count(settings: &LightingSettings) -> u32 {
    if settings.msaa >= 4 {
        4
    } else {
        1
    }
}

/// Binds graphics pipeline `pipeline` and, when letterboxed, restricts it to `viewport`.
pub(super) fn bind_graphics(
    pc: &PassContext<'_>,
    pipeline: &ashlight_device::Pipeline,
    viewport: Option<vk::Rect2D>,
) {
    // SAFETY: recording inside a graphics pass; every pipeline of the passes declares the
    // viewport and scissor dynamic.
    unsafe {
        pc.device()
            .cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw())
    };
    if let Some(rect) = viewport {
        set_viewport(pc, rect);
    }
}

/// Sets the dynamic cull mode and front face of `draw`: double-sided materials are not
/// culled; mirroring world matrices make front faces clockwise. The bound pipeline must
/// declare both states dynamic (the forward and AOV pipelines do).
pub(super) fn set_facing(pc: &PassContext<'_>, draw: &DrawItem) {
    let d = pc.device();
    let cull = if draw.double_sided {
        vk::CullModeFlags::NONE
    } else {
        vk::CullModeFlags::BACK
    };
    let front = if draw.mirrored {
        vk::FrontFace::CLOCKWISE
    } else {
        vk::FrontFace::COUNTER_CLOCKWISE
    };
    // SAFETY: recording inside a pass whose bound pipeline has these dynamic states.
    unsafe {
        d.cmd_set_cull_mode(pc.cmd, cull);
        d.cmd_set_front_face(pc.cmd, front);
    }
}

/// Records `draw`'s indexed triangles (one instance) with whatever is bound.
pub(super) fn draw_indexed(pc: &PassContext<'_>, draw: &DrawItem) {
    // SAFETY: recording inside a graphics pass with a pipeline, the scene's vertex and index
    // buffers and its set bound; the draw's range lies within those buffers (GpuScene::upload
    // made both).
    unsafe {
        pc.device().cmd_draw_indexed(
            pc.cmd,
            draw.index_count,
            1,
            draw.first_index,
            draw.vertex_offset,
            0,
        )
    };
}

/// The blended draws, farthest first (by the view depth of their bounds' centres).
pub(super) fn blended_back_to_front(scene: &GpuScene, view_from_world: Mat4) -> Vec<usize> {
    let view = |i: usize| -> f32 {
        let c = scene.draws[i].bounds.center();
        (view_from_world * c.extend(1.0)).z
    };
    let mut blended: Vec<usize> = (0..scene.draws.len())
        .filter(|&i| scene.draws[i].blended)
        .collect();
    blended.sort_by(|&a, &b| view(a).total_cmp(&view(b)));
    blended
}

/// Restricts rendering to `rect` (letterboxing).
pub(super) fn set_viewport(pc: &PassContext<'_>, rect: vk::Rect2D) {
    let viewport = vk::Viewport {
        x: rect.offset.x as f32,
        y: rect.offset.y as f32,
        width: rect.extent.width as f32,
        height: rect.extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    // The scissor is the viewport's part of the attachments: a viewport may reach past them
    // (deferred shading's overlay shifts the frame's viewport to its region).
    let extent = pc.extent().unwrap_or(rect.extent);
    let (x0, y0) = (rect.offset.x.max(0), rect.offset.y.max(0));
    let x1 = (rect.offset.x + rect.extent.width as i32).min(extent.width as i32);
    let y1 = (rect.offset.y + rect.extent.height as i32).min(extent.height as i32);
    let scissor = vk::Rect2D {
        offset: vk::Offset2D { x: x0, y: y0 },
        extent: vk::Extent2D {
            width: (x1 - x0).max(0) as u32,
            height: (y1 - y0).max(0) as u32,
        },
    };
    // SAFETY: called inside graphics passes whose pipelines have dynamic viewport/scissor.
    unsafe {
        pc.device().cmd_set_viewport(pc.cmd, 0, &[viewport]);
        pc.device().cmd_set_scissor(pc.cmd, 0, &[scissor]);
    }
}

/// Restricts the following draws to `rect` (the viewport stays).
pub(super) fn set_scissor(pc: &PassContext<'_>, rect: vk::Rect2D) {
    // SAFETY: recording inside a graphics pass whose pipeline has a dynamic scissor.
    unsafe { pc.device().cmd_set_scissor(pc.cmd, 0, &[rect]) };
}

/// Sets the forward pass's dynamic depth-bias and stencil state for the next draws: the
/// bias on or off; the stencil test on or off, with `pass_op` on front and back faces where
/// `compare` passes (failing fragments keep the value).
pub(super) fn set_bias_and_stencil(
    pc: &PassContext<'_>,
    depth_bias: bool,
    stencil_test: bool,
    (pass_op, compare): (vk::StencilOp, vk::CompareOp),
) {
    let d = pc.device();
    let keep = vk::StencilOp::KEEP;
    // SAFETY: recording inside the forward pass, whose pipelines declare these states
    // dynamic (pipelines.rs `FORWARD_DYNAMIC`).
    unsafe {
        d.cmd_set_depth_bias_enable(pc.cmd, depth_bias);
        d.cmd_set_stencil_test_enable(pc.cmd, stencil_test);
        d.cmd_set_stencil_op(
            pc.cmd,
            vk::StencilFaceFlags::FRONT_AND_BACK,
            keep,
            pass_op,
            keep,
            compare,
        );
    }
}

/// The first mip level of `layers` array layers (from 0) of an image's `aspect`.
pub(super) fn first_level(aspect: vk::ImageAspectFlags, layers: u32) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default()
        .aspect_mask(aspect)
        .level_count(1)
        .layer_count(layers)
}
