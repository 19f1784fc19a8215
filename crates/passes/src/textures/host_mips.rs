//! Mip chains made on the host, for CPU devices such as lavapipe: there the compute
//! generator (`mipmap.wgsl`) runs on the same cores as everything else, several times slower
//! than this native loop (FlightHelmet's fifteen 512² textures: about 100 ms of CPU time by
//! compute against about 10 ms here). The filter is the compute shader's (docs/textures.md §3):
//! each texel is the mean of its footprint in the level above — the 2×2 block for even sizes,
//! up to 3×3 for odd ones — in linear light for the colour channels of sRGB textures.

use ashlight_scene::srgb::{linear_to_srgb, srgb_to_linear};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

/// Cells of the coarse index into the sRGB encoding thresholds.
const COARSE: usize = 4096;

/// The sRGB transfer function in lookup tables: decoding every 8-bit value, and encoding a
/// linear value to the 8-bit value nearest its sRGB encoding.
struct SrgbTables {
    /// `decode[v]`: the linear value of the 8-bit sRGB value `v`.
    decode: [f32; 256],
    /// `thresholds[k]` (k ≥ 1): the least linear value that encodes to `k` or more.
    thresholds: [f32; 256],
    /// `coarse[i]`: the encoding of `i / COARSE`, a lower bound for its cell.
    coarse: Vec<u8>,
}

/// The 8-bit sRGB value of linear `x` (color.wgsl's `linear_to_srgb`, then stored as
/// UNORM8).
fn encode_exact(x: f32) -> u8 {
    to_unorm8(linear_to_srgb(x))
}

impl SrgbTables {
    fn get() -> &'static SrgbTables {
        static TABLES: OnceLock<SrgbTables> = OnceLock::new();
        TABLES.get_or_init(|| {
            let decode = std::array::from_fn(|v| srgb_to_linear(v as f32 / 255.0));
            let mut thresholds = [0.0f32; 256];
            for (k, t) in thresholds.iter_mut().enumerate().skip(1) {
                // Bisection for the least x with encode_exact(x) ≥ k (it is monotonic).
                let (mut lo, mut hi) = (0.0f32, 1.0f32);
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    if encode_exact(mid) as usize >= k {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                *t = hi;
            }
            let coarse = (0..=COARSE)
                .map(|i| encode_exact(i as f32 / COARSE as f32))
                .collect();
            SrgbTables {
                decode,
                thresholds,
                coarse,
            }
        })
    }

    /// [`encode_exact`] by table: the coarse cell's value, stepped up past the thresholds
    /// at or below `x` (at most a couple of steps).
    fn encode(&self, x: f32) -> u8 {
        let x = x.clamp(0.0, 1.0);
        let mut v = self.coarse[(x * COARSE as f32) as usize];
        while v < 255 && x >= self.thresholds[v as usize + 1] {
            v += 1;
        }
        v
    }
}

/// An UNORM8 value as a shader reads it.
fn unorm8(v: u8) -> f32 {
    v as f32 * (1.0 / 255.0)
}

/// The UNORM8 value a shader stores for `x`: scaled, rounded to nearest, ties to even (as
/// the GPU's conversion does, so that host and compute chains agree). Adding and taking
/// away 1.5 · 2^23 rounds a float below 2^22 that way in one step.
fn to_unorm8(x: f32) -> u8 {
    const ROUND: f32 = 12_582_912.0;
    ((x.clamp(0.0, 1.0) * 255.0 + ROUND) - ROUND) as u8
}

/// Per channel, the value a shader reads for each 8-bit value: decoded from sRGB for the
/// colour channels of sRGB textures, UNORM otherwise.
fn read_tables(srgb: bool) -> &'static [[f32; 256]; 4] {
    static TABLES: OnceLock<[[[f32; 256]; 4]; 2]> = OnceLock::new();
    let tables = TABLES.get_or_init(|| {
        let unorm: [f32; 256] = std::array::from_fn(|v| unorm8(v as u8));
        let decode = SrgbTables::get().decode;
        [[unorm; 4], [decode, decode, decode, unorm]]
    });
    &tables[usize::from(srgb)]
}

/// Per texel of a level `size` wide (along one axis), the first and last texel of the level
/// above (`above` wide) that its footprint covers (mipmap.wgsl's `first` and `last`).
fn footprints(above: u32, size: u32) -> Vec<(usize, usize)> {
    (0..size)
        .map(|i| {
            let first = i * above / size;
            let last = ((i + 1) * above).div_ceil(size).min(above) - 1;
            (first as usize, last as usize)
        })
        .collect()
}

