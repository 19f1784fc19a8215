//! Keyframe playback (glTF 2.0 §3.11 and Appendix C; docs/animation.md §6): a sampler's
//! value at a time, clamped to its first and last keys, by STEP, LINEAR (slerp on the short
//! path for rotations) or CUBICSPLINE (a Hermite segment, rotations normalised).

use super::quaternion::{slerp_weights, NEAR_PARALLEL_F32};
use crate::model::{AnimationSampler, Interpolation};

/// Where a time falls among a sampler's keys.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Segment {
    /// At (or clamped to) key `k`.
    Key(usize),
    /// Between keys `k` and `k + 1`, a fraction `t` of the way, the keys `td` seconds apart.
    Between { k: usize, t: f32, td: f32 },
}

/// Finds `time` among increasing `times` (binary search).
fn segment(times: &[f32], time: f32) -> Segment {
    let last = times.len().saturating_sub(1);
    if times.is_empty() || time.is_nan() || time <= times[0] {
        return Segment::Key(0);
    }
    if time >= times[last] {
        return Segment::Key(last);
    }
    // The first key after `time`; keys are strictly increasing, so 1 ≤ next ≤ last.
    let next = times.partition_point(|&t| t <= time);
    let k = next - 1;
    if times[k] == time {
        return Segment::Key(k);
    }
    let td = times[next] - times[k];
    Segment::Between {
        k,
        t: (time - times[k]) / td,
        td,
    }
}

impl AnimationSampler {
    /// The number of keyframes.
    pub fn key_count(&self) -> usize {
        self.times.len()
    }

    /// The value of key `k` (for cubic splines the value between its tangents).
    fn key_value(&self, k: usize) -> &[f32] {
        let n = self.components;
        let start = match self.interpolation {
            Interpolation::CubicSpline => (3 * k + 1) * n,
            _ => k * n,
        };
        &self.values[start..start + n]
    }

    /// For cubic splines, key `k`'s in-tangent (`which = 0`) or out-tangent (`which = 2`).
    fn tangent(&self, k: usize, which: usize) -> &[f32] {
        let n = self.components;
        &self.values[(3 * k + which) * n..(3 * k + which + 1) * n]
    }

    /// The sampled value at `time` seconds, `components` floats; `rotation` says the values
    /// are unit quaternions `xyzw` (slerped, and normalised after a cubic spline). An empty
    /// sampler gives zeros.
    pub fn sample(&self, time: f32, rotation: bool) -> Vec<f32> {
        if self.times.is_empty() {
            return vec![0.0; self.components];
        }
        let (k, t, td) = match segment(&self.times, time) {
            Segment::Key(k) => return self.key_value(k).to_vec(),
            Segment::Between { k, t, td } => (k, t, td),
        };
        match self.interpolation {
            Interpolation::Step => self.key_value(k).to_vec(),
            Interpolation::Linear if rotation => {
                slerp_xyzw(self.key_value(k), self.key_value(k + 1), t)
            }
            Interpolation::Linear => {
                let (a, b) = (self.key_value(k), self.key_value(k + 1));
                a.iter()
                    .zip(b)
                    .map(|(a, b)| (1.0 - t) * a + t * b)
                    .collect()
            }
            Interpolation::CubicSpline => {
                let v = self.hermite(k, t, td);
                if rotation {
                    normalized(v)
                } else {
                    v
                }
            }
        }
    }

    /// The cubic Hermite segment from key `k` to `k + 1`:
    /// `(2t³−3t²+1)v_k + t_d(t³−2t²+t) b_k + (−2t³+3t²) v_{k+1} + t_d(t³−t²) a_{k+1}`.
    fn hermite(&self, k: usize, t: f32, td: f32) -> Vec<f32> {
        let (t2, t3) = (t * t, t * t * t);
        let h = [
            2.0 * t3 - 3.0 * t2 + 1.0,
            td * (t3 - 2.0 * t2 + t),
            -2.0 * t3 + 3.0 * t2,
            td * (t3 - t2),
        ];
        let (vk, bk) = (self.key_value(k), self.tangent(k, 2));
        let (vn, an) = (self.key_value(k + 1), self.tangent(k + 1, 0));
        (0..self.components)
            .map(|i| h[0] * vk[i] + h[1] * bk[i] + h[2] * vn[i] + h[3] * an[i])
            .collect()
    }
}

