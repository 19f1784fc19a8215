//! Environment maps on lavapipe (validation on): equirect → cube against the CPU lookup of
//! each texel's direction (synthetic gradient and the real spiaggia .hdr), irradiance and
//! prefiltering of a constant environment, the BRDF table against a CPU integration, and the
//! disk cache (miss, hit without compute passes, corrupted file).

use ashlight_device::testing::with_clean_context;
use ashlight_device::Context;
use ashlight_passes::textures::{
    cube_texel_direction, direction_to_equirect_uv, CacheDir, CacheStatus, EnvironmentMaps,
    EnvironmentOptions, EnvironmentParams, EquirectImage, TEXTURE_ACCESS,
};
use std::f64::consts::PI;
use std::path::PathBuf;

fn spiaggia() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/assets/environment/spiaggia_di_mondello_1k.hdr")
}

/// A fresh, empty cache folder for one test.
fn temp_cache(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlight-env-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn uncached(params: EnvironmentParams) -> EnvironmentOptions {
    EnvironmentOptions {
        params,
        cache: CacheDir::Disabled,
    }
}

/// A smooth equirect, periodic in u: bilinear filtering changes it little.
fn gradient(width: u32, height: u32) -> EquirectImage {
    let mut rgba = Vec::new();
    for y in 0..height {
        for x in 0..width {
            let u = (x as f32 + 0.5) / width as f32;
            let v = (y as f32 + 0.5) / height as f32;
            let a = std::f32::consts::TAU * u;
            rgba.extend([
                0.5 + 0.4 * a.sin(),
                v,
                0.5 + 0.3 * a.cos() * (std::f32::consts::PI * v).sin(),
                1.0,
            ]);
        }
    }
    EquirectImage::from_rgba_f32(width, height, rgba, "gradient").unwrap()
}

/// The worst error of the cube's level-0 texels (a grid of them on every face) against the
/// CPU lookup of their directions; `tolerance(expected, footprint (min, max))` bounds each.
fn compare_cube(
    ctx: &Context,
    maps: &EnvironmentMaps,
    source: &EquirectImage,
    tolerance: impl Fn(f32, (f32, f32)) -> f32,
) -> f32 {
    let size = maps.params().cube_size;
    let mut worst = 0.0f32;
    for face in 0..6 {
        let r = ctx
            .read_image(maps.cube(), TEXTURE_ACCESS, 0, face)
            .unwrap();
        for y in (0..size).step_by(5) {
            for x in (0..size).step_by(3) {
                let d = cube_texel_direction(face, x, y, size);
                let want = source.radiance(d);
                let uv = direction_to_equirect_uv(d);
                let got = r.rgba_f32(x, y);
                for c in 0..3 {
                    let err = (got[c] - want[c]).abs();
                    worst = worst.max(err);
                    let tol = tolerance(want[c], source.footprint_range(uv));
                    assert!(
                        err <= tol,
                        "face {face} texel ({x}, {y}) dir {d}: GPU {got:?} vs CPU {want} (tol {tol})"
                    );
                }
            }
        }
    }
    worst
}

#[test]
fn cube_texels_equal_the_equirect_lookup_of_their_direction() {
    with_clean_context(|ctx| {
        let source = gradient(128, 64);
        let maps =
            EnvironmentMaps::from_equirect(ctx, &source, &uncached(EnvironmentParams::small()))
                .unwrap();
        let worst = compare_cube(ctx, &maps, &source, |want, _| 2e-3 + 2e-3 * want);
        println!("gradient 128x64 -> 64² cube: worst error {worst:.5}");
        // Prefiltered level 0 (roughness 0) samples the cube by direction through Vulkan's
        // own face selection: equal to the CPU lookup if both conventions agree.
        let n = maps.params().prefiltered_size;
        for face in 0..6 {
            let r = ctx
                .read_image(maps.prefiltered(), TEXTURE_ACCESS, 0, face)
                .unwrap();
            for (x, y) in [(0, 0), (n - 1, 3), (n / 2, n / 2), (5, n - 2)] {
                let want = source.radiance(cube_texel_direction(face, x, y, n));
                let got = r.rgba_f32(x, y);
                for c in 0..3 {
                    assert!(
                        (got[c] - want[c]).abs() < 0.02,
                        "prefiltered face {face} ({x}, {y}): {got:?} vs {want}"
                    );
                }
            }
        }
    });
}

#[test]
fn the_spiaggia_hdr_converts_to_a_cube_that_matches_the_cpu_lookup() {
    with_clean_context(|ctx| {
        let source = EquirectImage::load(spiaggia()).unwrap();
        assert_eq!((source.width(), source.height()), (1024, 512));
        let params = EnvironmentParams {
            cube_size: 32,
            ..EnvironmentParams::small()
        };
        let maps = EnvironmentMaps::from_equirect(ctx, &source, &uncached(params)).unwrap();
        // Half floats, plus what the filter's 8-bit weights and the GPU's atan2/acos error
        // (a few hundredths of a texel) make of the contrast between the blended texels.
        let worst = compare_cube(ctx, &maps, &source, |want, (lo, hi)| {
            1e-3 + 2e-3 * want + 0.05 * (hi - lo)
        });
        println!("spiaggia 1024x512 -> 32² cube: worst absolute error {worst:.5}");
    });
}

fn constant(c: [f32; 3]) -> EquirectImage {
    let rgba = (0..32 * 16).flat_map(|_| [c[0], c[1], c[2], 1.0]).collect();
    EquirectImage::from_rgba_f32(32, 16, rgba, "constant").unwrap()
}

#[test]
fn a_constant_environment_gives_that_constant_as_irradiance_and_prefiltered_radiance() {
    with_clean_context(|ctx| {
        let c = [0.8f32, 0.35, 2.5];
        let params = EnvironmentParams::small();
        let maps = EnvironmentMaps::from_equirect(ctx, &constant(c), &uncached(params)).unwrap();
        let mut worst = 0.0f32;
        let mut check = |what: &str, v: [f32; 4]| {
            for i in 0..3 {
                let rel = (v[i] - c[i]).abs() / c[i];
                worst = worst.max(rel);
                assert!(rel < 0.01, "{what}: {v:?} vs {c:?}");
            }
        };
        for face in 0..6 {
            let irr = ctx
                .read_image(maps.irradiance(), TEXTURE_ACCESS, 0, face)
                .unwrap();
            for (x, y) in [(0, 0), (7, 9), (15, 15)] {
                check(&format!("irradiance face {face}"), irr.rgba_f32(x, y));
            }
            for level in 0..params.prefiltered_levels {
                let p = ctx
                    .read_image(maps.prefiltered(), TEXTURE_ACCESS, level, face)
                    .unwrap();
                check(
                    &format!("prefiltered level {level} face {face}"),
                    p.rgba_f32(0, 0),
                );
            }
        }
        println!("constant environment: worst relative error {worst:.5}");
    });
}

/// The split-sum scale and bias by midpoint quadrature over the half vector (not the GPU's
/// importance sampling): A, B = ∫ D·G·(v·h)/(n·v) · (1 − Fc, Fc) dω_h over n·l > 0, with GGX
/// D (α = roughness²), Smith–Schlick G with k = α/2, Fc = (1 − v·h)⁵.
fn cpu_split_sum(n_dot_v: f64, roughness: f64) -> (f64, f64) {
    let alpha = roughness * roughness;
    let a2 = alpha * alpha;
    let k = alpha / 2.0;
    let g1 = |x: f64| x / (x * (1.0 - k) + k);
    let v = (((1.0 - n_dot_v * n_dot_v).max(0.0)).sqrt(), 0.0, n_dot_v);
    let (nt, np) = (1500, 180);
    let (dt, dp) = (PI / 2.0 / nt as f64, PI / np as f64);
    let (mut a, mut b) = (0.0, 0.0);
    for i in 0..nt {
        let theta = (i as f64 + 0.5) * dt;
        let (st, ct) = theta.sin_cos();
        let d = a2 / (PI * (ct * ct * (a2 - 1.0) + 1.0).powi(2));
        for j in 0..np {
            // φ over [0, π], doubled: the integrand is symmetric about the n-v plane.
            let phi = (j as f64 + 0.5) * dp;
            let h = (st * phi.cos(), st * phi.sin(), ct);
            let v_dot_h = v.0 * h.0 + v.2 * h.2;
            let n_dot_l = 2.0 * v_dot_h * h.2 - v.2;
            if n_dot_l <= 0.0 || v_dot_h <= 0.0 {
                continue;
            }
            let w = d * g1(n_dot_v) * g1(n_dot_l) * v_dot_h / n_dot_v * st * dt * dp * 2.0;
            let fc = (1.0 - v_dot_h).powi(5);
            a += w * (1.0 - fc);
            b += w * fc;
        }
    }
    (a, b)
}

#[test]
fn the_brdf_table_matches_a_cpu_integration() {
    with_clean_context(|ctx| {
        let params = EnvironmentParams {
            brdf_samples: 512,
            ..EnvironmentParams::small()
        };
        let maps =
            EnvironmentMaps::from_equirect(ctx, &constant([1.0; 3]), &uncached(params)).unwrap();
        let n = params.brdf_lut_size;
        let lut = maps.brdf_lut_texels(ctx).unwrap();
        for (x, y) in [(6, 10), (16, 16), (28, 24), (10, 30), (30, 6), (3, 20)] {
            let n_dot_v = (x as f64 + 0.5) / n as f64;
            let roughness = (y as f64 + 0.5) / n as f64;
            let (a, b) = cpu_split_sum(n_dot_v, roughness);
            let [ga, gb] = lut[(y * n + x) as usize];
            println!(
                "n·v {n_dot_v:.3} roughness {roughness:.3}: GPU ({ga:.4}, {gb:.4}) CPU ({a:.4}, {b:.4})"
            );
            // 2 % of the sum A + B (the response to F0 = 1) bounds each term.
            let tol = 0.02 * (a + b);
            assert!((ga as f64 - a).abs() <= tol, "scale at ({x}, {y})");
            assert!((gb as f64 - b).abs() <= tol, "bias at ({x}, {y})");
        }
    });
}

fn texels(ctx: &Context, maps: &EnvironmentMaps) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for image in [maps.cube(), maps.irradiance(), maps.prefiltered()] {
        for level in 0..image.desc().mip_levels {
            for face in 0..6 {
                out.push(
                    ctx.read_image(image, TEXTURE_ACCESS, level, face)
                        .unwrap()
                        .tight(),
                );
            }
        }
    }
    out.push(bytemuck_lut(&maps.brdf_lut_texels(ctx).unwrap()));
    out
}

