//! ashlight's one clip-space convention, written down once (docs/equations.md §S1.6).
//!
//! - Vulkan clip volume: `−w ≤ x, y ≤ w`, **`0 ≤ z ≤ w`** — NDC depth 0 (near) to 1 (far).
//! - Framebuffer row 0 is the **top** of the image; NDC `y = −1` maps to row 0 with the
//!   positive-height viewport `(0, 0, W, H)` that ashlight always uses.
//! - So every projection is `P_vk = F · Dz · P_gl`: depth remapped to 0..1 and clip-space y
//!   negated by [`Y_FLIP`] (`F`). Shaders write `P_vk · V · M · p` unchanged; the naga
//!   SPIR-V writer's `ADJUST_COORDINATE_SPACE` is off (see [`crate::compiler`]).
//! - Front faces are counter-clockwise (`VK_FRONT_FACE_COUNTER_CLOCKWISE`), as in glTF;
//!   with `F` applied the winding seen by the viewer is preserved.

use glam::camera::rh::proj::directx;
use glam::{Mat4, Vec4};

/// `F`: negates clip-space y, so world +y (with an upright camera) lands in the top rows.
pub const Y_FLIP: Mat4 = Mat4::from_cols(
    Vec4::new(1.0, 0.0, 0.0, 0.0),
    Vec4::new(0.0, -1.0, 0.0, 0.0),
    Vec4::new(0.0, 0.0, 1.0, 0.0),
    Vec4::new(0.0, 0.0, 0.0, 1.0),
);

/// The course's LookAt view matrix (right-handed: the camera looks down its −z axis).
pub fn look_at(eye: glam::Vec3, target: glam::Vec3, up: glam::Vec3) -> Mat4 {
    glam::camera::rh::view::look_at_mat4(eye, target, up)
}

/// `Perspective_vk(θ, aspect, n, f)`: vertical field of view `fov_y` in radians.
pub fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    // `directx::perspective` is Dz·P_gl: right-handed, depth 0..1, y up.
    Y_FLIP * directx::perspective(fov_y, aspect, near, far)
}

/// `Ortho_vk(ℓ, r, b, t, n, f)`, correct for off-centre boxes.
pub fn orthographic(left: f32, right: f32, bottom: f32, top: f32, near: f32, far: f32) -> Mat4 {
    Y_FLIP * directx::orthographic(left, right, bottom, top, near, far)
}

/// The view-projection of each face of a point light's cube shadow map at `position`, in
/// Vulkan's cube layer order (+X, −X, +Y, −Y, +Z, −Z). Per docs/equations.md S2.2 these use
/// `perspective_rh(90°, 1, n, f)` **without** [`Y_FLIP`] and the table's up vectors, so the
/// texel a face writes for a direction is the texel cube sampling reads for it. (Without the
/// flip the winding seen on screen is reversed: shadow passes draw without culling.)
pub fn cube_face_views(position: glam::Vec3, near: f32, far: f32) -> [Mat4; 6] {
    use glam::Vec3;
    let faces = [
        (Vec3::X, Vec3::NEG_Y),
        (Vec3::NEG_X, Vec3::NEG_Y),
        (Vec3::Y, Vec3::Z),
        (Vec3::NEG_Y, Vec3::NEG_Z),
        (Vec3::Z, Vec3::NEG_Y),
        (Vec3::NEG_Z, Vec3::NEG_Y),
    ];
    let projection = directx::perspective(std::f32::consts::FRAC_PI_2, 1.0, near, far);
    faces.map(|(dir, up)| projection * glam::camera::rh::view::look_to_mat4(position, dir, up))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn ndc(m: Mat4, p: Vec3) -> Vec3 {
        let c = m * p.extend(1.0);
        c.truncate() / c.w
    }

    fn close(a: Vec3, b: Vec3) {
        assert!((a - b).abs().max_element() < 1e-5, "{a} vs {b}");
    }

    #[test]
    fn perspective_matches_the_spec_worked_example() {
        // docs/equations.md S1.6, worked example: Perspective_vk(90°, 1, 1, 10).
        let p = perspective(90f32.to_radians(), 1.0, 1.0, 10.0);
        let rows = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0, 0.0],
            [0.0, 0.0, -1.111111, -1.111111],
            [0.0, 0.0, -1.0, 0.0],
        ];
        for (r, row) in rows.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                assert!(
                    (p.row(r)[c] - v).abs() < 1e-5,
                    "P[{r}][{c}] = {}",
                    p.row(r)[c]
                );
            }
        }
        close(ndc(p, Vec3::new(0.0, 0.0, -1.0)), Vec3::new(0.0, 0.0, 0.0));
        close(ndc(p, Vec3::new(0.0, 0.0, -10.0)), Vec3::new(0.0, 0.0, 1.0));
        assert!((ndc(p, Vec3::new(0.0, 0.0, -5.5)).z - 0.909091).abs() < 1e-5);
        // Up and to the right of the axis lands in the upper-right quadrant (NDC y < 0).
        close(
            ndc(p, Vec3::new(1.0, 1.0, -2.0)),
            Vec3::new(0.5, -0.5, 0.555556),
        );
    }

    #[test]
    fn orthographic_matches_the_spec_worked_examples_including_off_centre() {
        let o = orthographic(-2.0, 2.0, -1.0, 1.0, 1.0, 11.0);
        close(
            ndc(o, Vec3::new(-2.0, -1.0, -1.0)),
            Vec3::new(-1.0, 1.0, 0.0),
        );
        close(
            ndc(o, Vec3::new(2.0, 1.0, -11.0)),
            Vec3::new(1.0, -1.0, 1.0),
        );
        // X-VK2: the off-centre box that older glam releases got wrong.
        let o = orthographic(0.0, 4.0, 0.0, 2.0, 1.0, 11.0);
        close(ndc(o, Vec3::new(0.0, 0.0, -1.0)), Vec3::new(-1.0, 1.0, 0.0));
        close(
            ndc(o, Vec3::new(4.0, 2.0, -11.0)),
            Vec3::new(1.0, -1.0, 1.0),
        );
    }

    #[test]
    fn cube_faces_match_the_spec_worked_example() {
        // S2.2, worked example: light at the origin, n = 0.1, f = 10, p = (2, 0.5, −0.3) on face +X.
        let faces = cube_face_views(Vec3::ZERO, 0.1, 10.0);
        close(
            ndc(faces[0], Vec3::new(2.0, 0.5, -0.3)),
            Vec3::new(0.15, -0.25, 0.959596),
        );
    }

    #[test]
    fn agrees_with_glams_own_vulkan_constructors() {
        use glam::camera::rh::proj::vulkan;
        let a = perspective(1.0, 16.0 / 9.0, 0.1, 100.0);
        assert!(a.abs_diff_eq(vulkan::perspective(1.0, 16.0 / 9.0, 0.1, 100.0), 1e-6));
        let b = orthographic(0.0, 4.0, 0.0, 2.0, 1.0, 11.0);
        assert!(b.abs_diff_eq(vulkan::orthographic(0.0, 4.0, 0.0, 2.0, 1.0, 11.0), 1e-6));
    }
}