/// Slerp of two unit quaternions stored `xyzw`, on the short path, computed in f64.
fn slerp_xyzw(a: &[f32], b: &[f32], t: f32) -> Vec<f32> {
    let x: [f64; 4] = std::array::from_fn(|i| f64::from(a[i]));
    let mut y: [f64; 4] = std::array::from_fn(|i| f64::from(b[i]));
    if x.iter().zip(&y).map(|(p, q)| p * q).sum::<f64>() < 0.0 {
        y = y.map(|v| -v);
    }
    slerp_weights(x, y, f64::from(t), NEAR_PARALLEL_F32)
        .iter()
        .map(|&v| v as f32)
        .collect()
}

/// `v / |v|` (unchanged when zero).
fn normalized(v: Vec<f32>) -> Vec<f32> {
    let n = v.iter().map(|x| x * x).sum::<f32>().sqrt();
    if n > 0.0 {
        v.into_iter().map(|x| x / n).collect()
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampler(
        interpolation: Interpolation,
        times: &[f32],
        values: &[f32],
        components: usize,
    ) -> AnimationSampler {
        AnimationSampler {
            interpolation,
            times: times.to_vec(),
            values: values.to_vec(),
            components,
        }
    }

    fn translation(interpolation: Interpolation) -> AnimationSampler {
        let values = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.0];
        sampler(interpolation, &[0.0, 1.0, 3.0], &values, 3)
    }

    #[test]
    fn linear_and_step_translations_follow_the_worked_examples() {
        let s = translation(Interpolation::Linear);
        assert_eq!(s.sample(2.0, false), vec![1.0, 1.0, 0.0]);
        assert_eq!(s.sample(0.5, false), vec![0.5, 0.0, 0.0]);
        assert_eq!(s.sample(-1.0, false), vec![0.0, 0.0, 0.0]);
        assert_eq!(s.sample(5.0, false), vec![1.0, 2.0, 0.0]);
        assert_eq!(s.sample(1.0, false), vec![1.0, 0.0, 0.0]);
        let s = translation(Interpolation::Step);
        assert_eq!(s.sample(2.9, false), vec![1.0, 0.0, 0.0]);
        assert_eq!(s.sample(3.0, false), vec![1.0, 2.0, 0.0]);
    }

    #[test]
    fn a_cubic_spline_is_the_hermite_segment_of_the_worked_example() {
        // Keys t = 0, 2: v1 = 0, b1 = 1, a2 = −1, v2 = 2 (a1 and b2 unused).
        let s = sampler(
            Interpolation::CubicSpline,
            &[0.0, 2.0],
            &[9.0, 0.0, 1.0, -1.0, 2.0, 9.0],
            1,
        );
        assert!((s.sample(1.0, false)[0] - 1.5).abs() < 1e-6);
        assert!((s.sample(0.5, false)[0] - 0.6875).abs() < 1e-6);
        assert_eq!(s.sample(2.0, false), vec![2.0]);
        assert_eq!(s.sample(-3.0, false), vec![0.0]);
    }

    #[test]
    fn rotations_slerp_on_the_short_path() {
        let h = std::f32::consts::FRAC_1_SQRT_2;
        // Identity to 90° about x, stored with a negative w (the long way if not flipped).
        let s = sampler(
            Interpolation::Linear,
            &[0.0, 1.0],
            &[0.0, 0.0, 0.0, 1.0, -h, 0.0, 0.0, -h],
            4,
        );
        let v = s.sample(0.5, true);
        let want = [0.382683, 0.0, 0.0, 0.923880];
        assert!(
            v.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6),
            "{v:?}"
        );
    }

    #[test]
    fn one_key_is_a_constant() {
        let s = sampler(Interpolation::Linear, &[1.0], &[4.0, 5.0, 6.0], 3);
        for t in [-1.0, 1.0, 7.0] {
            assert_eq!(s.sample(t, false), vec![4.0, 5.0, 6.0]);
        }
    }
}
