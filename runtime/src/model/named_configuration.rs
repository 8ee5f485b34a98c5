//! [`configuration_from_named`]: a configuration vector from joint values and body poses
//! given by name (a task's `initial` / `goal`, an SRDF group state).
//!
//! Conventions: joint values in rad (revolute, continuous) or m (prismatic); body poses are
//! placement of a body's free-flyer root in the frame of its base pose (the world when
//! the base pose is the identity, as usual for free bodies), quaternion (x, y, z, w), written
//! into q as (x, y, z, qx, qy, qz, qw); a planar root takes (x, y) and the yaw of the pose.

use super::{JointKind, Model};
use crate::math::Pose;

/// Why a named configuration does not fit the model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NamedConfigurationError {
    /// No joint of that name.
    #[error("the model has no joint `{joint}`")]
    UnknownJoint {
        /// The joint name.
        joint: String,
    },
    /// The joint does not take one value (a free-flyer, planar or mimic joint).
    #[error("joint `{joint}` does not take a single value (give a pose for free-flyer and planar roots)")]
    NotScalar {
        /// The joint name.
        joint: String,
    },
    /// No body of that name, or its root is neither a free-flyer nor planar.
    #[error("body `{body}` has no free-flyer or planar root joint to place")]
    NotPlaceable {
        /// The body name.
        body: String,
    },
}

/// Writes into `q` (length nq) the model's neutral configuration overridden by `joints`
/// (`(<body>/<joint>, value)`) and `poses` (`(body, X_WB)` of free-flyer or planar roots).
pub fn configuration_from_named(
    model: &Model,
    joints: &[(String, f64)],
    poses: &[(String, Pose)],
    q: &mut [f64],
) -> Result<(), NamedConfigurationError> {
    q.copy_from_slice(model.neutral().as_slice());
    for (name, value) in joints {
        let id = model
            .joint_id(name)
            .ok_or_else(|| NamedConfigurationError::UnknownJoint {
                joint: name.clone(),
            })?;
        let joint = model.joint(id);
        if !joint.kind.is_scalar() || joint.nq != 1 {
            return Err(NamedConfigurationError::NotScalar {
                joint: name.clone(),
            });
        }
        q[joint.idx_q] = *value;
    }
    for (body, pose) in poses {
        let root = model
            .joint_id(&format!("{body}/root_joint"))
            .ok_or_else(|| NamedConfigurationError::NotPlaceable { body: body.clone() })?;
        let joint = model.joint(root);
        let i = joint.idx_q;
        match joint.kind {
            JointKind::FreeFlyer => {
                q[i..i + 3].copy_from_slice(&pose.xyz);
                q[i + 3..i + 7].copy_from_slice(&pose.quat_xyzw);
            }
            JointKind::Planar => {
                let [x, y, z, w] = pose.quat_xyzw;
                let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
                q[i] = pose.xyz[0];
                q[i + 1] = pose.xyz[1];
                q[i + 2] = yaw.cos();
                q[i + 3] = yaw.sin();
            }
            _ => return Err(NamedConfigurationError::NotPlaceable { body: body.clone() }),
        }
    }
    Ok(())
}