/// One level of an RGBA8 image from the level above it (`w × h`, tightly packed). The sums
/// run in the compute shader's order (rows, then texels of a row), so the floats agree.
fn next_level(above: &[u8], w: u32, h: u32, srgb: bool) -> Vec<u8> {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let read = read_tables(srgb);
    let encoding = SrgbTables::get();
    let store = |c: usize, mean: f32| {
        if srgb && c < 3 {
            encoding.encode(mean)
        } else {
            to_unorm8(mean)
        }
    };
    let row = w as usize * 4;
    let mut out = Vec::with_capacity(nw as usize * nh as usize * 4);
    if w.is_multiple_of(2) && h.is_multiple_of(2) {
        // Every footprint is a 2×2 block.
        for pair in above.chunks_exact(2 * row) {
            let (upper, lower) = pair.split_at(row);
            for (a, b) in upper.chunks_exact(8).zip(lower.chunks_exact(8)) {
                for c in 0..4 {
                    let t = &read[c];
                    let sum = t[a[c] as usize]
                        + t[a[4 + c] as usize]
                        + t[b[c] as usize]
                        + t[b[4 + c] as usize];
                    out.push(store(c, sum / 4.0));
                }
            }
        }
        return out;
    }
    let (xs, ys) = (footprints(w, nw), footprints(h, nh));
    for &(y0, y1) in &ys {
        for &(x0, x1) in &xs {
            let mut sums = [0.0f32; 4];
            for y in y0..=y1 {
                for texel in above[y * row + x0 * 4..y * row + (x1 + 1) * 4].chunks_exact(4) {
                    for (c, sum) in sums.iter_mut().enumerate() {
                        *sum += read[c][texel[c] as usize];
                    }
                }
            }
            let count = ((x1 - x0 + 1) * (y1 - y0 + 1)) as f32;
            for (c, sum) in sums.into_iter().enumerate() {
                out.push(store(c, sum / count));
            }
        }
    }
    out
}

/// Levels 1 to `levels − 1` of an RGBA8 image of `width × height` whose level 0 is
/// `level0`, tightly packed one after the other (the order `staging::regions` copies).
pub(crate) fn mip_chain(
    width: u32,
    height: u32,
    levels: u32,
    level0: &[u8],
    srgb: bool,
) -> Vec<u8> {
    let mut chain = Vec::new();
    let (mut w, mut h) = (width, height);
    let mut above_start = None;
    for _ in 1..levels {
        let above = match above_start {
            None => level0,
            Some(start) => &chain[start..],
        };
        let next = next_level(above, w, h, srgb);
        above_start = Some(chain.len());
        chain.extend_from_slice(&next);
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
    chain
}

/// [`mip_chain`] of each job (width, height, levels, level 0, sRGB), on up to as many threads
/// as the machine has cores; results in the jobs' order.
pub(crate) fn mip_chains(jobs: &[(u32, u32, u32, &[u8], bool)]) -> Vec<Vec<u8>> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(jobs.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let mut results: Vec<Vec<u8>> = vec![Vec::new(); jobs.len()];
    let done: Vec<Vec<(usize, Vec<u8>)>> = std::thread::scope(|scope| {
        let work = || {
            let mut mine = Vec::new();
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(w, h, levels, level0, srgb)) = jobs.get(i) else {
                    return mine;
                };
                mine.push((i, mip_chain(w, h, levels, level0, srgb)));
            }
        };
        let helpers: Vec<_> = (1..threads).map(|_| scope.spawn(work)).collect();
        let mut all = vec![work()];
        all.extend(helpers.into_iter().map(|h| h.join().unwrap_or_default()));
        all
    });
    for (i, chain) in done.into_iter().flatten() {
        results[i] = chain;
    }
    results
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_encoding_is_the_exact_one() {
        let tables = SrgbTables::get();
        for i in 0..=200_000 {
            let x = i as f32 / 200_000.0;
            assert_eq!(tables.encode(x), encode_exact(x), "x = {x}");
        }
        for k in 1..256 {
            let t = tables.thresholds[k];
            assert_eq!(tables.encode(t) as usize, k);
            assert_eq!(
                tables.encode(f32::from_bits(t.to_bits() - 1)) as usize,
                k - 1
            );
        }
        // Every 8-bit value survives a decode and an encode.
        for v in 0..=255u8 {
            assert_eq!(tables.encode(tables.decode[v as usize]), v);
        }
    }

    #[test]
    fn a_checker_averages_in_linear_light_for_srgb_only() {
        let checker: Vec<u8> = [0u8, 255, 255, 0]
            .iter()
            .flat_map(|&v| [v, v, v, v])
            .collect();
        // Linear 0.5 is sRGB 188; alpha (and linear data) average to 128.
        assert_eq!(mip_chain(2, 2, 2, &checker, true), [188, 188, 188, 128]);
        assert_eq!(mip_chain(2, 2, 2, &checker, false), [128, 128, 128, 128]);
    }

    #[test]
    fn odd_sizes_average_their_footprints_down_to_one_texel() {
        // 3×1 → 1×1: the footprint is all three texels.
        let row = [30u8, 0, 0, 255, 60, 0, 0, 255, 90, 0, 0, 0];
        assert_eq!(mip_chain(3, 1, 2, &row, false), [60, 0, 0, 170]);
        // 5×3 → 2×1 → 1×1 of a constant stays that constant.
        let constant = [90u8, 160, 30, 255].repeat(15);
        let chain = mip_chain(5, 3, 3, &constant, true);
        assert_eq!(chain, [90, 160, 30, 255].repeat(3));
        assert_eq!(footprints(5, 2), [(0, 2), (2, 4)]);
        assert_eq!(footprints(3, 1), [(0, 2)]);
    }

    #[test]
    fn chains_made_on_several_threads_come_back_in_order() {
        let images: Vec<Vec<u8>> = (0..7u8).map(|i| [i * 30, 0, 0, 255].repeat(16)).collect();
        let jobs: Vec<_> = images
            .iter()
            .map(|p| (4, 4, 3, p.as_slice(), false))
            .collect();
        let chains = mip_chains(&jobs);
        for (i, chain) in chains.iter().enumerate() {
            assert_eq!(chain.len(), (4 + 1) * 4);
            assert_eq!(chain[0], i as u8 * 30);
        }
    }
}
