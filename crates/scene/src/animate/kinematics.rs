//! Kinematic chains with one-degree-of-freedom rotational joints and inverse kinematics
//! (chapter XIII §4; docs/animation.md §8): forward kinematics, the Jacobian of an end point,
//! and the course's pseudo-inverse step with its rest-pose term and joint weights — plus,
//! flagged as not from the course, the Jacobian transpose, damped least squares and cyclic
//! coordinate descent.

use super::dense::Matrix;
use glam::{DMat3, DVec3};

/// One link of a tree of links.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// The parent link (`None` for the root, which sits at the origin).
    pub parent: Option<usize>,
    /// `r_x`: where this link's joint sits relative to its parent's joint, at rest.
    pub offset: DVec3,
    /// `v_x`: the rest axis of this link's joint (unit).
    pub axis: DVec3,
}

/// A tree of links, parents before children.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The links.
    pub links: Vec<Link>,
}

/// Where each joint of a chain is, at some angles.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainPose {
    /// `s_x`: each joint's position.
    pub positions: Vec<DVec3>,
    /// `w_x`: each joint's current axis.
    pub axes: Vec<DVec3>,
}

/// How a step of inverse kinematics solves `Δs = J Δθ`.
#[derive(Clone, Debug, PartialEq)]
pub enum IkMethod {
    /// The course's method (§XIII.4.4): `Δθ = J† Δs`, least squares with minimum norm.
    PseudoInverse,
    /// Not in the course (Buss): `Δθ = β Jᵀ Δs` with `β = ⟨Δs, J Jᵀ Δs⟩ / |J Jᵀ Δs|²`.
    JacobianTranspose,
    /// Not in the course (Buss): `Δθ = Jᵀ(J Jᵀ + λ² I)⁻¹ Δs`, stable near singular poses.
    DampedLeastSquares {
        /// The damping `λ`.
        lambda: f64,
    },
}

impl Chain {
    /// Whether `x` is a proper descendant of `y`.
    pub fn descends_from(&self, mut x: usize, y: usize) -> bool {
        while let Some(p) = self.links[x].parent {
            if p == y {
                return true;
            }
            x = p;
        }
        false
    }

    /// Forward kinematics (§XIII.4.2) at `angles` (radians, one per link): each joint's
    /// position and axis, equal to the course's recursion
    /// `s_x^y = R_{θ_y, v_y}(r_w + s_x^w)`, `w_x^y = R_{θ_y, v_y} w_x^w`.
    pub fn forward(&self, angles: &[f64]) -> ChainPose {
        let n = self.links.len();
        let mut rotation = vec![DMat3::IDENTITY; n];
        let mut positions = vec![DVec3::ZERO; n];
        let mut axes = vec![DVec3::ZERO; n];
        for (i, link) in self.links.iter().enumerate() {
            let (parent_rotation, parent_position) = match link.parent {
                Some(p) => (rotation[p], positions[p]),
                None => (DMat3::IDENTITY, DVec3::ZERO),
            };
            positions[i] = parent_position + parent_rotation * link.offset;
            axes[i] = parent_rotation * link.axis;
            let angle = angles.get(i).copied().unwrap_or(0.0);
            rotation[i] = parent_rotation * DMat3::from_axis_angle(link.axis, angle);
        }
        ChainPose { positions, axes }
    }

    /// The Jacobian of the end points `ends` (three rows each) with respect to every joint
    /// angle (a column each, radians): `∂s_x/∂θ_y = w_y × (s_x − s_y)` where `x` descends
    /// from `y`, else 0 (§XIII.4.3).
    pub fn jacobian(&self, pose: &ChainPose, ends: &[usize]) -> Matrix {
        let mut j = Matrix::zeros(3 * ends.len(), self.links.len());
        for (e, &x) in ends.iter().enumerate() {
            for y in 0..self.links.len() {
                if self.descends_from(x, y) {
                    let d = pose.axes[y].cross(pose.positions[x] - pose.positions[y]);
                    for k in 0..3 {
                        j.set(3 * e + k, y, d[k]);
                    }
                }
            }
        }
        j
    }

