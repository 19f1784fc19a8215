//! The tone-map pass (tonemap.wgsl): HDR in, exposure, an operator, sRGB encoding, 8-bit or
//! float out — mapped only where the frame drew anything.
//!
//! Outside the region its draws can cover, a lit frame's HDR image holds the lighting pass's
//! clear colour and nothing else. Mapping those texels one by one is most of the pass for a
//! model in the middle of the frame (lavapipe pays per texel: the load, the operator and the
//! sRGB curve), so with a [`DrawnRegion`] the colour is mapped once here, the output is
//! cleared to it, and the shader maps only the region — writing that same value for the
//! texels inside it that hold the clear colour, so that no seam can tell the two apart.

use super::draw::first_level;
use super::formats::LDR_FORMAT;
use super::frame_plan::PreparedFrame;
use super::frame_resources::FrameResources;
use super::image_pass::{self, ImageJob, ImagePipeline};
use super::scene::GpuScene;
use super::screen::screen_rect;
use super::settings::Tonemap;
use super::tonemap_curves;
use ash::vk;
use ashlight_graph::ImageInfo;
use ashlight_graph::{Graph, PassKind};
use ashlight_graph::{Handle, Image};
use glam::DVec3;

/// Where the tone-map pass writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TonemapOutput {
    /// `R8G8B8A8_UNORM` holding sRGB-encoded values (8-bit PNG).
    Unorm8,
    /// `R32G32B32A32_SFLOAT` holding sRGB-encoded values (16-bit PNG).
    Float32,
}

/// How the tone-map pass maps and encodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TonemapParams {
    /// The operator.
    pub operator: Tonemap,
    /// Exposure in EV.
    pub exposure_ev: f32,
    /// The output format.
    pub output: TonemapOutput,
    /// Divide colour by alpha before mapping (transparent backgrounds: the output has
    /// straight alpha).
    pub unpremultiply: bool,
    /// Where the HDR image can hold anything but one colour (`None`: anywhere).
    pub drawn: Option<DrawnRegion>,
}

/// The part of an HDR image a frame drew in: every texel outside `rect` is the clear colour
/// (see `LightingRenderer::drawn_region`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawnRegion {
    /// The pixels anything can have been drawn in.
    pub rect: vk::Rect2D,
    /// The colour of every other pixel (linear, premultiplied alpha).
    pub background: [f32; 4],
}

/// `TonemapPush` in tonemap.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct TonemapPush {
    op: u32,
    exposure: f32,
    unpremultiply: u32,
    has_background: u32,
    origin: [u32; 2],
    background_texel: [u32; 2],
    background: [f32; 4],
}

/// What the pass writes for `background` (as a half-float HDR image stores it): the
/// shader's `final_colour` evaluated on the CPU, and for 8-bit output rounded to the value
/// the texel will hold, so that clearing to it and storing it give the same texel.
pub(super) fn mapped_background(params: &TonemapParams, background: [f32; 4]) -> [f32; 4] {
    let [r, g, b, a] = background.map(|x| f64::from(half::f16::from_f32(x).to_f32()));
    let mut rgb = DVec3::new(r, g, b);
    if params.unpremultiply && a > 0.0 {
        rgb /= a;
    }
    let exposure = f64::from(params.exposure_ev.exp2());
    let encoded = tonemap_curves::encoded(params.operator, exposure, rgb);
    let out = [encoded.x, encoded.y, encoded.z, a.clamp(0.0, 1.0)];
    out.map(|v| match params.output {
        TonemapOutput::Unorm8 => ((v * 255.0).round() / 255.0) as f32,
        TonemapOutput::Float32 => v as f32,
    })
}

/// A texel of `extent` outside `rect` (the four corners are tried; none when `rect`
/// covers them all, and so the whole image).
fn texel_outside(rect: vk::Rect2D, extent: vk::Extent2D) -> Option<[u32; 2]> {
    let inside = |x: u32, y: u32| {
        let (x, y) = (x as i64, y as i64);
        let (x0, y0) = (i64::from(rect.offset.x), i64::from(rect.offset.y));
        x >= x0
            && y >= y0
            && x < x0 + i64::from(rect.extent.width)
            && y < y0 + i64::from(rect.extent.height)
    };
    let (w, h) = (extent.width.max(1) - 1, extent.height.max(1) - 1);
    [[0, 0], [w, 0], [0, h], [w, h]]
        .into_iter()
        .find(|&[x, y]| !inside(x, y))
}

/// The region of `frame`'s HDR image its draws can cover (their projected bounds, one pixel
/// wider, within the viewport); every other texel holds the clear colour. `None` when the
/// background is drawn too (an environment map shown behind the scene).
pub(super) fn drawn_region(
    resources: &FrameResources,
    frame: &PreparedFrame,
    scene: &GpuScene,
) -> Option<DrawnRegion> {
    if resources.background() {
        return None;
    }
    let rect = screen_rect(
        &frame.draw_bounds,
        0..scene.draws.len(),
        frame.viewport_rect(),
    );
    Some(DrawnRegion {
        rect,
        background: frame.settings.background,
    })
}

