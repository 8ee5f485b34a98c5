//! What a task sets up besides its graph: joints locked at a value, joint bounds replacing
//! the URDF limits (HPP's `createLockedJoint` and `setJointBounds`), and planner settings
//! (HPP's `setErrorThreshold`, `setMaxIterProjection`, `setMaxIterPathPlanning`).
//!
//! Conventions: qualified joint names `<body>/<joint>` of 1-dof joints, values in rad or m.
//! [`super::build_model`] applies the bounds, and bounds a locked joint at its value; the
//! compiler writes locked values into the problem's configurations.

use serde::{Deserialize, Serialize};

/// A 1-dof joint held at a value in every state and transition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LockedJointDef {
    /// Qualified joint name.
    pub joint: String,
    /// Its value (rad or m).
    pub value: f64,
}

/// New position bounds of a 1-dof joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointBoundsDef {
    /// Qualified joint name.
    pub joint: String,
    /// Lower bound (rad or m).
    pub lower: f64,
    /// Upper bound (rad or m).
    pub upper: f64,
}

/// Planner settings the task sets; `None` keeps the planner's default (see
/// `planner::PlannerSettings`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannerDef {
    /// Error threshold of every projection (m and rad mixed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error_threshold: Option<f64>,
    /// Newton iterations of one projection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_projection_iterations: Option<usize>,
    /// Manipulation-RRT iterations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<usize>,
    /// Step of the progressive path projection (configuration-space distance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_projection_step: Option<f64>,
    /// Probability of a state-guided extension (0 to 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state_guidance: Option<f64>,
    /// Share of the time budget spent walking a shortest state sequence first (0 to 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sequence_walk: Option<f64>,
}

impl PlannerDef {
    /// Whether no setting is given.
    pub fn is_empty(&self) -> bool {
        *self == PlannerDef::default()
    }
}
