//! [`SystemDescription`]: the bodies (robots, objects, environment) composed into one model.
//!
//! This is what the compiler hands the runtime (and what the artifact embeds) to build the
//! system [`crate::model`]: each body is a URDF with a root joint, a base placement in the
//! world, an optional SRDF, and extra frames (grippers, handles, contact surfaces) attached
//! to its links. Names inside the system are prefixed `<body>/`.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::BodyCollision;
use crate::math::Pose;

/// How a body's root link is attached to the world.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum RootJoint {
    /// Rigidly fixed at its base pose (nq = nv = 0).
    #[default]
    Fixed,
    /// Free-flyer SE(3): q = (x, y, z, qx, qy, qz, qw), v = (linear, angular) in the body frame.
    Freeflyer,
    /// Planar: q = (x, y, cos θ, sin θ), v = (vx, vy, ω) in the body frame.
    Planar,
}

/// Where a body's URDF comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum UrdfSource {
    /// A file on disk (already resolved: no `package://`).
    File(PathBuf),
    /// The URDF text itself (artifacts embed it so they are self-contained).
    Text(String),
}

/// A frame added to a link of a body: a gripper, a handle or a contact surface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExtraFrame {
    /// Local name (the system name is `<body>/<name>`).
    pub name: String,
    /// Link of the body the frame is attached to (local link name, no prefix).
    pub link: String,
    /// Placement of the frame in the link frame, `X_LF`.
    pub placement: Pose,
}

/// One body of the system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyDescription {
    /// Body name: the owner prefix of its joints and frames.
    pub name: String,
    /// The URDF.
    pub urdf: UrdfSource,
    /// The SRDF text, if any (disabled collision pairs, groups).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srdf: Option<String>,
    /// Root joint kind.
    #[serde(default)]
    pub root_joint: RootJoint,
    /// Placement of the root joint in the world, `X_WB` (for a free-flyer: the frame its
    /// configuration is expressed in).
    #[serde(default)]
    pub base_pose: Pose,
    /// Extra frames (grippers, handles, contact surfaces).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra_frames: Vec<ExtraFrame>,
    /// Bounds of a free-flyer or planar root's translation, `[[x_min, x_max], [y_min, y_max],
    /// [z_min, z_max]]` (m), used for sampling; `None` = unbounded (sampling then needs
    /// bounds from elsewhere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translation_bounds: Option<[[f64; 2]; 3]>,
    /// How the body's meshes become collision shapes (default: every mesh
    /// [`MeshModel::Auto`](super::MeshModel::Auto)).
    #[serde(default, skip_serializing_if = "BodyCollision::is_default")]
    pub collision: BodyCollision,
}

/// The whole system: bodies in declaration order (robots, then objects, then environment).
/// The configuration vector concatenates the bodies' joints in this order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SystemDescription {
    /// The bodies.
    pub bodies: Vec<BodyDescription>,
}
