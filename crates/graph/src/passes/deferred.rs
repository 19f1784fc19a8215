//! Deferred multisampled shading from a visibility buffer: with MSAA, lavapipe runs fragment
//! shaders once per sample, so the lit frame is drawn as (deferred.wgsl has the details)
//!
//! 1. `visibility` (multisampled): per sample, which draw and triangle is nearest;
//! 2. `overlay` (multisampled, only with blended draws): the blended draws through the
//!    forward pipelines, over the visibility pass's depth, into a colour-and-transmittance
//!    image;
//! 3. `deferred classify` (one sample): a full-screen triangle that writes each pixel's
//!    colour needing no lighting, its samples' transmittance (the overlay read once, and only
//!    over the overlay's region) and the range of shading groups it shows (depth and stencil);
//! 4. `deferred shading` (one sample): per shading group two full-screen triangles (four in
//!    frames of sub-pixel triangles, `surface_passes`) that those tests limit to the pixels
//!    the group can be in: the first lights each pixel's first surface of the group, the
//!    next ones its further surfaces, only where the classification counted more.
//!
//! The result is the resolved HDR image the forward path's resolve pass would give, but at
//! a few edge pixels. Frames this path does not cover (see [`LightingRenderer::deferred_possible`])
//! take the forward path.

use super::frame::{
    blended_back_to_front, draw_indexed, forward_kind, sample_count, set_facing, set_viewport,
    DrawSet, ForwardDraw, ForwardState, LightingRenderer, PreparedFrame,
};
use super::pipelines::{
    PipelineKind, DEFERRED_DEPTH_FORMAT, GROUP_RANGE_FORMAT, HDR_FORMAT, VISIBILITY_FORMAT,
};
use super::scene::{GpuScene, SceneLayout};
use super::screen::{difference, intersection, screen_rect, NdcBounds};
use super::settings::{LightingSettings, MsaaShading, PhongMode, DEFERRED_MIN_TEXTURE_SAMPLES};
use super::specialization::{ForwardConstants, FrameConstants};
use crate::error::GraphError;
use crate::graph::{Graph, LoadOp, PassKind};
use crate::handle::{Handle, Image};
use crate::pass_context::PassContext;
use crate::resource::ImageInfo;
use ash::vk;
use ashlight_device::ShaderStages;
use bytemuck::{Pod, Zeroable};
use glam::Vec4;
use std::sync::Arc;

/// The depth code of shading group `g` (`group_depth` in deferred.wgsl: exact in f32).
/// The classification writes each pixel's lowest group's code.
fn group_depth(g: u32) -> f32 {
    (g + 1) as f32 * (1.0 / 131072.0)
}

/// The stencil value of shading group `g` under [`GroupStencil::Highest`]: the
/// classification writes each pixel's highest group's into the stencil's low bits
/// (`MAX_STENCIL_GROUP`), and group `g`'s first pass tests `group_stencil(g) <= stencil` on
/// them. Saturated groups (63 and above) pass wherever the highest is saturated too: more
/// pixels, never fewer.
fn group_stencil(g: u32) -> u32 {
    g.min(MAX_STENCIL_GROUP)
}

/// What the stencil's low bits (below `SURFACE_SHIFT`) say of the shading groups a pixel
/// shows, for a group's first pass to test (deferred.wgsl `GROUP_BITS`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum GroupStencil {
    /// A bit per group, for frames whose opaque draws' groups are all below
    /// `SURFACE_SHIFT`: each group's first pass reaches exactly the pixels that show it.
    Bits,
    /// The highest group: with the lowest's depth code, a group's first pass reaches the
    /// pixels whose range of groups holds it — and shades, to discard, those between
    /// materials that lack it (each a block of the rasterizer's pixels).
    Highest,
}

impl GroupStencil {
    /// The layout for a frame of `scene`.
    fn of(scene: &SceneLayout) -> Self {
        Self::for_groups(scene.draws.iter().filter(|d| !d.blended).map(|d| d.group))
    }

    /// The layout for a frame whose opaque draws are of `groups`.
    fn for_groups(groups: impl IntoIterator<Item = u32>) -> Self {
        if groups.into_iter().all(|g| g < SURFACE_SHIFT) {
            GroupStencil::Bits
        } else {
            GroupStencil::Highest
        }
    }
}

/// The stencil's low bits: a pixel's highest group (deferred.wgsl `MAX_STENCIL_GROUP`).
const MAX_STENCIL_GROUP: u32 = 0x3f;

