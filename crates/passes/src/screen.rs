//! Where on screen draws can be: the projection of their bounding boxes.

use super::scene::DrawItem;
use ash::vk;
use glam::{Mat4, Vec2, Vec3};
use std::sync::Arc;

/// Where one draw's bounding box projects to: its corners' extent in normalized device
/// coordinates, or behind the eye (some corner at or behind the camera plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum NdcBounds {
    /// Every corner in front of the eye: the least and greatest NDC x and y.
    Within { lo: Vec2, hi: Vec2 },
    /// A corner at or behind the eye: the draw may cover the whole viewport.
    BehindEye,
}

/// Every draw's [`NdcBounds`] under `clip_from_world`: worked out once per frame, then
/// combined for each set of draws a pass needs (the tone map's drawn region, the deferred
/// classification's and each shading group's rectangle, the overlay's region).
pub(super) fn ndc_bounds(draws: &[DrawItem], clip_from_world: Mat4) -> Arc<[NdcBounds]> {
    draws
        .iter()
        .map(|draw| {
            let b = &draw.bounds;
            let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
            for k in 0..8 {
                let corner = Vec3::new(
                    if k & 1 == 0 { b.min.x } else { b.max.x },
                    if k & 2 == 0 { b.min.y } else { b.max.y },
                    if k & 4 == 0 { b.min.z } else { b.max.z },
                );
                let clip = clip_from_world * corner.extend(1.0);
                if clip.w <= 1e-6 {
                    return NdcBounds::BehindEye;
                }
                let ndc = clip.truncate().truncate() / clip.w;
                lo = lo.min(ndc);
                hi = hi.max(ndc);
            }
            NdcBounds::Within { lo, hi }
        })
        .collect()
}

/// The pixels of `viewport` that the draws `draws` can cover (their [`ndc_bounds`] in
/// `bounds`): the projection of their bounding boxes, one pixel wider on each side; all of
/// `viewport` when a box reaches behind the eye (or a draw has no bounds there).
pub(super) fn screen_rect(
    bounds: &[NdcBounds],
    draws: impl Iterator<Item = usize>,
    viewport: vk::Rect2D,
) -> vk::Rect2D {
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    for i in draws {
        match bounds.get(i) {
            Some(&NdcBounds::Within { lo: l, hi: h }) => {
                lo = lo.min(l);
                hi = hi.max(h);
            }
            _ => return viewport,
        }
    }
    if lo.x > hi.x {
        return vk::Rect2D::default();
    }
    let origin = Vec2::new(viewport.offset.x as f32, viewport.offset.y as f32);
    let size = Vec2::new(viewport.extent.width as f32, viewport.extent.height as f32);
    let to_pixels = |ndc: Vec2| origin + (ndc * 0.5 + Vec2::splat(0.5)) * size;
    let start = (to_pixels(lo) - Vec2::ONE).max(origin).floor();
    let end = (to_pixels(hi) + Vec2::ONE).min(origin + size).ceil();
    if end.x <= start.x || end.y <= start.y {
        return vk::Rect2D::default();
    }
    vk::Rect2D {
        offset: vk::Offset2D {
            x: start.x as i32,
            y: start.y as i32,
        },
        extent: vk::Extent2D {
            width: (end.x - start.x) as u32,
            height: (end.y - start.y) as u32,
        },
    }
}

/// The pixels in both `a` and `b` (empty: zero extent at `a`'s origin).
pub(super) fn intersection(a: vk::Rect2D, b: vk::Rect2D) -> vk::Rect2D {
    let (x0, y0) = (a.offset.x.max(b.offset.x), a.offset.y.max(b.offset.y));
    let x1 = right(a).min(right(b));
    let y1 = bottom(a).min(bottom(b));
    if x1 <= x0 || y1 <= y0 {
        return vk::Rect2D {
            offset: a.offset,
            extent: vk::Extent2D::default(),
        };
    }
    rect_between(x0, y0, x1, y1)
}

/// The pixels of `outer` outside `inner`, as at most four rectangles that do not overlap
/// (the bands above and below `inner`, then those left and right of it). Where they do not
/// meet, the cut is empty at `outer`'s origin, and the band below it is all of `outer`.
pub(super) fn difference(outer: vk::Rect2D, inner: vk::Rect2D) -> Vec<vk::Rect2D> {
    let cut = intersection(outer, inner);
    let (ox0, oy0, ox1, oy1) = (outer.offset.x, outer.offset.y, right(outer), bottom(outer));
    let (cx0, cy0, cx1, cy1) = (cut.offset.x, cut.offset.y, right(cut), bottom(cut));
    [
        (ox0, oy0, ox1, cy0),
        (ox0, cy1, ox1, oy1),
        (ox0, cy0, cx0, cy1),
        (cx1, cy0, ox1, cy1),
    ]
    .into_iter()
    .filter(|&(x0, y0, x1, y1)| x1 > x0 && y1 > y0)
    .map(|(x0, y0, x1, y1)| rect_between(x0, y0, x1, y1))
    .collect()
}

fn right(r: vk::Rect2D) -> i32 {
    r.offset.x + r.extent.width as i32
}

