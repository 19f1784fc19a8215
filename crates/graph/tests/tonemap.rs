//! The tone-map pass against the CPU reference on HDR ramps: every operator, with and
//! without exposure, sRGB-encoded to 8 bits — within 1/255 everywhere.

use ash::vk;
use ashlight_device::testing::with_clean_context;
use ashlight_device::{Access, FrameRing, Image, ImageDesc, ShaderStages};
use ashlight_graph::passes::{LightingRenderer, Tonemap, TonemapOutput, TonemapParams};
use ashlight_graph::{Executor, Graph, ImportedImage};
use ashlight_reference::tonemap::{FinalPass, OutputEncoding, ToneMap};
use glam::DVec3;

const W: u32 = 256;
const H: u32 = 3;

#[test]
fn every_operator_and_the_srgb_encode_match_the_reference_on_a_ramp() {
    with_clean_context(|ctx| {
        // Row 0: 0..1 (the sRGB curve); row 1: 0..8 (compression); row 2: coloured 0..4.
        let mut texels = Vec::new();
        for y in 0..H {
            for x in 0..W {
                let t = x as f32 / (W - 1) as f32;
                let rgb = match y {
                    0 => [t, t, t],
                    1 => [8.0 * t, 8.0 * t, 8.0 * t],
                    _ => [4.0 * t, 2.0 * t * t, 0.5 + t],
                };
                for c in rgb.iter().chain([&1.0]) {
                    texels.extend_from_slice(&half::f16::from_f32(*c).to_le_bytes());
                }
            }
        }
        let hdr = Image::new(
            ctx,
            &ImageDesc::d2(
                "ramp",
                vk::Format::R16G16B16A16_SFLOAT,
                W,
                H,
                vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_DST
                    | vk::ImageUsageFlags::TRANSFER_SRC,
            ),
        )
        .unwrap();
        let sampled = Access::SampledRead(ShaderStages::COMPUTE);
        ctx.upload_image(&hdr, &texels, sampled).unwrap();
        let stored = ctx.read_image(&hdr, sampled, 0, 0).unwrap();
        let renderer = LightingRenderer::new(ctx, 1).unwrap();
        let mut ring = FrameRing::new(ctx, 1).unwrap();
        let mut executor = Executor::new(ctx, 1);
        for (op, reference_op, ev) in [
            (Tonemap::None, ToneMap::Clamp, 0.0f32),
            (Tonemap::Reinhard, ToneMap::Reinhard, 0.0),
            (Tonemap::Aces, ToneMap::AcesFitted, 0.0),
            (Tonemap::PbrNeutral, ToneMap::KhronosPbrNeutral, 0.0),
            (Tonemap::Reinhard, ToneMap::Reinhard, 1.5),
            (Tonemap::PbrNeutral, ToneMap::KhronosPbrNeutral, -1.0),
        ] {
            let cmd = ring.begin().unwrap();
            let mut g = Graph::new();
            let input = g.import_image(ImportedImage::from_image(&hdr, sampled, sampled));
            let ldr = renderer.add_tonemap(
                &mut g,
                input,
                vk::Extent2D {
                    width: W,
                    height: H,
                },
                TonemapParams {
                    operator: op,
                    exposure_ev: ev,
                    output: TonemapOutput::Unorm8,
                    unpremultiply: false,
                },
            );
            g.export(ldr, Access::TransferRead);
            let out = executor.execute(g.compile().unwrap(), cmd, 0).unwrap();
            ring.end(&[], &[]).unwrap();
            ring.wait_all().unwrap();
            let image = out.image(ldr).unwrap();
            let ldr = ctx.read_image(&image, Access::TransferRead, 0, 0).unwrap();
            let pass = FinalPass {
                exposure: 2f64.powf(ev as f64),
                tone_map: reference_op,
                encoding: OutputEncoding::Srgb,
            };
            let mut worst = 0;
            for y in 0..H {
                for x in 0..W {
                    let v = stored.rgba_f32(x, y);
                    let want = pass.apply(DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64));
                    let got = ldr.rgba8(x, y);
                    for c in 0..3 {
                        worst = worst.max(want[c].abs_diff(got[c]));
                    }
                    assert_eq!(got[3], 255, "alpha is carried through");
                }
            }
            println!("{op:?} at {ev:+} EV: worst difference {worst}/255");
            assert!(worst <= 1, "{op:?} at {ev} EV: worst {worst}");
        }
    });
}