/// Where the classification writes how many surfaces of its lowest group a pixel's samples
/// see past the first (deferred.wgsl `SURFACE_SHIFT`; at most the frame's passes less one).
const SURFACE_SHIFT: u32 = 6;

/// The most passes a shading group takes (deferred.wgsl `MAX_SURFACE_PASSES`): one per
/// sample, so every surface a pixel shows gets its own shading.
const MAX_SURFACE_PASSES: u32 = 4;

/// Below this many pixels of the opaque draws' screen rectangle per triangle, a frame's
/// pixels often show three or four surfaces of a group, and each gets a pass of its own.
const SUBPIXEL_TRIANGLES: f32 = 0.5;

/// The passes each shading group takes in a frame whose opaque draws cover `pixels` pixels
/// of screen rectangle with `triangles` triangles: pass k lights each pixel's k-th surface,
/// the last all that are left (one shading at the first of them). Each pass costs a
/// full-screen triangle's worth of rejected fragments (about 0.03 of the floor for
/// FlightHelmet at 1280×720), so two — a third and fourth surface sharing the second's
/// shading, rare while triangles cover pixels — unless the triangles are much smaller than
/// the pixels (FlightHelmet at 128×128: FLIP against forward MSAA 0.0060 with two, 0.0033
/// with four).
fn surface_passes(pixels: u64, triangles: u64) -> u32 {
    if (pixels as f32) < SUBPIXEL_TRIANGLES * triangles as f32 {
        MAX_SURFACE_PASSES
    } else {
        2
    }
}

/// `surface_passes` for a frame of `scene` whose draws project to `bounds` in `viewport`.
pub(super) fn frame_surface_passes(
    scene: &SceneLayout,
    bounds: &[NdcBounds],
    viewport: vk::Rect2D,
) -> u32 {
    let opaque = || (0..scene.draws.len()).filter(|&i| !scene.draws[i].blended);
    let area = screen_rect(bounds, opaque(), viewport).extent;
    let triangles = opaque()
        .map(|i| scene.draws[i].index_count as u64 / 3)
        .sum();
    surface_passes(area.width as u64 * area.height as u64, triangles)
}

// The group bits and the count (up to MAX_SURFACE_PASSES - 1) share the stencil's byte.
const _: () = assert!(MAX_STENCIL_GROUP + 1 == 1 << SURFACE_SHIFT);
const _: () = assert!((MAX_SURFACE_PASSES - 1) << SURFACE_SHIFT <= 0xff);

/// The tests of the pass of group `g` that shades each pixel's surface `k`: (depth compare
/// op, stencil compare mask, stencil reference; the stencil compare op is LESS_OR_EQUAL).
/// The first reaches the pixels that show g ([`GroupStencil::Bits`]) or whose range of
/// groups holds it (`Highest`); the others, those whose lowest group is g and shows more
/// than k surfaces.
fn surface_tests(k: u32, g: u32, stencil: GroupStencil) -> (vk::CompareOp, u32, u32) {
    if k == 0 {
        let (mask, reference) = match stencil {
            GroupStencil::Bits => (1 << g, 1 << g),
            GroupStencil::Highest => (MAX_STENCIL_GROUP, group_stencil(g)),
        };
        (vk::CompareOp::GREATER_OR_EQUAL, mask, reference)
    } else {
        (
            vk::CompareOp::EQUAL,
            !MAX_STENCIL_GROUP & 0xff,
            k << SURFACE_SHIFT,
        )
    }
}

/// `DeferredPush` in deferred.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct DeferredPush {
    group: u32,
    depth: f32,
    /// Where the overlay's region starts in the framebuffer.
    overlay_origin: [i32; 2],
    background: [f32; 4],
    /// x, y, width, height of the viewport in framebuffer pixels.
    viewport: [f32; 4],
    /// Which surface of the group's, from 0 (`surface_tests`).
    surface: u32,
    /// WGSL rounds the struct up to 16 bytes.
    _pad: [u32; 3],
}