fn bottom(r: vk::Rect2D) -> i32 {
    r.offset.y + r.extent.height as i32
}

/// The rectangle from (x0, y0) up to (x1, y1), exclusive; x1 ≥ x0 and y1 ≥ y0.
fn rect_between(x0: i32, y0: i32, x1: i32, y1: i32) -> vk::Rect2D {
    vk::Rect2D {
        offset: vk::Offset2D { x: x0, y: y0 },
        extent: vk::Extent2D {
            width: (x1 - x0) as u32,
            height: (y1 - y0) as u32,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ashlight_scene::Aabb;
    use glam::Vec4;

    fn rect(x: i32, y: i32, width: u32, height: u32) -> vk::Rect2D {
        let offset = vk::Offset2D { x, y };
        vk::Rect2D {
            offset,
            extent: vk::Extent2D { width, height },
        }
    }

    fn draw(min: Vec3, max: Vec3) -> DrawItem {
        DrawItem {
            first_index: 0,
            index_count: 3,
            vertex_offset: 0,
            world: Mat4::IDENTITY,
            material: 0,
            double_sided: false,
            mirrored: false,
            casts_shadows: false,
            planar_receiver: None::<Vec4>,
            bounds: Aabb { min, max },
            blended: false,
            group: 0,
            topology: crate::scene::DrawTopology::Triangles,
        }
    }

    #[test]
    fn draws_project_to_their_pixels_one_wider_and_combine() {
        // With the identity as clip_from_world, NDC is the box's x and y.
        let draws = [
            draw(Vec3::new(-0.5, 0.0, 0.5), Vec3::new(0.5, 0.5, 0.6)),
            draw(Vec3::new(0.6, -0.2, 0.5), Vec3::new(0.8, 0.1, 0.6)),
        ];
        let bounds = ndc_bounds(&draws, Mat4::IDENTITY);
        let viewport = rect(0, 0, 100, 100);
        // x 25..75, y 50..75 in pixels, one wider on each side.
        assert_eq!(screen_rect(&bounds, 0..1, viewport), rect(24, 49, 52, 27));
        // Both: x 25..90, y 40..75.
        assert_eq!(screen_rect(&bounds, 0..2, viewport), rect(24, 39, 67, 37));
        // In a letterbox viewport the same NDC maps into it.
        assert_eq!(
            screen_rect(&bounds, 0..1, rect(10, 20, 50, 50)),
            rect(21, 44, 28, 15)
        );
        assert_eq!(screen_rect(&bounds, 0..0, viewport), vk::Rect2D::default());
    }

    /// Whether pixel (x, y) lies in `r`.
    fn contains(r: vk::Rect2D, x: i32, y: i32) -> bool {
        x >= r.offset.x && x < right(r) && y >= r.offset.y && y < bottom(r)
    }

    #[test]
    fn a_difference_covers_each_pixel_outside_the_cut_once() {
        let outer = rect(2, 3, 20, 10);
        let cases = [
            rect(5, 6, 4, 3),   // inside
            rect(0, 0, 8, 8),   // over a corner
            rect(-5, 5, 40, 2), // across
            rect(30, 30, 4, 4), // outside
            rect(2, 3, 20, 10), // all of it
            rect(6, 6, 0, 0),   // empty
        ];
        for inner in cases {
            let parts = difference(outer, inner);
            assert!(parts.len() <= 4, "{inner:?}");
            for y in -2..16 {
                for x in -2..26 {
                    let wanted = contains(outer, x, y) && !contains(inner, x, y);
                    let covered = parts.iter().filter(|&&p| contains(p, x, y)).count();
                    assert_eq!(covered, usize::from(wanted), "{inner:?} at {x}, {y}");
                }
            }
        }
        assert_eq!(intersection(outer, rect(30, 30, 4, 4)).extent.width, 0);
        assert_eq!(intersection(outer, rect(0, 0, 8, 8)), rect(2, 3, 6, 5));
    }

    #[test]
    fn a_box_behind_the_eye_or_unknown_covers_the_viewport() {
        // w = -z: a corner at z ≥ 0 is at or behind the eye.
        let mut clip = Mat4::IDENTITY;
        clip.w_axis = Vec4::ZERO;
        clip.z_axis = Vec4::new(0.0, 0.0, 0.0, -1.0);
        let draws = [
            draw(Vec3::new(-1.0, -1.0, -5.0), Vec3::new(1.0, 1.0, -4.0)),
            draw(Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.0, 1.0)),
        ];
        let bounds = ndc_bounds(&draws, clip);
        assert!(matches!(bounds[0], NdcBounds::Within { .. }));
        assert_eq!(bounds[1], NdcBounds::BehindEye);
        let viewport = rect(3, 4, 64, 32);
        assert_eq!(screen_rect(&bounds, [0, 1].into_iter(), viewport), viewport);
        // A draw the bounds do not know (another scene's frame) is not cut off.
        assert_eq!(screen_rect(&bounds, [0, 7].into_iter(), viewport), viewport);
        assert_ne!(screen_rect(&bounds, 0..1, viewport), viewport);
    }
}
