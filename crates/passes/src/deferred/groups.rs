//! How deferred shading's passes find each shading group's pixels: the depth code and
//! stencil value the classification writes per pixel (deferred.wgsl `fs_classify`), the
//! tests each group's passes make against them, and how many passes a group takes. Kept in
//! one place with the tests that prove a group's passes reach exactly its pixels.

use crate::scene::SceneLayout;
use crate::screen::{screen_rect, NdcBounds};
use ash::vk;

/// The depth code of shading group `g` (`group_depth` in deferred.wgsl: exact in f32).
/// The classification writes each pixel's lowest group's code.
pub(super) fn group_depth(g: u32) -> f32 {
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
pub(super) enum GroupStencil {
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
    pub(super) fn of(scene: &SceneLayout) -> Self {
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
pub(crate) fn frame_surface_passes(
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
pub(super) fn surface_tests(k: u32, g: u32, stencil: GroupStencil) -> (vk::CompareOp, u32, u32) {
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

/// The texture samples per fragment of the opaque draws' materials, averaged over their
/// triangles.
pub(super) fn mean_texture_samples(scene: &SceneLayout) -> f32 {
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
pub(super) fn opaque_draws_by_group(scene: &SceneLayout) -> Vec<(u32, Vec<usize>)> {
    let mut groups: std::collections::BTreeMap<u32, Vec<usize>> = Default::default();
    for (i, d) in scene.draws.iter().enumerate().filter(|(_, d)| !d.blended) {
        groups.entry(d.group).or_default().push(i);
    }
    groups.into_iter().collect()
}

/// Whether the frame has blended draws, composed through the overlay.
pub(super) fn has_overlay(scene: &SceneLayout) -> bool {
    scene.draws.iter().any(|d| d.blended)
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