    /// Moves the end points `ends` towards `targets` from `angles`: up to `iterations`
    /// steps of `θ += ε Δθ`, each turning no joint more than `max_step` radians, stopping when
    /// every end is within `tolerance`. Returns the angles.
    pub fn solve_ik(&self, angles: &[f64], goal: &IkGoal<'_>, method: &IkMethod) -> Vec<f64> {
        let mut theta = angles.to_vec();
        for _ in 0..goal.iterations {
            let pose = self.forward(&theta);
            let ds: Vec<f64> = goal
                .ends
                .iter()
                .zip(goal.targets)
                .flat_map(|(&x, t)| (*t - pose.positions[x]).to_array())
                .collect();
            if ds
                .chunks(3)
                .all(|d| DVec3::from_slice(d).length() <= goal.tolerance)
            {
                break;
            }
            let j = self.jacobian(&pose, goal.ends);
            let step = ik_step(&j, &ds, method);
            let largest = step
                .iter()
                .fold(0.0f64, |m, v| m.max((v * goal.epsilon).abs()));
            let limit = if largest > goal.max_step {
                goal.max_step / largest
            } else {
                1.0
            };
            theta
                .iter_mut()
                .zip(&step)
                .for_each(|(t, s)| *t += goal.epsilon * limit * s);
        }
        theta
    }
}

impl Chain {
    /// Cyclic coordinate descent (not in the course; the common alternative to the Jacobian
    /// methods): for each joint from the end point's parent up to the root, the turn about
    /// its current axis that brings the end point nearest `target`, repeated for up to
    /// `iterations` sweeps or until the end point is within `tolerance`. Returns the angles.
    pub fn solve_ccd(
        &self,
        angles: &[f64],
        (end, target): (usize, DVec3),
        tolerance: f64,
        iterations: usize,
    ) -> Vec<f64> {
        let mut theta = angles.to_vec();
        theta.resize(self.links.len(), 0.0);
        for _ in 0..iterations {
            if (self.forward(&theta).positions[end] - target).length() <= tolerance {
                break;
            }
            let mut joint = self.links[end].parent;
            while let Some(y) = joint {
                let pose = self.forward(&theta);
                let axis = pose.axes[y].normalize_or_zero();
                // Both directions in the plane perpendicular to the axis.
                let flat = |v: DVec3| v - axis * axis.dot(v);
                let (from, to) = (
                    flat(pose.positions[end] - pose.positions[y]),
                    flat(target - pose.positions[y]),
                );
                if from.length() > 1e-12 && to.length() > 1e-12 {
                    theta[y] += axis.dot(from.cross(to)).atan2(from.dot(to));
                }
                joint = self.links[y].parent;
            }
        }
        theta
    }
}

/// What [`Chain::solve_ik`] aims for.
#[derive(Clone, Copy, Debug)]
pub struct IkGoal<'a> {
    /// The links whose joints are end points.
    pub ends: &'a [usize],
    /// One target per end point.
    pub targets: &'a [DVec3],
    /// `ε`, the fraction of each solved step taken.
    pub epsilon: f64,
    /// The largest turn of any joint per step (radians; the course suggests 5–10°).
    pub max_step: f64,
    /// Distance at which an end counts as arrived.
    pub tolerance: f64,
    /// The most steps taken.
    pub iterations: usize,
}

