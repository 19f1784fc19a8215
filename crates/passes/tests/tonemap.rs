//! The tone-map pass against the CPU reference on HDR ramps: every operator, with and
//! without exposure, sRGB-encoded to 8 bits — within 1/255 everywhere.

use ash::vk;
use ashlight_device::testing::with_clean_context;
use ashlight_device::{Access, FrameRing, Image, ImageDesc, ShaderStages};
use ashlight_graph::{Executor, Graph, ImportedImage};
use ashlight_passes::{LightingRenderer, Tonemap, TonemapOutput, TonemapParams};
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
                    drawn: None,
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

/// An HDR image of the clear colour `background` but for a block of other colours at
/// (20..44, 10..22) of a 64×32 image; a block texel equal to the background is kept too.
fn image_with_a_drawn_block(
    ctx: &ashlight_device::Context,
    background: [f32; 4],
) -> (Image, Access) {
    let (w, h) = (64, 32);
    let mut texels = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let inside = (20..44).contains(&x) && (10..22).contains(&y);
            let t = x as f32 / 8.0;
            let rgba = match (inside, x % 5) {
                (false, _) | (true, 0) => background,
                (true, _) => [t, 0.5 * t, 0.25 + 0.1 * y as f32, 0.5 + 0.02 * x as f32],
            };
            for c in rgba {
                texels.extend_from_slice(&half::f16::from_f32(c).to_le_bytes());
            }
        }
    }
    let hdr = Image::new(
        ctx,
        &ImageDesc::d2(
            "block",
            vk::Format::R16G16B16A16_SFLOAT,
            w,
            h,
            vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
        ),
    )
    .unwrap();
    let sampled = Access::SampledRead(ShaderStages::COMPUTE);
    ctx.upload_image(&hdr, &texels, sampled).unwrap();
    (hdr, sampled)
}

/// The mapped image's texels as f32 channels (8-bit ones scaled to 0..1).
fn channels(bytes: &[u8], output: TonemapOutput) -> Vec<[f32; 4]> {
    match output {
        TonemapOutput::Unorm8 => bytes
            .chunks(4)
            .map(|t| std::array::from_fn(|i| t[i] as f32 / 255.0))
            .collect(),
        TonemapOutput::Float32 => bytes
            .chunks(16)
            .map(|t| {
                std::array::from_fn(|i| f32::from_le_bytes(t[4 * i..4 * i + 4].try_into().unwrap()))
            })
            .collect(),
    }
}

/// Whether texel `i` of the 64×32 image shows the clear colour: outside the drawn block
/// (20..44 × 10..22) or on one of its every-fifth-column holes.
fn is_background(i: usize) -> bool {
    let (x, y) = (i % 64, i / 64);
    !((20..44).contains(&x) && (10..22).contains(&y)) || x % 5 == 0
}

/// The region-mapped image equals the fully mapped one on drawn texels, and holds one value
/// for every background texel, within one 8-bit step of the shader's mapping.
fn assert_same_mapping(
    region: &[[f32; 4]],
    everywhere: &[[f32; 4]],
    output: TonemapOutput,
    case: &str,
) {
    let first = region[0];
    let tolerance = match output {
        TonemapOutput::Unorm8 => 1.0 / 255.0 + 1e-6,
        TonemapOutput::Float32 => 1e-5,
    };
    for i in 0..64 * 32 {
        let what = format!("{case}, texel {i}");
        if is_background(i) {
            // No seam between the region and the rest.
            assert_eq!(region[i], first, "{what}");
            let off = (0..4).map(|c| (region[i][c] - everywhere[i][c]).abs());
            assert!(off.fold(0.0, f32::max) <= tolerance, "{what}");
        } else {
            assert_eq!(region[i], everywhere[i], "{what}");
        }
    }
}

#[test]
fn mapping_only_the_drawn_region_gives_the_image_mapping_every_texel_gives() {
    use ashlight_passes::DrawnRegion;
    with_clean_context(|ctx| {
        let renderer = LightingRenderer::new(ctx, 1).unwrap();
        let mut ring = FrameRing::new(ctx, 1).unwrap();
        let mut executor = Executor::new(ctx, 1);
        let extent = vk::Extent2D {
            width: 64,
            height: 32,
        };
        // Not a multiple of the shader's 8×8 workgroups, nor at a multiple of 8.
        let rect = vk::Rect2D {
            offset: vk::Offset2D { x: 19, y: 9 },
            extent: vk::Extent2D {
                width: 26,
                height: 14,
            },
        };
        use TonemapOutput::{Float32, Unorm8};
        let cases = [
            (
                [0.2, 0.2, 0.3, 1.0],
                Tonemap::PbrNeutral,
                0.0,
                Unorm8,
                false,
            ),
            ([3.0, 0.01, 0.7, 1.0], Tonemap::Aces, 1.0, Unorm8, false),
            ([0.5, 0.4, 0.3, 1.0], Tonemap::None, -0.5, Float32, false),
            ([0.1, 0.05, 0.0, 0.5], Tonemap::Reinhard, 0.0, Unorm8, true),
            ([0.0; 4], Tonemap::PbrNeutral, 0.0, Float32, true),
        ];
        for (background, operator, exposure_ev, output, unpremultiply) in cases {
            let (hdr, sampled) = image_with_a_drawn_block(ctx, background);
            let mut map = |drawn: Option<DrawnRegion>| {
                let cmd = ring.begin().unwrap();
                let mut g = Graph::new();
                let input = g.import_image(ImportedImage::from_image(&hdr, sampled, sampled));
                let params = TonemapParams {
                    operator,
                    exposure_ev,
                    output,
                    unpremultiply,
                    drawn,
                };
                let ldr = renderer.add_tonemap(&mut g, input, extent, params);
                g.export(ldr, Access::TransferRead);
                let out = executor.execute(g.compile().unwrap(), cmd, 0).unwrap();
                ring.end(&[], &[]).unwrap();
                ring.wait_all().unwrap();
                let image = out.image(ldr).unwrap();
                let bytes = ctx.read_image(&image, Access::TransferRead, 0, 0).unwrap();
                channels(&bytes.tight(), output)
            };
            let everywhere = map(None);
            let region = map(Some(DrawnRegion { rect, background }));
            assert_eq!(everywhere.len(), region.len());
            let case = format!("{operator:?} {output:?} {background:?}");
            assert_same_mapping(&region, &everywhere, output, &case);
        }
    });
}
