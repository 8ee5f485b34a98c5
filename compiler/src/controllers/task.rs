//! [`TaskSpec`]: one task of a generated stack, by ids (expanded to an
//! [`agimus_runtime::artifact::TaskDef`] by `emit`).

use crate::factory::{GripperId, HandleId};

/// A task of a stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TaskSpec {
    /// Centre of mass of the robot of `TaskIr::balance[balance]` over its feet.
    CenterOfMass {
        /// Index in `TaskIr::balance`.
        balance: u16,
    },
    /// Foot `foot` of `TaskIr::balance[balance]` fixed.
    FootPose {
        /// Index in `TaskIr::balance`.
        balance: u16,
        /// Index of the foot in its `feet`.
        foot: u16,
    },
    /// A held grasp: the gripper keeps its pose relative to the handle, or (when another
    /// gripper holds the same object first) relative to that gripper.
    HoldGrasp {
        /// Gripper.
        gripper: GripperId,
        /// Handle.
        handle: HandleId,
        /// The first holder of the same object, when this gripper is not it.
        relative_to: Option<GripperId>,
    },
    /// Bring the gripper onto the handle along the planned approach, its pose relative to
    /// the handle measured by the camera (a visual servo).
    Approach {
        /// Gripper.
        gripper: GripperId,
        /// Handle.
        handle: HandleId,
    },
    /// The pose of the object of `handle`, carried by `gripper`, along its planned path,
    /// measured by the camera (lifting it off or putting it down on its support).
    ObjectPose {
        /// Gripper carrying the object.
        gripper: GripperId,
        /// Handle held (names the object).
        handle: HandleId,
    },
    /// Leave the handle along the planned retreat, relative to the handle (a release keeps
    /// the gripper on the placed object while it opens, then backs off from it).
    Retreat {
        /// Gripper.
        gripper: GripperId,
        /// Handle.
        handle: HandleId,
    },
    /// Close the gripper on the handle until contact.
    GripperClose {
        /// Gripper.
        gripper: GripperId,
        /// Handle.
        handle: HandleId,
    },
    /// Open the gripper until the contact breaks; record the object pose in the hand.
    GripperOpen {
        /// Gripper.
        gripper: GripperId,
        /// Handle.
        handle: HandleId,
    },
    /// Move the object of `handle`, held by `gripper`, along its support normal.
    ContactNormal {
        /// Gripper carrying the object.
        gripper: GripperId,
        /// Handle held (names the object).
        handle: HandleId,
        /// Away from the support (lift) or toward it (lower).
        away: bool,
    },
    /// Track the planned configuration.
    Posture,
}
