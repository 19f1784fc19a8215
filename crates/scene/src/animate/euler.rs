//! Yaw, pitch and roll (chapter XIII §3.2): the course's axes are z forward, x left, y up —
//! a glTF asset's own (+Z forward, +Y up). Positive pitch dips the nose, positive yaw turns
//! left, positive roll dips the right wing. Rotating about the moving axes in the order
//! yaw, pitch, roll equals `R = R_y(θy) R_x(θp) R_z(θr)` about the fixed ones
//! (docs/animation.md §4). Use them for cameras; interpolate quaternions.

use super::quaternion::Quaternion;
use glam::{DMat3, DVec3};

/// An orientation as yaw, pitch and roll, in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YawPitchRoll {
    /// About y (up); positive turns left.
    pub yaw: f64,
    /// About x (left); positive dips the nose.
    pub pitch: f64,
    /// About z (forward); positive dips the right wing.
    pub roll: f64,
}

impl YawPitchRoll {
    /// From angles in degrees.
    pub fn from_degrees(yaw: f64, pitch: f64, roll: f64) -> Self {
        Self {
            yaw: yaw.to_radians(),
            pitch: pitch.to_radians(),
            roll: roll.to_radians(),
        }
    }

    /// `R_y(θy) R_x(θp) R_z(θr)`.
    pub fn to_matrix(self) -> DMat3 {
        DMat3::from_rotation_y(self.yaw)
            * DMat3::from_rotation_x(self.pitch)
            * DMat3::from_rotation_z(self.roll)
    }

    /// `q_y(θy) q_x(θp) q_z(θr)`.
    pub fn to_quaternion(self) -> Quaternion {
        Quaternion::from_axis_angle(DVec3::Y, self.yaw)
            * Quaternion::from_axis_angle(DVec3::X, self.pitch)
            * Quaternion::from_axis_angle(DVec3::Z, self.roll)
    }
}

/// The angle `to` re-expressed within half a turn of `from`, so that interpolating from
/// `from` goes the short way round (170° → −170° becomes 170° → 190°). Radians.
pub fn unwrap_angle(from: f64, to: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    from + (to - from + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows_close(m: DMat3, rows: [[f64; 3]; 3], eps: f64) -> bool {
        (0..3).all(|r| (m.row(r) - DVec3::from(rows[r])).abs().max_element() < eps)
    }

    #[test]
    fn thirty_forty_five_sixty_gives_the_courses_matrix_and_quaternion() {
        let o = YawPitchRoll::from_degrees(30.0, 45.0, 60.0);
        let rows = [
            [0.739199, -0.573223, 0.353553],
            [0.612372, 0.353553, -std::f64::consts::FRAC_1_SQRT_2],
            [0.280330, 0.739199, 0.612372],
        ];
        assert!(rows_close(o.to_matrix(), rows, 1e-6));
        let q = o.to_quaternion().to_array();
        let want = [0.822363, 0.439680, 0.022260, 0.360423];
        assert!(
            q.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6),
            "{q:?}"
        );
        assert!(rows_close(o.to_quaternion().to_matrix(), rows, 1e-6));
    }

    #[test]
    fn the_same_orientation_has_two_names() {
        let a = YawPitchRoll::from_degrees(30.0, 45.0, 60.0).to_matrix();
        let b = YawPitchRoll::from_degrees(30.0 + 180.0, 180.0 - 45.0, 60.0 - 180.0).to_matrix();
        assert!((a - b).to_cols_array().iter().all(|v| v.abs() < 1e-12));
    }

    #[test]
    fn at_pitch_ninety_only_yaw_minus_roll_matters() {
        let m = |y, r| YawPitchRoll::from_degrees(y, 90.0, r).to_matrix();
        let a = m(10.0, 0.0);
        for b in [m(0.0, -10.0), m(30.0, 20.0)] {
            assert!((a - b).to_cols_array().iter().all(|v| v.abs() < 1e-12));
        }
    }

    #[test]
    fn omega_two_sends_the_nose_up_and_the_belly_forward() {
        let m = YawPitchRoll::from_degrees(90.0, -90.0, -90.0).to_matrix();
        assert!((m * DVec3::Z - DVec3::Y).abs().max_element() < 1e-12);
        assert!((m * DVec3::NEG_Y - DVec3::Z).abs().max_element() < 1e-12);
    }

    #[test]
    fn angles_unwrap_the_short_way_round() {
        let (from, to) = (170f64.to_radians(), (-170f64).to_radians());
        assert!((unwrap_angle(from, to).to_degrees() - 190.0).abs() < 1e-9);
        assert!((unwrap_angle(0.0, 0.5) - 0.5).abs() < 1e-12);
    }
}
