//! [`Pose`]: the plain, serialisable form of a rigid placement.
//!
//! Conventions: translation in metres; rotation as a unit quaternion stored (x, y, z, w).
//! A `Pose` named `X_AB` maps coordinates in frame B to coordinates in frame A.

use serde::{Deserialize, Serialize};

/// A rigid placement written as plain numbers, for files (task IR, artifact).
///
/// The numerics use [`super::Se3`]; convert with [`Pose::to_se3`] and [`Pose::from_se3`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Translation (m).
    pub xyz: [f64; 3],
    /// Rotation as a unit quaternion, (x, y, z, w).
    pub quat_xyzw: [f64; 4],
}

impl Pose {
    /// The identity placement.
    pub const IDENTITY: Pose = Pose {
        xyz: [0.0, 0.0, 0.0],
        quat_xyzw: [0.0, 0.0, 0.0, 1.0],
    };
}

impl Default for Pose {
    fn default() -> Self {
        Pose::IDENTITY
    }
}