/// The pixels of `viewport` the blended draws of `scene` can cover, at least one (the
/// overlay's images are this big).
fn overlay_region(scene: &GpuScene, bounds: &[NdcBounds], viewport: vk::Rect2D) -> vk::Rect2D {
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

/// Restricts the following draws to `rect` (the viewport stays).
fn set_scissor(pc: &PassContext<'_>, rect: vk::Rect2D) {
    // SAFETY: recording inside a graphics pass whose pipeline has a dynamic scissor.
    unsafe { pc.device().cmd_set_scissor(pc.cmd, 0, &[rect]) };
}

/// The texture samples per fragment of the opaque draws' materials, averaged over their
/// triangles.
fn mean_texture_samples(scene: &SceneLayout) -> f32 {
    let (mut samples, mut triangles) = (0.0, 0.0);
    for d in scene.draws.iter().filter(|d| !d.blended) {
        let t = (d.index_count / 3) as f32;
        let per_fragment = scene
            .material_constants
            .get(d.material as usize)
            .map_or(0, |m| m.texture_samples());
        samples += t * per_fragment as f32;
        triangles += t;
    }
    if triangles > 0.0 {
        samples / triangles
    } else {
        0.0
    }
}

/// The shading groups the opaque draws use, ascending, each with its opaque draws.
fn opaque_draws_by_group(scene: &SceneLayout) -> Vec<(u32, Vec<usize>)> {
    let mut groups: std::collections::BTreeMap<u32, Vec<usize>> = Default::default();
    for (i, d) in scene.draws.iter().enumerate().filter(|(_, d)| !d.blended) {
        groups.entry(d.group).or_default().push(i);
    }
    groups.into_iter().collect()
}

/// Whether the frame has blended draws, composed through the overlay.
fn has_overlay(scene: &SceneLayout) -> bool {
    scene.draws.iter().any(|d| d.blended)
}

/// The pipeline of shading group `g`'s pass.
fn shade_kind(
    scene: &SceneLayout,
    frame: FrameConstants,
    g: u32,
    surface_passes: u32,
) -> PipelineKind {
    let material = scene.group_materials[g as usize];
    PipelineKind::DeferredShade {
        surface_passes,
        constants: ForwardConstants::new(
            frame,
            scene
                .material_constants
                .get(material as usize)
                .copied()
                .unwrap_or_default(),
        ),
    }
}

/// Every pipeline a deferred frame of `scene` binds.
pub(super) fn deferred_pipelines(
    settings: &LightingSettings,
    frame: FrameConstants,
    scene: &SceneLayout,
    surface_passes: u32,
) -> Vec<PipelineKind> {
    let group_bits = GroupStencil::of(scene) == GroupStencil::Bits;
    let mut kinds = vec![
        PipelineKind::Visibility,
        PipelineKind::DeferredClassify {
            overlay: false,
            surface_passes,
            group_bits,
        },
    ];
    if has_overlay(scene) {
        kinds.push(PipelineKind::DeferredClassify {
            overlay: true,
            surface_passes,
            group_bits,
        });
    }
    kinds.extend(
        opaque_draws_by_group(scene)
            .into_iter()
            .map(|(g, _)| shade_kind(scene, frame, g, surface_passes)),
    );
    kinds.extend(
        (0..scene.draws.len())
            .filter(|&i| scene.draws[i].blended)
            .map(|i| forward_kind(settings, frame, scene, i, true)),
    );
    kinds
}

impl LightingRenderer {
    /// Whether a frame with `settings` of `scene` takes the deferred path: asked for (see
    /// [`MsaaShading`]), MSAA, Phong
    /// shading of filled triangles, no alpha-masked material (the visibility pass does not
    /// test alpha), no planar shadows and no environment background (both are drawn into
    /// the forward pass's multisampled colour), and a device that exposes the primitive
    /// index to fragment shaders and lets them write the stencil reference
    /// (`VK_EXT_shader_stencil_export`).
    pub(super) fn deferred_possible(
        &self,
        settings: &LightingSettings,
        scene: &SceneLayout,
        planar_lights: &[Vec4],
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
        wanted
            && sample_count(settings) > 1
            && self.ctx.capabilities().primitive_id
            && settings.mode == PhongMode::Phong
            && !settings.wireframe
            && planar_lights.is_empty()
            && !self.environment.as_ref().is_some_and(|e| e.background)
            && !masked
            && self.ctx.capabilities().stencil_export
            && scene.group_materials.len() < 1 << 16
            && scene.deferred_geometry
    }

    /// Adds the visibility, overlay and deferred shading passes; returns the resolved HDR
    /// image.
    pub(super) fn add_deferred_lighting<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
        maps: Handle<Image>,
        cubes: Handle<Image>,
    ) -> Handle<Image> {
        let settings = frame.settings;
        let samples = sample_count(&settings);
        let (w, h) = (frame.extent.width, frame.extent.height);
        let (slot, viewport, forward) = (frame.slot, frame.viewport, frame.forward);

        let visibility = graph.create_image(
            ImageInfo::d2("visibility", VISIBILITY_FORMAT, w, h).with_samples(samples),
        );
        let depth = graph.create_image(
            ImageInfo::d2("visibility depth", DEFERRED_DEPTH_FORMAT, w, h).with_samples(samples),
        );
        // The pixels any draw can reach: the visibility pass clears only these, and every
        // later pass reads its images only here.
        let rect = frame.viewport_rect();
        let drawn = screen_rect(&frame.draw_bounds, 0..scene.draws.len(), rect);
        let mut pass = graph.add_pass("visibility", PassKind::Graphics);
        let visibility = pass.color_attachment(visibility, LoadOp::Clear([0.0; 4]));
        let depth = pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
        pass.render_area(drawn);
        pass.execute(move |pc| self.record_visibility(pc, scene, slot, samples, viewport));

        // Without blended draws the shaders never read the overlay (HAS_OVERLAY): a blank
        // stand-in is bound instead and no overlay pass runs. With them, the overlay covers
        // only the pixels the blended draws can reach.
        let region = overlay_region(scene, &frame.draw_bounds, rect);
        let overlay = has_overlay(scene)
            .then(|| self.add_overlay(graph, frame, scene, (maps, cubes), depth, region, samples));

        let hdr = graph.create_image(ImageInfo::d2("hdr resolved", HDR_FORMAT, w, h));
        let transmittance =
            graph.create_image(ImageInfo::d2("sample transmittance", HDR_FORMAT, w, h));
        let codes = graph.create_image(ImageInfo::d2("shading groups", GROUP_RANGE_FORMAT, w, h));
        let shared = DeferredFrame {
            surface_passes: frame.surface_passes,
            group_stencil: GroupStencil::of(scene),
            slot,
            samples,
            settings,
            forward,
            viewport: rect,
            drawn,
            draw_bounds: frame.draw_bounds.clone(),
            overlay_origin: region.offset,
            overlay_region: overlay.map(|_| region),
        };

        // The classification: what needs no lighting, each sample's transmittance, and each
        // pixel's range of groups.
        let mut pass = graph.add_pass("deferred classify", PassKind::Graphics);
        pass.sampled(visibility, ShaderStages::GRAPHICS);
        if let Some(overlay) = overlay {
            pass.sampled(overlay, ShaderStages::GRAPHICS);
        }
        let hdr = pass.color_attachment(hdr, LoadOp::Clear(settings.background));
        // Written at every pixel any draw can reach, the only ones the shading passes read:
        // nothing to clear (the colour's clear is the background the tone map finds outside).
        let transmittance = pass.color_attachment(transmittance, LoadOp::DontCare);
        let codes = pass.depth_attachment(codes, LoadOp::DontCare);
        let classify_frame = shared.clone();
        pass.execute(move |pc| {
            let inputs = DeferredInputs {
                shadow_views: None,
                visibility: pc.image(visibility)?.view,
                overlay: match overlay {
                    Some(overlay) => pc.image(overlay)?.view,
                    None => self.blank_overlay_view()?,
                },
                transmittance: None,
            };
            self.record_classify(pc, scene, &classify_frame, inputs)
        });

        // The groups' passes, testing the ranges (read-only) and adding to the colour.
        let mut pass = graph.add_pass("deferred shading", PassKind::Graphics);
        pass.sampled(visibility, ShaderStages::GRAPHICS);
        // Bound as the classification had it (the group shaders do not read it).
        if let Some(overlay) = overlay {
            pass.sampled(overlay, ShaderStages::GRAPHICS);
        }
        pass.sampled(transmittance, ShaderStages::GRAPHICS);
        pass.depth_sampled(maps, ShaderStages::GRAPHICS);
        pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
        let hdr = pass.color_attachment(hdr, LoadOp::Load);
        pass.depth_read_only(codes);
        pass.execute(move |pc| {
            let inputs = DeferredInputs {
                shadow_views: Some((pc.image(maps)?.view, pc.image(cubes)?.view)),
                visibility: pc.image(visibility)?.view,
                overlay: match overlay {
                    Some(overlay) => pc.image(overlay)?.view,
                    None => self.blank_overlay_view()?,
                },
                transmittance: Some(pc.image(transmittance)?.view),
            };
            self.record_group_passes(pc, scene, &shared, inputs)
        });
        hdr
    }

    /// The overlay pass: the blended draws, back to front, through the forward pipelines over
    /// the visibility pass's depth, into colour over black and transmittance — in images of
    /// `region` only (the framebuffer's pixels the blended draws can reach): the region of
    /// the depth is copied, and the draws go through a viewport shifted by its origin.
    #[allow(clippy::too_many_arguments)]
    fn add_overlay<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
        (maps, cubes): (Handle<Image>, Handle<Image>),
        depth: Handle<Image>,
        region: vk::Rect2D,
        samples: u32,
    ) -> Handle<Image> {
        let settings = frame.settings;
        let (w, h) = (region.extent.width, region.extent.height);
        let (slot, forward) = (frame.slot, frame.forward);
        let full = frame.viewport_rect();
        let viewport = Some(vk::Rect2D {
            offset: vk::Offset2D {
                x: full.offset.x - region.offset.x,
                y: full.offset.y - region.offset.y,
            },
            extent: full.extent,
        });
        let view_from_world = frame.view_from_world;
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
                extent: vk::Extent3D {
                    width: w,
                    height: h,
                    depth: 1,
                },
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
        let overlay =
            graph.create_image(ImageInfo::d2("overlay", HDR_FORMAT, w, h).with_samples(samples));
        let mut pass = graph.add_pass("overlay", PassKind::Graphics);
        pass.depth_sampled(maps, ShaderStages::GRAPHICS);
        pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
        let overlay = pass.color_attachment(overlay, LoadOp::Clear([0.0, 0.0, 0.0, 1.0]));
        pass.depth_read_only(region_depth);
        pass.execute(move |pc| {
            let views = (pc.image(maps)?.view, pc.image(cubes)?.view);
            self.bind_scene(
                pc,
                scene,
                vk::PipelineBindPoint::GRAPHICS,
                slot,
                Some(views),
            )?;
            let draw = ForwardDraw {
                scene,
                slot,
                views,
                settings: &settings,
                forward,
                viewport,
                overlay: true,
                receivers: false,
            };
            let mut state = ForwardState::default();
            for i in blended_back_to_front(scene, view_from_world) {
                self.draw_forward(pc, &draw, i, &mut state)?;
            }
            Ok(())
        });

        overlay
    }

    fn record_visibility(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        slot: usize,
        samples: u32,
        viewport: Option<vk::Rect2D>,
    ) -> Result<(), GraphError> {
        let pipeline = self.pipelines.get(PipelineKind::Visibility, samples)?;
        // SAFETY: recording inside the visibility pass.
        unsafe {
            pc.device()
                .cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw())
        };
        if let Some(rect) = viewport {
            set_viewport(pc, rect);
        }
        self.bind_scene(pc, scene, vk::PipelineBindPoint::GRAPHICS, slot, None)?;
        for (i, draw) in scene.draws.iter().enumerate().filter(|(_, d)| !d.blended) {
            set_facing(pc, draw);
            // `DrawPush` in visibility.wgsl: the draw and its first scene-wide triangle.
            let push = [i as u32, draw.first_index / 3];
            self.push_constants(pc, bytemuck::bytes_of(&push));
            draw_indexed(pc, draw);
        }
        Ok(())
    }

    /// The classification: full-screen triangles over the pixels any draw can cover — with
    /// blended draws, those of the overlay's region with the variant that reads it, the
    /// others with the variant that does not (each pixel once).
    fn record_classify(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        frame: &DeferredFrame,
        inputs: DeferredInputs,
    ) -> Result<(), GraphError> {
        let full_screen = FullScreen::new(self, pc, frame);
        let all = frame.drawn;
        let region = frame.overlay_region.map(|r| intersection(all, r));
        let surface_passes = frame.surface_passes;
        let group_bits = frame.group_stencil == GroupStencil::Bits;
        full_screen.bind(PipelineKind::DeferredClassify {
            overlay: false,
            surface_passes,
            group_bits,
        })?;
        self.bind_scene(pc, scene, vk::PipelineBindPoint::GRAPHICS, frame.slot, None)?;
        self.push_deferred_inputs(pc, scene, &inputs)?;
        let plain = match region {
            Some(region) => difference(all, region),
            None => vec![all],
        };
        for rect in plain {
            set_scissor(pc, rect);
            full_screen.draw(&full_screen.push);
        }
        if let Some(region) = region.filter(|r| r.extent.width > 0) {
            full_screen.bind(PipelineKind::DeferredClassify {
                overlay: true,
                surface_passes,
                group_bits,
            })?;
            set_scissor(pc, region);
            full_screen.draw(&full_screen.push);
        }
        Ok(())
    }

    /// Per shading group, a full-screen triangle per surface a pixel shows
    /// (`surface_tests`) over its draws' pixels, at its depth code.
    fn record_group_passes(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        frame: &DeferredFrame,
        inputs: DeferredInputs,
    ) -> Result<(), GraphError> {
        let full_screen = FullScreen::new(self, pc, frame);
        let mut push = full_screen.push;
        let mut bound = None;
        for (g, draws) in opaque_draws_by_group(scene) {
            let kind = shade_kind(scene, frame.forward, g, frame.surface_passes);
            if bound != Some(kind) {
                full_screen.bind(kind)?;
                if bound.is_none() {
                    self.bind_scene(
                        pc,
                        scene,
                        vk::PipelineBindPoint::GRAPHICS,
                        frame.slot,
                        inputs.shadow_views,
                    )?;
                    self.push_deferred_inputs(pc, scene, &inputs)?;
                }
                bound = Some(kind);
            }
            let area = screen_rect(&frame.draw_bounds, draws.into_iter(), frame.viewport);
            set_scissor(pc, area);
            let group = &scene.shading_groups[g as usize];
            self.push_set(
                pc,
                scene,
                vk::PipelineBindPoint::GRAPHICS,
                frame.slot,
                inputs.shadow_views,
                Some(DrawSet {
                    textures: &group.textures,
                    material: group.material,
                }),
            )?;
            push.group = g;
            push.depth = group_depth(g);
            for k in 0..frame.surface_passes {
                let (depth_compare, compare_mask, reference) =
                    surface_tests(k, g, frame.group_stencil);
                let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
                // SAFETY: recording inside the deferred shading pass; the group pipelines'
                // depth compare op, stencil compare mask and reference are dynamic.
                unsafe {
                    pc.device().cmd_set_depth_compare_op(pc.cmd, depth_compare);
                    pc.device()
                        .cmd_set_stencil_compare_mask(pc.cmd, faces, compare_mask);
                    pc.device()
                        .cmd_set_stencil_reference(pc.cmd, faces, reference);
                }
                push.surface = k;
                full_screen.draw(&push);
            }
        }
        Ok(())
    }

    /// Makes the blank overlay a frame of `scene` without blended draws binds (once).
    pub(super) fn prepare_blank_overlay(
        &mut self,
        scene: &SceneLayout,
        samples: u32,
    ) -> Result<(), GraphError> {
        if has_overlay(scene) || self.blank_overlay.is_some() {
            return Ok(());
        }
        let image = ashlight_device::Image::new(
            &self.ctx,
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
        self.ctx.submit_and_wait(|cmd| {
            self.ctx.cmd_image_transition(
                cmd,
                &image,
                ashlight_device::Access::Nothing,
                crate::textures::TEXTURE_ACCESS,
            );
            Ok(())
        })?;
        self.blank_overlay = Some(image);
        Ok(())
    }

    fn blank_overlay_view(&self) -> Result<vk::ImageView, GraphError> {
        self.blank_overlay
            .as_ref()
            .map(|i| i.view())
            .ok_or_else(|| GraphError::OutOfOrder {
                what: "a deferred frame".into(),
                detail: "recorded before prepare_frame made its blank overlay".into(),
            })
    }

    /// Pushes deferred shading's own bindings (25–29 of deferred.wgsl, those of `inputs`
    /// given); the rest of the set keeps what was pushed before.
    fn push_deferred_inputs(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        inputs: &DeferredInputs,
    ) -> Result<(), GraphError> {
        let push = self.push_descriptor_fns()?;
        let image = |view: vk::ImageView| {
            [vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: view,
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            }]
        };
        let (visibility, overlay) = (image(inputs.visibility), image(inputs.overlay));
        let transmittance = inputs.transmittance.map(image);
        let geometry = scene
            .deferred
            .as_ref()
            .ok_or_else(|| GraphError::OutOfOrder {
                what: "deferred shading".into(),
                detail: "the scene was uploaded without its geometry textures".into(),
            })?;
        let [vertices, triangles] =
            [&geometry.vertices, &geometry.triangles].map(|i| image(i.view()));
        let write = |binding: u32, kind: vk::DescriptorType| {
            vk::WriteDescriptorSet::default()
                .dst_binding(binding)
                .descriptor_type(kind)
        };
        let mut writes = vec![
            write(25, vk::DescriptorType::SAMPLED_IMAGE).image_info(&visibility),
            write(26, vk::DescriptorType::SAMPLED_IMAGE).image_info(&overlay),
            write(27, vk::DescriptorType::SAMPLED_IMAGE).image_info(&vertices),
            write(28, vk::DescriptorType::SAMPLED_IMAGE).image_info(&triangles),
        ];
        if let Some(t) = &transmittance {
            writes.push(write(29, vk::DescriptorType::SAMPLED_IMAGE).image_info(t));
        }
        // SAFETY: recording inside the deferred shading pass with a pipeline of
        // `scene_layout` bound; the views are the pass's sampled images and the scene's
        // geometry textures, all alive until the frame completes.
        unsafe {
            push.cmd_push_descriptor_set(
                pc.cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.pipelines.scene_layout.raw(),
                0,
                &writes,
            )
        };
        Ok(())
    }
}

