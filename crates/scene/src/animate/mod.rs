//! Animation (chapter XIII of the course; docs/animation.md): the course's quaternions,
//! slerp, yaw/pitch/roll, ease curves and kinematic chains with inverse kinematics, and glTF
//! playback — keyframe samplers, node poses, morph targets and linear blend skinning on the
//! CPU ([`Scene::posed`](crate::Scene::posed)).

mod dense;
mod ease;
mod euler;
mod extent;
mod kinematics;
mod morph;
mod pose;
mod properties;
mod quaternion;
mod sampler;
mod skinning;

pub use dense::Matrix;
pub use ease::{chase, chase_with_inertia, hermite_basis, EaseToRest};
pub use euler::{unwrap_angle, YawPitchRoll};
pub use extent::DeformExtent;
pub use kinematics::{
    ik_step, null_space_projection, weighted_pseudo_inverse_step, Chain, ChainPose, IkGoal,
    IkMethod, Link,
};
pub(crate) use morph::displace;
pub use pose::Pose;
pub use properties::{apply_properties, Animated};
pub use quaternion::{lerp, slerp_weights, Quaternion, NEAR_PARALLEL_F32, NEAR_PARALLEL_F64};
pub use skinning::{blend_matrix, influences, joint_matrices, skin_primitive};
