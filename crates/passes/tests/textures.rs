//! Texture upload on lavapipe (validation on): mip chains of every generator (host, compute,
//! blits) in the right colour space (docs/textures.md §3: sRGB averaged in linear light), every
//! level the box average of the one above, the texture set's defaults, and the timing of a
//! 1024² chain.

use ashlight_device::testing::with_clean_context;
use ashlight_device::{Context, ReadbackImage};
use ashlight_passes::textures::{
    upload_textures, upload_textures_with, DefaultTexture, GpuTexture, MipGeneration, TextureSet,
    TEXTURE_ACCESS,
};
use ashlight_scene::{ColorSpace, MipmapFilter, Texture};

fn texture(width: u32, height: u32, pixels: Vec<u8>, color_space: ColorSpace) -> Texture {
    let name = format!("{width}x{height} {color_space:?}");
    Texture::from_rgba8(&name, (width, height), pixels, color_space)
}

fn upload_one(ctx: &Context, t: &Texture) -> GpuTexture {
    upload_one_with(ctx, t, MipGeneration::Auto)
}

fn upload_one_with(ctx: &Context, t: &Texture, mips: MipGeneration) -> GpuTexture {
    let (mut v, stats) = upload_textures_with(ctx, &[t], mips).expect("upload");
    let levels = v[0].mip_levels() - 1;
    // Each generator made every level, and no other generator ran.
    let made = match mips {
        // lavapipe is a CPU device: Auto makes the mips on the host.
        MipGeneration::Auto | MipGeneration::Host => (levels, 0, 0),
        MipGeneration::Compute => (0, levels, 0),
        MipGeneration::Blits => (0, 0, levels),
    };
    assert_eq!(
        (stats.host_levels, stats.mip_dispatches, stats.blits),
        made,
        "{mips:?}: levels made on the host, by dispatches, by blits"
    );
    v.remove(0)
}

const GENERATORS: [MipGeneration; 4] = [
    MipGeneration::Auto,
    MipGeneration::Host,
    MipGeneration::Compute,
    MipGeneration::Blits,
];

fn read(ctx: &Context, t: &GpuTexture, level: u32) -> ReadbackImage {
    ctx.read_image(t.image(), TEXTURE_ACCESS, level, 0)
        .expect("readback")
}

fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(c: f64) -> f64 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

fn checker_2x2() -> Vec<u8> {
    [0u8, 255, 255, 0]
        .iter()
        .flat_map(|&v| [v, v, v, 255])
        .collect()
}

#[test]
fn an_srgb_checker_averages_in_linear_light_and_a_linear_one_does_not() {
    with_clean_context(|ctx| {
        let srgb = upload_one(ctx, &texture(2, 2, checker_2x2(), ColorSpace::Srgb));
        let linear = upload_one(ctx, &texture(2, 2, checker_2x2(), ColorSpace::Linear));
        assert_eq!(srgb.mip_levels(), 2);
        assert_eq!(
            srgb.image().format(),
            ashlight_device::vk::Format::R8G8B8A8_SRGB
        );
        assert_eq!(
            linear.image().format(),
            ashlight_device::vk::Format::R8G8B8A8_UNORM
        );
        let s = read(ctx, &srgb, 1).rgba8(0, 0);
        let l = read(ctx, &linear, 1).rgba8(0, 0);
        println!("2x2 checker mip 1: sRGB {s:?}, linear {l:?}");
        for c in 0..3 {
            assert!(
                s[c].abs_diff(188) <= 1,
                "sRGB mip 1 stores {s:?}, want 188 (linear 0.5)"
            );
            assert!(
                l[c].abs_diff(128) <= 1,
                "UNORM mip 1 stores {l:?}, want 128"
            );
        }
        assert_eq!(s[3], 255);
    });
}

/// The box average of level `k` → `k+1` in the texture's colour space semantics.
fn box_down(level: &[[u8; 4]], w: u32, h: u32, srgb: bool) -> Vec<[u8; 4]> {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let mut out = Vec::new();
    for y in 0..nh {
        for x in 0..nw {
            let mut px = [0u8; 4];
            for (c, p) in px.iter_mut().enumerate() {
                let mut sum = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let v = level[((2 * y + dy) * w + 2 * x + dx) as usize][c] as f64 / 255.0;
                    sum += if srgb && c < 3 { srgb_to_linear(v) } else { v };
                }
                let avg = sum / 4.0;
                let enc = if srgb && c < 3 {
                    linear_to_srgb(avg)
                } else {
                    avg
                };
                *p = (enc * 255.0).round() as u8;
            }
            out.push(px);
        }
    }
    out
}

fn texels(r: &ReadbackImage) -> Vec<[u8; 4]> {
    (0..r.height)
        .flat_map(|y| (0..r.width).map(move |x| (x, y)))
        .map(|(x, y)| r.rgba8(x, y))
        .collect()
}

