//! The planning problem of an artifact, and statistics of the rule pruning.
//!
//! Conventions: joint values in rad or m, poses `X_WB` of body roots in the world.

use serde::{Deserialize, Serialize};

use crate::math::Pose;

/// Named joint values and body poses (a partial configuration).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConfigurationDef {
    /// `(<body>/<joint>, value)` for 1-dof joints (rad or m).
    pub joints: Vec<(String, f64)>,
    /// `(body, X_WB)` poses of free-flyer roots in the world.
    pub poses: Vec<(String, Pose)>,
}

/// Initial configuration and goal.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProblemDef {
    /// Initial configuration (joints not given take their neutral value).
    pub initial: ConfigurationDef,
    /// Goal configuration values (what is given must be reached).
    pub goal: ConfigurationDef,
    /// Initial grasp state name, when the task names one (its `initial.grasps`): the start
    /// configuration is projected onto that state when it does not satisfy it, and the
    /// objects it holds start in their grippers. Absent: the start's state is the most
    /// constrained one its configuration satisfies (usually `free`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_state: Option<String>,
    /// Goal state name, when the task names one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_state: Option<String>,
}

/// How many grasp vectors one rule decided.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleVerdictCount {
    /// Index of the rule in the task file.
    pub rule: usize,
    /// The rule's verdict.
    pub allow: bool,
    /// Grasp vectors this rule decided (it was the first applicable one).
    pub decided: usize,
}

/// What the enumeration considered and what the rules removed.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleStatistics {
    /// Distinct grasp vectors examined (reachable by one grasp from a kept vector).
    pub vectors_considered: usize,
    /// Grasp vectors kept as states.
    pub vectors_kept: usize,
    /// Per rule, the vectors it decided (refused ones are removed).
    pub rules: Vec<RuleVerdictCount>,
    /// Vectors refused because no rule applied.
    pub refused_no_rule_applies: usize,
    /// Vectors refused because a gripper held a handle outside its `possible_grasps`.
    pub refused_possible_grasps: usize,
}
