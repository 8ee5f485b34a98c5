//! Named numerical constraint definitions: what each constraint of the graph computes.
//!
//! The runtime's `constraints` layer implements one function per [`ConstraintKind`]. Every
//! frame is a qualified name of the system model (`<body>/<frame>`); a gripper frame `G`
//! and a handle frame `H` are the extra frames of [`super::GripperDef`] and
//! [`super::HandleDef`]. Error vectors are ordered (x, y, z, rx, ry, rz) with the
//! rotational part `log3` of the relative rotation. Lengths in metres.
//!
//! A constraint has a right-hand side: zero unless stated otherwise. A *complement* (a
//! foliation parameter) has a right-hand side equal to its value at the configuration a
//! transition starts from, so that along an edge those coordinates stay constant.

use serde::{Deserialize, Serialize};

/// One named constraint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConstraintDef {
    /// Name as HPP writes it (`"ur5/gripper grasps box/handle"`, `"place_box/complement"`).
    pub name: String,
    /// What the constraint computes.
    pub kind: ConstraintKind,
}

/// What a constraint computes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ConstraintKind {
    /// Grasp: the handle frame coincides with the gripper frame. Error: the rows of
    /// `log6(X_GH)` (X_GH = pose of H in G) selected by `mask`.
    Grasp {
        /// Gripper frame.
        gripper: String,
        /// Handle frame.
        handle: String,
        /// Rows of (x, y, z, rx, ry, rz) constrained.
        mask: [bool; 6],
    },
    /// Complement of a partial grasp: the rows of `log6(X_GH)` the grasp leaves free
    /// (`mask` = the free rows), held at their value along an edge.
    GraspComplement {
        /// Gripper frame.
        gripper: String,
        /// Handle frame.
        handle: String,
        /// Rows fixed by the complement (the negation of the grasp's mask).
        mask: [bool; 6],
    },
    /// Pregrasp: the gripper frame sits `clearance_m` behind the handle along the handle's
    /// x axis, same orientation. Error: the rows of `log6(X_GH')` selected by `mask`, where
    /// `H'` is the handle frame moved back along its x axis, `X_HH' =
    /// translation(-clearance_m, 0, 0)`.
    Pregrasp {
        /// Gripper frame.
        gripper: String,
        /// Handle frame.
        handle: String,
        /// Rows constrained (the grasp's mask).
        mask: [bool; 6],
        /// Gripper clearance + handle clearance (m).
        clearance_m: f64,
    },
    /// Placement: one of the object's contact polygons lies on one of the environment's,
    /// normals opposite, the object polygon's centre inside the environment polygon, at a
    /// gap of `margin_m` along the environment normal. Error: (signed gap - margin, the two
    /// tilt angles between the normals); 3 rows.
    Placement {
        /// Object name.
        object: String,
        /// The object's contact polygons (any of them may be the resting face).
        object_contacts: Vec<String>,
        /// The environment contact polygons (any of them may be the support).
        environment_contacts: Vec<String>,
        /// Gap kept between the faces (m).
        margin_m: f64,
    },
    /// Complement of a placement: the object's position in the support plane (x, y) and
    /// its rotation about the support normal (yaw), expressed in the environment contact
    /// frame; 3 rows, held constant along an edge.
    PlacementComplement {
        /// Object name.
        object: String,
        /// As in the placement.
        object_contacts: Vec<String>,
        /// As in the placement.
        environment_contacts: Vec<String>,
    },
    /// Preplacement: as the placement, but the gap is `margin_m + distance_m` (the object
    /// lifted along the support normal).
    Preplacement {
        /// Object name.
        object: String,
        /// As in the placement.
        object_contacts: Vec<String>,
        /// As in the placement.
        environment_contacts: Vec<String>,
        /// Gap kept between the faces (m).
        margin_m: f64,
        /// Lift along the support normal (m).
        distance_m: f64,
    },
    /// A joint locked at its value (the right-hand side is the value where the edge
    /// starts): used for objects with no contact surface, which stay where they are.
    LockedJoint {
        /// Qualified joint name (`<body>/root_joint` for an object's root).
        joint: String,
    },
    /// Static balance, centre of mass: the horizontal (world x, y) projection of the
    /// robot's centre of mass equals the mean of the feet frames' origins; 2 rows.
    BalanceCom {
        /// Robot name.
        robot: String,
        /// Foot frames (`<robot>/<link>`).
        feet: Vec<String>,
    },
    /// Static balance, feet: each foot frame keeps its world pose; 6 rows per foot; the
    /// right-hand side is the feet poses of the initial configuration.
    BalanceFeet {
        /// Robot name.
        robot: String,
        /// Foot frames (`<robot>/<link>`).
        feet: Vec<String>,
    },
}