/// What recording the deferred shading passes needs of the frame.
#[derive(Clone)]
struct DeferredFrame {
    slot: usize,
    samples: u32,
    settings: LightingSettings,
    forward: FrameConstants,
    /// The viewport (the whole target unless letterboxed).
    viewport: vk::Rect2D,
    /// The pixels any draw can reach (`screen_rect` of them all).
    drawn: vk::Rect2D,
    /// Where each draw's bounding box projects to.
    draw_bounds: Arc<[NdcBounds]>,
    /// Where the overlay's region starts.
    overlay_origin: vk::Offset2D,
    /// The overlay's region, when the frame has blended draws.
    overlay_region: Option<vk::Rect2D>,
    /// The passes each shading group takes (`surface_passes`).
    surface_passes: u32,
    /// What the stencil says of a pixel's groups.
    group_stencil: GroupStencil,
}

/// The views the deferred shading passes read (`None`: not in this pass).
struct DeferredInputs {
    shadow_views: Option<(vk::ImageView, vk::ImageView)>,
    visibility: vk::ImageView,
    overlay: vk::ImageView,
    transmittance: Option<vk::ImageView>,
}

/// Recording full-screen triangles (deferred.wgsl `vs_fullscreen`) in a deferred pass.
struct FullScreen<'r, 'p, 'c> {
    renderer: &'r LightingRenderer,
    pc: &'p PassContext<'c>,
    samples: u32,
    viewport: vk::Rect2D,
    /// The frame's push constants (group and depth 0).
    push: DeferredPush,
}