#[test]
fn every_mip_level_is_the_box_average_of_the_level_above() {
    with_clean_context(|ctx| {
        let n = 64u32;
        let pixels: Vec<u8> = (0..n * n)
            .flat_map(|i| {
                let (x, y) = (i % n, i / n);
                [
                    ((x * 4) % 256) as u8,
                    ((y * 37 + x * 11) % 256) as u8,
                    if (x / 3 + y / 5) % 2 == 0 { 20 } else { 230 },
                    (255 - x * 2) as u8,
                ]
            })
            .collect();
        // Every generator: on the host (what Auto picks on lavapipe), the compute shader and
        // the blit fallback.
        for mips in GENERATORS {
            for cs in [ColorSpace::Srgb, ColorSpace::Linear] {
                let t = upload_one_with(ctx, &texture(n, n, pixels.clone(), cs), mips);
                assert_eq!(t.mip_levels(), 7);
                let mut above = texels(&read(ctx, &t, 0));
                let mut worst = 0;
                for level in 1..t.mip_levels() {
                    let w = n >> (level - 1);
                    let want = box_down(&above, w, w, cs == ColorSpace::Srgb);
                    let got = texels(&read(ctx, &t, level));
                    assert_eq!(got.len(), want.len());
                    for (i, (g, e)) in got.iter().zip(&want).enumerate() {
                        for c in 0..4 {
                            let d = g[c].abs_diff(e[c]);
                            worst = worst.max(d);
                            assert!(
                                d <= 1,
                                "{mips:?} {cs:?} level {level} texel {i}: {g:?} vs {e:?}"
                            );
                        }
                    }
                    above = got;
                }
                println!(
                    "{mips:?} {cs:?} 64² chain: worst difference from the box average {worst}/255"
                );
            }
        }
    });
}

#[test]
fn odd_sizes_get_a_full_chain_of_in_range_averages() {
    // 5×3 → 2×1 → 1×1: each texel is the mean of its footprint in the level above, so a
    // constant texture stays that constant at every level, whichever generator runs.
    with_clean_context(|ctx| {
        for mips in GENERATORS {
            let t = upload_one_with(
                ctx,
                &texture(5, 3, [90, 160, 30, 255].repeat(15), ColorSpace::Srgb),
                mips,
            );
            assert_eq!(t.mip_levels(), 3);
            for level in 0..3 {
                let r = read(ctx, &t, level);
                assert_eq!(
                    (r.width, r.height),
                    ((5 >> level).max(1), (3 >> level).max(1))
                );
                for texel in texels(&r) {
                    for (c, want) in texel.iter().zip([90u8, 160, 30, 255]) {
                        assert!(
                            c.abs_diff(want) <= 1,
                            "{mips:?} level {level}: {texel:?}, expected about [90, 160, 30, 255]"
                        );
                    }
                }
            }
        }
    });
}

#[test]
fn a_texture_set_dedupes_images_and_provides_defaults() {
    with_clean_context(|ctx| {
        let shared = texture(4, 4, vec![200; 64], ColorSpace::Srgb);
        let mut unmipped = shared.clone();
        unmipped.sampler.mipmap_filter = MipmapFilter::None;
        let set = TextureSet::from_textures(ctx, &[shared.clone(), shared, unmipped]).unwrap();
        assert_eq!(set.len(), 3);
        assert_eq!(set.stats().textures, 6, "three textures and three defaults");
        assert_eq!(
            set.stats().images,
            5,
            "the two identical textures share one image"
        );
        assert_eq!(set.get(0).unwrap().view(), set.get(1).unwrap().view());
        assert_eq!(
            set.get(2).unwrap().mip_levels(),
            1,
            "no mipmapping, one level"
        );
        assert!(set.get(3).is_none());
        for (d, want) in [
            (DefaultTexture::WhiteSrgb, [255, 255, 255, 255]),
            (DefaultTexture::FlatNormal, [128, 128, 255, 255]),
            (DefaultTexture::WhiteLinear, [255, 255, 255, 255]),
        ] {
            let t = set.default_texture(d);
            assert_eq!(read(ctx, t, 0).rgba8(0, 0), want, "{d:?}");
            assert_eq!(set.binding(None, d), t.binding());
        }
    });
}

#[test]
fn bad_pixels_are_a_typed_error() {
    with_clean_context(|ctx| {
        let bad = texture(4, 4, vec![0; 10], ColorSpace::Linear);
        let err = upload_textures(ctx, &[&bad]).err().expect("must fail");
        assert!(err.to_string().contains("needs 64 bytes"), "{err}");
    });
}

#[test]
fn timing_of_a_1024_squared_mip_chain() {
    with_clean_context(|ctx| {
        let n = 1024u32;
        let pixels: Vec<u8> = (0..n * n * 4).map(|i| (i % 251) as u8).collect();
        let t = texture(n, n, pixels, ColorSpace::Srgb);
        let start = std::time::Instant::now();
        let (v, stats) = upload_textures(ctx, &[&t]).unwrap();
        assert_eq!(v[0].mip_levels(), 11);
        println!(
            "1024² sRGB upload + mip chain ({} levels from the host, {} compute dispatches, \
             {} blits): {:.1} ms, {:.1} ms of it waiting for the GPU",
            stats.host_levels,
            stats.mip_dispatches,
            stats.blits,
            start.elapsed().as_secs_f64() * 1e3,
            stats.gpu_time.as_secs_f64() * 1e3
        );
    });
}