fn bytemuck_lut(lut: &[[f32; 2]]) -> Vec<u8> {
    lut.iter().flatten().flat_map(|v| v.to_le_bytes()).collect()
}

#[test]
fn the_second_load_is_a_cache_hit_without_compute_and_a_corrupted_file_is_recomputed() {
    let dir = temp_cache("cache");
    let options = EnvironmentOptions {
        params: EnvironmentParams {
            cube_size: 32,
            ..EnvironmentParams::small()
        },
        cache: CacheDir::At(dir.clone()),
    };
    let (first, file) = with_clean_context(|ctx| {
        let maps = EnvironmentMaps::load(ctx, spiaggia(), &options).unwrap();
        let s = maps.stats();
        assert_eq!(s.cache, CacheStatus::Miss);
        assert!(s.compute_dispatches > 0);
        assert_eq!(s.store_error, None);
        println!(
            "spiaggia at test sizes, computed: {} dispatches, {:.1} ms",
            s.compute_dispatches,
            s.gpu_time.as_secs_f64() * 1e3
        );
        (texels(ctx, &maps), s.cache_file.clone().unwrap())
    });
    assert!(file.exists(), "{}", file.display());
    with_clean_context(|ctx| {
        let maps = EnvironmentMaps::load(ctx, spiaggia(), &options).unwrap();
        let s = maps.stats();
        assert_eq!(s.cache, CacheStatus::Hit);
        assert_eq!(s.compute_dispatches, 0, "a hit runs no compute pass");
        println!(
            "spiaggia from the cache: {:.1} ms ({} bytes)",
            s.gpu_time.as_secs_f64() * 1e3,
            std::fs::metadata(&file).unwrap().len()
        );
        assert!(
            texels(ctx, &maps) == first,
            "cached texels differ from computed ones"
        );
    });
    // Flip a byte in the middle, then truncate: each time the maps are recomputed.
    let mut bytes = std::fs::read(&file).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0xff;
    std::fs::write(&file, &bytes).unwrap();
    let damaged: [&dyn Fn(&PathBuf); 2] = [&|_| {}, &|f| {
        let b = std::fs::read(f).unwrap();
        std::fs::write(f, &b[..b.len() / 3]).unwrap();
    }];
    for damage in damaged {
        damage(&file);
        with_clean_context(|ctx| {
            let maps = EnvironmentMaps::load(ctx, spiaggia(), &options).unwrap();
            assert!(
                matches!(maps.stats().cache, CacheStatus::Rejected(_)),
                "{:?}",
                maps.stats().cache
            );
            assert!(maps.stats().compute_dispatches > 0);
            assert!(texels(ctx, &maps) == first);
        });
    }
    with_clean_context(|ctx| {
        let maps = EnvironmentMaps::load(ctx, spiaggia(), &options).unwrap();
        assert_eq!(
            maps.stats().cache,
            CacheStatus::Hit,
            "the file was rewritten"
        );
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn timing_of_environment_prefiltering_at_test_sizes() {
    with_clean_context(|ctx| {
        let source = EquirectImage::load(spiaggia()).unwrap();
        for params in [
            EnvironmentParams::small(),
            EnvironmentParams {
                cube_size: 256,
                irradiance_size: 32,
                prefiltered_size: 128,
                prefiltered_levels: 6,
                ..EnvironmentParams::small()
            },
        ] {
            let maps = EnvironmentMaps::from_equirect(ctx, &source, &uncached(params)).unwrap();
            println!(
                "prefiltering {params:?}: {} dispatches, {:.1} ms",
                maps.stats().compute_dispatches,
                maps.stats().gpu_time.as_secs_f64() * 1e3
            );
        }
    });
}