impl<'r, 'p, 'c> FullScreen<'r, 'p, 'c> {
    fn new(renderer: &'r LightingRenderer, pc: &'p PassContext<'c>, frame: &DeferredFrame) -> Self {
        let rect = frame.viewport;
        Self {
            renderer,
            pc,
            samples: frame.samples,
            viewport: rect,
            push: DeferredPush {
                group: 0,
                depth: 0.0,
                overlay_origin: [frame.overlay_origin.x, frame.overlay_origin.y],
                background: frame.settings.background,
                viewport: [
                    rect.offset.x as f32,
                    rect.offset.y as f32,
                    rect.extent.width as f32,
                    rect.extent.height as f32,
                ],
                surface: 0,
                _pad: [0; 3],
            },
        }
    }

    /// Binds `kind` and sets the viewport.
    fn bind(&self, kind: PipelineKind) -> Result<(), GraphError> {
        let pipeline = self.renderer.pipelines.get(kind, self.samples)?;
        // SAFETY: recording inside a deferred graphics pass.
        unsafe {
            self.pc.device().cmd_bind_pipeline(
                self.pc.cmd,
                vk::PipelineBindPoint::GRAPHICS,
                pipeline.raw(),
            )
        };
        set_viewport(self.pc, self.viewport);
        Ok(())
    }

