//! [`GeometryObject`]: one collision geometry of the model, with its loaded shape.
//!
//! Conventions: `X_JS` is the placement of the parry shape frame S in the frame J of the
//! joint that moves it (or in the world W when `parent_joint` is `None`):
//! `X_JS = X_JL · X_LG · X_GS` (link in joint, URDF geometry in link, parry shape in
//! geometry). Lengths in metres.

use std::path::PathBuf;

use super::{CollisionShape, ShapePose};
use crate::model::{BodyId, FrameId, JointId, MeshModel};

/// A collision geometry, ready for queries.
#[derive(Clone, Debug)]
pub struct GeometryObject {
    /// Name (`<body>/<link>/<index>` or the URDF name, as in the model).
    pub name: String,
    /// The link frame it is attached to.
    pub link: FrameId,
    /// The joint that moves it; `None` when fixed in the world.
    pub parent_joint: Option<JointId>,
    /// The body (robot, object, environment) it belongs to.
    pub body: BodyId,
    /// Placement of the shape frame in the parent joint frame (or world), `X_JS`.
    pub X_JS: ShapePose,
    /// The loaded shape.
    pub shape: CollisionShape,
    /// Largest distance from the parent joint origin (or, when fixed in the world, from the
    /// world origin) to a point of the shape (m).
    pub radius_about_joint_m: f64,
    /// The mesh file the shape was made from, if any.
    pub mesh_path: Option<PathBuf>,
    /// The model a mesh became ([`MeshModel::Auto`] resolved); `None` for a primitive.
    pub mesh_model: Option<MeshModel>,
    /// The key of its convex decomposition (see [`super::GeometryModel::convex_parts`]).
    pub decomposition_key: Option<String>,
}