/// One solve of `Δs = J Δθ` by `method`.
pub fn ik_step(j: &Matrix, ds: &[f64], method: &IkMethod) -> Vec<f64> {
    let ds_col = Matrix::column(ds);
    let jt = j.transpose();
    match method {
        IkMethod::PseudoInverse => j.pseudo_inverse().mul(&ds_col).data,
        IkMethod::JacobianTranspose => {
            let jjt_ds = j.mul(&jt).mul(&ds_col);
            let num: f64 = ds.iter().zip(&jjt_ds.data).map(|(a, b)| a * b).sum();
            let den: f64 = jjt_ds.data.iter().map(|v| v * v).sum();
            let beta = if den > 0.0 { num / den } else { 0.0 };
            jt.mul(&ds_col).data.iter().map(|v| beta * v).collect()
        }
        IkMethod::DampedLeastSquares { lambda } => {
            let damped = j
                .mul(&jt)
                .add_scaled(&Matrix::identity(j.rows), lambda * lambda);
            match damped.inverse() {
                Some(inv) => jt.mul(&inv).mul(&ds_col).data,
                None => vec![0.0; j.cols],
            }
        }
    }
}

/// The course's weighted pseudo-inverse step: joint `i` costs `weights[i]` to turn —
/// column `i` of `J` divided by it, solved, and `Δψ_i` divided by it again.
pub fn weighted_pseudo_inverse_step(j: &Matrix, ds: &[f64], weights: &[f64]) -> Vec<f64> {
    let mut scaled = j.clone();
    for r in 0..j.rows {
        for (c, w) in weights.iter().enumerate() {
            scaled.set(r, c, j.get(r, c) / w);
        }
    }
    let psi = scaled.pseudo_inverse().mul(&Matrix::column(ds)).data;
    psi.iter().zip(weights).map(|(p, w)| p / w).collect()
}

