//! [`Frame`]: a named frame rigidly attached to a joint (or to the world).
//!
//! Conventions: `placement = X_JF`, the frame F in its parent joint frame J (or in the world
//! W when `parent_joint` is `None`). Names are `<body>/<name>`.

use super::{BodyId, FrameId, JointId};
use crate::math::Se3;

/// What a frame stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FrameKind {
    /// A URDF link (moved by a joint, or fixed to its parent link by a fixed joint).
    Link,
    /// An extra frame of the system description (gripper, handle, contact surface).
    Extra,
}

/// A frame of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// System name `<body>/<name>`.
    pub name: String,
    /// Link or extra frame.
    pub kind: FrameKind,
    /// The joint it moves with; `None` if fixed in the world.
    pub parent_joint: Option<JointId>,
    /// Placement in the parent joint frame (or the world), `X_JF`.
    pub placement: Se3,
    /// The link frame it is attached to (itself for a link).
    pub link: FrameId,
    /// The body it belongs to.
    pub body: BodyId,
}
