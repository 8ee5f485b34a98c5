//! Lie groups SO(3) and SE(3) and the configuration spaces of joints.
//!
//! Conventions: SI units; quaternions stored (x, y, z, w); a placement `X_AB` maps
//! coordinates in frame B to coordinates in frame A; spatial velocities and twists are
//! `Vector6` ordered (linear, angular). Jacobians of `exp`/`log` are right ("local")
//! Jacobians, as in Pinocchio.

pub mod dense;
mod joint_space;
mod pose;
mod se3;
mod se3_exp;
mod se3_jacobian;
mod skew;
mod so3;
mod so3_jacobian;

pub use joint_space::{se2_from_q, JointSpace, MAX_JOINT_NQ, MAX_JOINT_NV};
pub use pose::Pose;
pub use se3::{quaternion_from_rotation, rotation_from_quaternion_xyzw, Se3};
pub use se3_exp::{exp6, log6};
pub use se3_jacobian::{jexp6, jexp6_inverse, jlog6};
pub use skew::{skew, unskew};
pub use so3::{exp3, log3};
pub use so3_jacobian::{jexp3, jexp3_inverse, jlog3};