/// The rest-pose term of (XIII.17): `(I − J†J) ΔH`, which moves the joints towards
/// preferred angles without moving the end points (`J` times it is zero).
pub fn null_space_projection(j: &Matrix, dh: &[f64]) -> Vec<f64> {
    let projector = Matrix::identity(j.cols).add_scaled(&j.pseudo_inverse().mul(j), -1.0);
    projector.mul(&Matrix::column(dh)).data
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The course's planar arm: joints a (root) and b about z, end point f; `r_b = r_f = x`.
    fn arm() -> Chain {
        let link = |parent, offset| Link {
            parent,
            offset,
            axis: DVec3::Z,
        };
        Chain {
            links: vec![
                link(None, DVec3::ZERO),
                link(Some(0), DVec3::X),
                link(Some(1), DVec3::X),
            ],
        }
    }

    fn close(a: &[f64], b: &[f64], eps: f64) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < eps)
    }

    fn bent() -> Vec<f64> {
        vec![30f64.to_radians(), 45f64.to_radians(), 0.0]
    }

    #[test]
    fn forward_kinematics_places_the_arm_as_the_course_does() {
        let pose = arm().forward(&bent());
        assert!(close(
            &pose.positions[1].to_array(),
            &[0.866025, 0.5, 0.0],
            1e-6
        ));
        assert!(close(
            &pose.positions[2].to_array(),
            &[1.124844, 1.465926, 0.0],
            1e-6
        ));
    }

    /// The bent arm's Jacobian for end f, without f's own (zero) column.
    fn bent_jacobian() -> Matrix {
        let chain = arm();
        let j = chain.jacobian(&chain.forward(&bent()), &[2]);
        Matrix::from_rows(
            &(0..3)
                .map(|r| vec![j.get(r, 0), j.get(r, 1)])
                .collect::<Vec<_>>(),
        )
    }

    const TARGET_STEP: [f64; 3] = [-0.124844, 0.134074, 0.0];

    #[test]
    fn the_jacobian_and_pseudo_inverse_step_match_the_courses_numbers() {
        let j = bent_jacobian();
        let want = [-1.465926, -0.965926, 1.124844, 0.258819, 0.0, 0.0];
        assert!(close(&j.data, &want, 1e-6), "{:?}", j.data);
        let pose = arm().forward(&bent());
        let ds = (DVec3::new(1.0, 1.6, 0.0) - pose.positions[2]).to_array();
        assert!(close(&ds, &TARGET_STEP, 1e-6));
        let step = ik_step(&j, &ds, &IkMethod::PseudoInverse);
        assert!(close(&step, &[0.137452, -0.079355], 1e-6), "{step:?}");
    }

    #[test]
    fn the_methods_not_in_the_course_match_busss_numbers() {
        let j = bent_jacobian();
        let ds = TARGET_STEP;
        let t = ik_step(&j, &ds, &IkMethod::JacobianTranspose);
        assert!(close(&t, &[0.077807, 0.036195], 1e-6), "{t:?}");
        let d = ik_step(&j, &ds, &IkMethod::DampedLeastSquares { lambda: 0.1 });
        assert!(close(&d, &[0.132413, -0.070050], 1e-6), "{d:?}");
    }

    #[test]
    fn a_straight_arm_gets_the_minimum_norm_step_weights_and_rest_pose_term() {
        let chain = arm();
        let full = chain.jacobian(&chain.forward(&[0.0; 3]), &[2]);
        let j = Matrix::from_rows(
            &(0..3)
                .map(|r| vec![full.get(r, 0), full.get(r, 1)])
                .collect::<Vec<_>>(),
        );
        assert!(close(&j.data, &[0.0, 0.0, 2.0, 1.0, 0.0, 0.0], 1e-12));
        let ds = [-0.1, 0.1, 0.0];
        assert!(close(
            &ik_step(&j, &ds, &IkMethod::PseudoInverse),
            &[0.04, 0.02],
            1e-12
        ));
        let w = weighted_pseudo_inverse_step(&j, &ds, &[1.0, 2.0]);
        assert!(close(&w, &[0.047059, 0.005882], 1e-6), "{w:?}");
        let h = null_space_projection(&j, &[0.3, -0.2]);
        assert!(close(&h, &[0.14, -0.28], 1e-12), "{h:?}");
        assert!(close(&j.mul(&Matrix::column(&h)).data, &[0.0; 3], 1e-12));
    }

    #[test]
    fn cyclic_coordinate_descent_reaches_a_reachable_target_and_stretches_for_another() {
        let target = DVec3::new(1.0, 1.6, 0.0);
        let theta = arm().solve_ccd(&bent(), (2, target), 1e-10, 500);
        let end = arm().forward(&theta).positions[2];
        assert!((end - target).length() < 1e-9, "{end}");
        // Two unit links reach 1.6² + 1² away only with the elbow at ±38.739425°.
        assert!(
            (theta[1].cos() - 0.78).abs() < 1e-8,
            "{}",
            theta[1].to_degrees()
        );
        // Out of reach: the arm points straight at the target.
        let far = DVec3::new(3.0, 3.0, 0.0);
        let theta = arm().solve_ccd(&bent(), (2, far), 1e-10, 500);
        let end = arm().forward(&theta).positions[2];
        assert!(
            (end.length() - 2.0).abs() < 1e-6 && end.normalize().dot(far.normalize()) > 1.0 - 1e-9
        );
    }

    #[test]
    fn iterating_the_pseudo_inverse_reaches_the_law_of_cosines_angles() {
        let target = [DVec3::new(1.0, 1.6, 0.0)];
        let goal = IkGoal {
            ends: &[2],
            targets: &target,
            epsilon: 0.2,
            max_step: 10f64.to_radians(),
            tolerance: 1e-12,
            iterations: 500,
        };
        let theta = arm().solve_ik(&bent(), &goal, &IkMethod::PseudoInverse);
        let deg: Vec<f64> = theta[..2].iter().map(|t| t.to_degrees()).collect();
        assert!(close(&deg, &[38.624904, 38.739425], 1e-5), "{deg:?}");
        assert!((theta[1].cos() - 0.78).abs() < 1e-9);
    }
}
