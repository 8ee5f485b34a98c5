//! The manipulation scene of an artifact: grippers, handles, objects, contact surfaces.
//!
//! Conventions: frames by qualified name (`<body>/<link>`), placements `X_LF` of the frame F
//! in its link L, lengths in metres, contact polygons in the link frame.

use serde::{Deserialize, Serialize};

use crate::math::Pose;

/// A gripper: a frame on a robot link whose x axis is the approach direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GripperDef {
    /// `<robot>/<gripper>`: also the name of its frame in the system model.
    pub name: String,
    /// Robot (body) name.
    pub robot: String,
    /// `<robot>/<link>` the gripper frame is attached to.
    pub link: String,
    /// `X_LG`, the gripper frame in its link.
    pub placement: Pose,
    /// Clearance (m) kept along the approach axis at pregrasp (added to the handle's).
    pub clearance_m: f64,
    /// Finger joints (`<robot>/<joint>`) that the gripper tasks close and open.
    pub joints: Vec<String>,
}

/// A handle: a frame on an object link; a grasp superposes a gripper frame on it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HandleDef {
    /// `<object>/<handle>`: also the name of its frame in the system model.
    pub name: String,
    /// Object name.
    pub object: String,
    /// `<object>/<link>` the handle frame is attached to.
    pub link: String,
    /// `X_LH`, the handle frame in its link; its x axis points into the object (approach).
    pub placement: Pose,
    /// Clearance (m) kept along the approach axis at pregrasp (added to the gripper's).
    pub clearance_m: f64,
    /// Which of (x, y, z, rx, ry, rz), in the gripper frame, the grasp constrains.
    pub mask: [bool; 6],
}

/// A convex planar contact polygon attached to a body link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactDef {
    /// `<owner>/<contact>`.
    pub name: String,
    /// Owner body (object or environment).
    pub owner: String,
    /// `<owner>/<link>` the polygon is expressed in.
    pub link: String,
    /// Vertices (m) in the link frame, counter-clockwise seen from outside.
    pub points: Vec<[f64; 3]>,
    /// Unit outward normal in the link frame, `(p1 - p0) x (p2 - p1)` normalised.
    pub normal: [f64; 3],
}

/// An object: a free body with handles and contact surfaces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectDef {
    /// Object (body) name.
    pub name: String,
    /// Its handles (`<object>/<handle>`), in declaration order.
    pub handles: Vec<String>,
    /// Its contact surfaces (`<object>/<contact>`).
    pub contacts: Vec<String>,
    /// Its physical parameters, as the task sets them (absent: the simulation's defaults).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<ObjectPhysics>,
}

/// The physical parameters a task sets for an object; each absent one takes the simulated
/// world's default.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectPhysics {
    /// Coulomb friction coefficient (>= 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Restitution in [0, 1] (0: no bounce).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Linear force at which a grasp of the object breaks (N, > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grasp_break_force_n: Option<f64>,
}