    /// Pushes `push` and draws the triangle.
    fn draw(&self, push: &DeferredPush) {
        self.renderer
            .push_constants(self.pc, bytemuck::bytes_of(push));
        // SAFETY: recording inside a deferred pass with a full-screen pipeline bound (three
        // vertices from the vertex index, no vertex buffers).
        unsafe { self.pc.device().cmd_draw(self.pc.cmd, 3, 1, 0, 0) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn group_codes_are_distinct_exact_and_below_the_cleared_depth() {
        let codes: Vec<f32> = [0, 1, 2, 1000, 65534].map(group_depth).to_vec();
        for w in codes.windows(2) {
            assert!(w[0] < w[1]);
        }
        assert!(*codes.last().unwrap() < 1.0);
        // Exact: the product's f64 value is the same number.
        assert_eq!(group_depth(1000) as f64, 1001.0 / 131072.0);
    }

    /// Whether the pass of group `g` for surface `k` reaches a pixel whose samples see
    /// groups `lowest` to `highest` and `surfaces` surfaces of `lowest`, by the depth and
    /// stencil tests of the classification and group pipelines, with the highest group in
    /// the stencil.
    fn pass_reaches(k: u32, g: u32, lowest: u32, highest: u32, surfaces: u32, passes: u32) -> bool {
        let low_bits = group_stencil(highest);
        tests_pass(
            k,
            g,
            GroupStencil::Highest,
            lowest,
            low_bits,
            surfaces,
            passes,
        )
    }

    /// The depth and stencil tests of group `g`'s pass `k` at a pixel whose lowest group is
    /// `lowest`, whose stencil's low bits are `low_bits` and whose samples see `surfaces`
    /// surfaces of `lowest`.
    fn tests_pass(
        k: u32,
        g: u32,
        layout: GroupStencil,
        lowest: u32,
        low_bits: u32,
        surfaces: u32,
        passes: u32,
    ) -> bool {
        let (depth_compare, mask, reference) = surface_tests(k, g, layout);
        let depth_test = match depth_compare {
            vk::CompareOp::EQUAL => group_depth(g) == group_depth(lowest),
            _ => group_depth(g) >= group_depth(lowest),
        };
        let counted = surfaces.min(passes) - 1;
        let stencil = low_bits | counted << SURFACE_SHIFT;
        let stencil_test = reference & mask <= stencil & mask;
        depth_test && stencil_test
    }

    #[test]
    fn with_a_bit_per_group_a_group_pass_reaches_exactly_the_pixels_that_show_it() {
        // Every set of the six groups a pixel can show.
        for shown in 1u32..1 << SURFACE_SHIFT {
            let lowest = shown.trailing_zeros();
            for passes in [2, MAX_SURFACE_PASSES] {
                for g in 0..SURFACE_SHIFT {
                    for surfaces in 1..=4 {
                        let reaches = |k| {
                            tests_pass(k, g, GroupStencil::Bits, lowest, shown, surfaces, passes)
                        };
                        let case = format!("{g} in {shown:#08b}, {surfaces}/{passes}");
                        assert_eq!(reaches(0), shown & 1 << g != 0, "first pass of {case}");
                        for k in 1..passes {
                            let wanted = g == lowest && k < surfaces;
                            assert_eq!(reaches(k), wanted, "pass {k} of {case}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn frames_whose_opaque_groups_fit_the_stencil_take_a_bit_per_group() {
        assert_eq!(GroupStencil::for_groups([0, 1, 2, 5]), GroupStencil::Bits);
        assert_eq!(GroupStencil::for_groups([]), GroupStencil::Bits);
        assert_eq!(GroupStencil::for_groups([0, 6]), GroupStencil::Highest);
        assert_eq!(GroupStencil::for_groups([1000]), GroupStencil::Highest);
    }

    #[test]
    fn a_group_pass_reaches_every_pixel_its_group_is_in_and_no_other_below_63() {
        let groups = [0, 1, 2, 7, 62, 63, 64, 255, 256, 1000, 65534];
        for passes in [2, MAX_SURFACE_PASSES] {
            for &lowest in &groups {
                for &highest in groups.iter().filter(|&&h| h >= lowest) {
                    for &g in &groups {
                        for surfaces in 1..=4 {
                            let inside = lowest <= g && g <= highest;
                            let case = format!("{g}, {lowest}..={highest}, {surfaces}/{passes}");
                            // The first pass: every pixel the group may be in; exact unless
                            // saturated.
                            let first = pass_reaches(0, g, lowest, highest, surfaces, passes);
                            assert!(!inside || first, "first pass of {case}");
                            if highest < MAX_STENCIL_GROUP {
                                assert_eq!(first, inside, "first pass of {case}");
                            }
                            // The others: exactly the lowest group's further surfaces.
                            for k in 1..passes {
                                let reached = pass_reaches(k, g, lowest, highest, surfaces, passes);
                                let wanted = g == lowest && k < surfaces;
                                assert_eq!(reached, wanted, "pass {k} of {case}");
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn frames_of_subpixel_triangles_take_a_pass_per_surface() {
        // FlightHelmet: 94,722 triangles over 315×605 pixels at 1280×720, 32×60 at 128×128.
        assert_eq!(surface_passes(315 * 605, 94_722), 2);
        assert_eq!(surface_passes(32 * 60, 94_722), MAX_SURFACE_PASSES);
        assert_eq!(surface_passes(0, 0), 2);
    }

    #[test]
    fn the_stencil_layout_matches_the_shader() {
        let wgsl = include_str!("../../../../shaders/deferred.wgsl");
        assert!(wgsl.contains(&format!("const SURFACE_SHIFT: u32 = {SURFACE_SHIFT}u;")));
        assert!(wgsl.contains(&format!(
            "const MAX_STENCIL_GROUP: u32 = {MAX_STENCIL_GROUP:#x}u;"
        )));
        assert!(wgsl.contains(&format!(
            "const MAX_SURFACE_PASSES: u32 = {MAX_SURFACE_PASSES}u;"
        )));
    }
}
