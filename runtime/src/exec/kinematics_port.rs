//! [`KinematicsPort`]: what the execution layer needs from a kinematic model.
//!
//! The simulated world, the estimator and the supervisor only need the configuration space,
//! frame placements in the world and a few names; the system model implements this trait
//! (see `crate::model`), tests implement it with small hand-written mechanisms.
//!
//! Conventions: placements are `X_WF` (frame F in the world W); frames and joints by
//! qualified name `<body>/<name>`; a free-flyer root's coordinates are
//! x y z qx qy qz qw, its pose in the world is `base_pose · X(q)`.

use super::ConfigLayout;
use crate::math::Se3;

/// Where a body's root is and how it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyRoot {
    /// First `q` coordinate of its free-flyer root joint, `None` if fixed.
    pub free_flyer_q: Option<usize>,
    /// Placement of the root joint in the world, `X_WB`.
    pub base_pose: Se3,
}

/// A finger (or any scalar) joint: its coordinate and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarJoint {
    /// Index in `q`.
    pub idx_q: usize,
    /// Index in `v`.
    pub idx_v: usize,
    /// Lower limit (rad or m).
    pub lower: f64,
    /// Upper limit (rad or m).
    pub upper: f64,
}

/// Kinematics of the whole system.
pub trait KinematicsPort {
    /// The configuration space.
    fn layout(&self) -> &ConfigLayout;
    /// The index of a frame, by qualified name.
    fn frame_index(&self, name: &str) -> Option<usize>;
    /// `X_WF` at configuration `q` (may use internal scratch data, hence `&mut`).
    fn frame_placement(&mut self, q: &[f64], frame: usize) -> Se3;
    /// The root of a body, by name.
    fn body_root(&self, body: &str) -> Option<BodyRoot>;
    /// A scalar joint, by qualified name.
    fn scalar_joint(&self, name: &str) -> Option<ScalarJoint>;
}

/// The pose `base · X(q)` of a free-flyer whose coordinates start at `idx_q`.
pub fn free_flyer_pose(q: &[f64], idx_q: usize, base: &Se3) -> Se3 {
    let t = nalgebra::Vector3::new(q[idx_q], q[idx_q + 1], q[idx_q + 2]);
    let quat = [q[idx_q + 3], q[idx_q + 4], q[idx_q + 5], q[idx_q + 6]];
    base * Se3::from_quaternion_xyzw(quat, t)
}

/// Writes into `q` the free-flyer coordinates giving the world pose `X_WO = base · X(q)`.
pub fn set_free_flyer_pose(q: &mut [f64], idx_q: usize, base: &Se3, x_wo: &Se3) {
    let local = base.inverse_mul(x_wo);
    q[idx_q..idx_q + 3].copy_from_slice(local.translation.as_slice());
    let mut quat = local.quaternion_xyzw();
    // Keep the sign of the previous quaternion so paths stay continuous.
    let dot: f64 = (0..4).map(|k| quat[k] * q[idx_q + 3 + k]).sum();
    if dot < 0.0 {
        for c in &mut quat {
            *c = -*c;
        }
    }
    q[idx_q + 3..idx_q + 7].copy_from_slice(&quat);
}
