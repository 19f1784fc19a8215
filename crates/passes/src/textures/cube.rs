//! The cube-map face convention (docs/textures.md §6; Vulkan's): layers +X, −X, +Y, −Y, +Z, −Z;
//! the face is the direction's largest-magnitude component (ties: z beats y beats x), and
//! `s = (sc/|ma| + 1)/2`, `t = (tc/|ma| + 1)/2` with
//!
//! | face (layer) | +X (0) | −X (1) | +Y (2) | −Y (3) | +Z (4) | −Z (5) |
//! |---|---|---|---|---|---|---|
//! | sc | −z | +z | +x | +x | +x | −x |
//! | tc | −y | −y | +z | −z | −y | −y |
//!
//! Texel `(x, y)` of a face `n` texels wide has its centre at `s = (x + ½)/n`,
//! `t = (y + ½)/n`, rows top first. The compute passes fill every texel from its centre's
//! direction with the same formulas (`shaders/lib/ibl_common.wgsl`).

use glam::{Vec2, Vec3};

/// The unit direction through the point `st` ∈ \[0, 1\]² of cube face `face` (0..6).
pub fn cube_direction(face: u32, st: Vec2) -> Vec3 {
    let sc = 2.0 * st.x - 1.0;
    let tc = 2.0 * st.y - 1.0;
    match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    }
    .normalize()
}

/// The direction through the centre of texel `(x, y)` of a face `size` texels wide.
pub fn cube_texel_direction(face: u32, x: u32, y: u32, size: u32) -> Vec3 {
    let n = size as f32;
    cube_direction(face, Vec2::new((x as f32 + 0.5) / n, (y as f32 + 0.5) / n))
}

/// The face and `(s, t)` a direction samples (Vulkan's face selection).
pub fn direction_to_cube(d: Vec3) -> (u32, Vec2) {
    let a = d.abs();
    let (face, sc, tc, ma) = if a.z >= a.y && a.z >= a.x {
        if d.z >= 0.0 {
            (4, d.x, -d.y, a.z)
        } else {
            (5, -d.x, -d.y, a.z)
        }
    } else if a.y >= a.x {
        if d.y >= 0.0 {
            (2, d.x, d.z, a.y)
        } else {
            (3, d.x, -d.z, a.y)
        }
    } else if d.x >= 0.0 {
        (0, -d.z, -d.y, a.x)
    } else {
        (1, d.z, -d.y, a.x)
    };
    (
        face,
        Vec2::new((sc / ma + 1.0) / 2.0, (tc / ma + 1.0) / 2.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spec_examples_pick_the_right_face_and_coordinates() {
        for (d, face, s, t) in [
            (Vec3::new(0.3, -0.5, 0.8), 4, 0.6875, 0.8125),
            (Vec3::new(-0.9, 0.2, 0.1), 1, 0.555556, 0.388889),
            (Vec3::new(0.1, 0.9, -0.3), 2, 0.555556, 0.333333),
        ] {
            let (f, st) = direction_to_cube(d);
            assert_eq!(f, face, "{d}");
            assert!(
                (st.x - s).abs() < 1e-5 && (st.y - t).abs() < 1e-5,
                "{d}: {st}"
            );
        }
    }

    #[test]
    fn direction_texel_direction_round_trips() {
        let mut state = 0x2545_f491_u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32 * 2.0 - 1.0
        };
        for _ in 0..10_000 {
            let d = Vec3::new(next(), next(), next());
            if d.length() < 1e-3 {
                continue;
            }
            let d = d.normalize();
            let (face, st) = direction_to_cube(d);
            let back = cube_direction(face, st);
            assert!((back - d).length() < 1e-6, "{d} -> {face} {st} -> {back}");
        }
    }
}