/// Adds the tone-map compute pass: `hdr` (linear) scaled by 2^EV, mapped, clamped and
/// sRGB-encoded into a new image of `extent` — with a [`TonemapParams::drawn`] region, a
/// clear to the mapped background and the shader over the region only.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    (hdr, extent): (Handle<Image>, vk::Extent2D),
    params: TonemapParams,
) -> Handle<Image> {
    let format = match params.output {
        TonemapOutput::Unorm8 => LDR_FORMAT,
        TonemapOutput::Float32 => vk::Format::R32G32B32A32_SFLOAT,
    };
    let select: ImagePipeline = match params.output {
        TonemapOutput::Unorm8 => |p| &p.tonemap,
        TonemapOutput::Float32 => |p| &p.tonemap_float,
    };
    let mut push = TonemapPush {
        op: params.operator.id(),
        exposure: params.exposure_ev.exp2(),
        unpremultiply: u32::from(params.unpremultiply),
        has_background: 0,
        origin: [0, 0],
        background_texel: [0, 0],
        background: [0.0; 4],
    };
    let info = ImageInfo::d2("ldr", format, extent.width, extent.height);
    let drawn = params
        .drawn
        .and_then(|d| texel_outside(d.rect, extent).map(|texel| (d, texel)));
    let Some((drawn, texel)) = drawn else {
        let push = bytemuck::cast_slice(&[push]).to_vec();
        return image_pass::add(graph, resources, "tonemap", (hdr, info), select, push);
    };
    let background = mapped_background(&params, drawn.background);
    let target = add_background(graph, info, background);
    push.has_background = 1;
    push.origin = [drawn.rect.offset.x as u32, drawn.rect.offset.y as u32];
    push.background_texel = texel;
    push.background = background;
    let job = ImageJob {
        select,
        push: bytemuck::cast_slice(&[push]).to_vec(),
        region: Some(drawn.rect.extent),
        keep: true,
    };
    image_pass::add_into(graph, resources, "tonemap", (hdr, target), job)
}

/// Adds a new image `info` cleared to `background` (the mapped colour every texel outside
/// the drawn region gets).
fn add_background(graph: &mut Graph<'_>, info: ImageInfo, background: [f32; 4]) -> Handle<Image> {
    let target = graph.create_image(info);
    let mut clear = graph.add_pass("tonemap background", PassKind::Compute);
    let target = clear.transfer_dst(target);
    clear.execute(move |pc| {
        let image = pc.image(target)?;
        let range = first_level(vk::ImageAspectFlags::COLOR, 1);
        let value = vk::ClearColorValue {
            float32: background,
        };
        // SAFETY: recording outside rendering; the pass declared the image a transfer
        // destination, so it is in TRANSFER_DST_OPTIMAL.
        unsafe {
            pc.device().cmd_clear_color_image(
                pc.cmd,
                image.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &value,
                &[range],
            )
        };
        Ok(())
    });
    target
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(operator: Tonemap, output: TonemapOutput) -> TonemapParams {
        TonemapParams {
            operator,
            exposure_ev: 0.0,
            output,
            unpremultiply: false,
            drawn: None,
        }
    }

    #[test]
    fn the_mapped_background_is_the_shaders_value_and_a_whole_8_bit_step() {
        let p = params(Tonemap::None, TonemapOutput::Unorm8);
        // 0.5 in sRGB is 0.7354 → 188/255; alpha carried.
        let [r, g, b, a] = mapped_background(&p, [0.5, 0.5, 0.5, 1.0]);
        assert_eq!((r * 255.0).round(), 188.0);
        assert_eq!(r * 255.0, (r * 255.0).round());
        assert_eq!((r, g, a), (b, b, 1.0));
        let f = mapped_background(&params(Tonemap::None, TonemapOutput::Float32), [0.5; 4]);
        assert!((f[0] - 0.735_357).abs() < 1e-5, "{f:?}");
        // A transparent background stays transparent black when unpremultiplied.
        let mut t = p;
        t.unpremultiply = true;
        assert_eq!(mapped_background(&t, [0.0; 4]), [0.0; 4]);
    }

    #[test]
    fn a_texel_outside_the_region_is_found_unless_it_covers_the_image() {
        let extent = vk::Extent2D {
            width: 100,
            height: 50,
        };
        let rect = |x, y, w, h| vk::Rect2D {
            offset: vk::Offset2D { x, y },
            extent: vk::Extent2D {
                width: w,
                height: h,
            },
        };
        assert_eq!(texel_outside(rect(10, 10, 20, 20), extent), Some([0, 0]));
        assert_eq!(texel_outside(rect(0, 0, 50, 50), extent), Some([99, 0]));
        assert_eq!(texel_outside(rect(0, 0, 100, 49), extent), Some([0, 49]));
        assert_eq!(texel_outside(rect(0, 0, 100, 50), extent), None);
    }
}
