//! States and transitions of the constraint graph, as the artifact stores them.
//!
//! Names and structure are HPP's (hpp-manipulation's constraint-graph factory): states
//! `"g1 grasps h1 : g2 grasps h2"` / `"free"`, waypoint states `"<edge>_pregrasp"`, ...,
//! transitions `"g > h | <abbr>"`, `"g < h | <abbr>"`, `"Loop | <abbr>"`, sub-transitions
//! `"<edge>_01"`, level-set edges `"<edge>_ls"`. Everything refers to names.

use serde::{Deserialize, Serialize};

/// Which waypoint of a waypoint transition a waypoint state is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WaypointKind {
    /// Gripper at pregrasp, the rest as in the state without the grasp.
    Pregrasp,
    /// Object still placed and already grasped.
    Intersec,
    /// Object grasped and lifted above its support.
    Preplace,
}

/// Where a waypoint state belongs.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WaypointDef {
    /// The forward waypoint transition the state was created for.
    pub transition: String,
    /// Which waypoint.
    pub kind: WaypointKind,
}

/// A state of the constraint graph.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateDef {
    /// State name.
    pub name: String,
    /// For each gripper (artifact order), the handle whose grasp constraint holds in this
    /// state, or `null`.
    pub grasps: Vec<Option<String>>,
    /// Names of the numerical constraints defining the state.
    pub constraints: Vec<String>,
    /// Whether it is a waypoint state (never sampled by the planner on its own).
    pub is_waypoint: bool,
    /// For a waypoint state, its transition and kind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoint: Option<WaypointDef>,
}

/// What a transition does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TransitionKind {
    /// Motion inside a state.
    Loop,
    /// Adds one grasp (a waypoint transition made of sub-transitions).
    Grasp,
    /// Removes one grasp (a waypoint transition).
    Release,
    /// Level-set (crossed foliation) version of a grasp transition.
    GraspLevelSet,
    /// Level-set version of a release transition.
    ReleaseLevelSet,
    /// One sub-transition of a waypoint transition.
    Step,
    /// The level-set sub-transition of a level-set waypoint transition.
    LevelSetStep,
}

/// The foliation of a level-set sub-transition (Mirabel & Lamiraux 2017): the leaf is chosen
/// among those where the `condition` constraints hold, parameterised by `parameter`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LevelSetDef {
    /// Condition constraints.
    pub condition: Vec<String>,
    /// Parameter constraints.
    pub parameter: Vec<String>,
}

/// A transition of the constraint graph.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TransitionDef {
    /// Transition name.
    pub name: String,
    /// What it does.
    pub kind: TransitionKind,
    /// Source state.
    pub from: String,
    /// Target state.
    pub to: String,
    /// Selection weight: grasp/release 1, level-set 10, loops 0 (never chosen to extend the
    /// roadmap, only to connect), sub-transitions -1 (never chosen on their own).
    pub weight: i32,
    /// The state whose constraints hold along the transition (with `path_constraints`).
    pub containing_state: String,
    /// Whether the planner treats paths of this transition as short (no intermediate
    /// validation of the leaf).
    pub short: bool,
    /// For a waypoint transition, its sub-transitions in order (empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waypoints: Vec<String>,
    /// Constraints of the transition itself (foliation: complements held constant).
    pub path_constraints: Vec<String>,
    /// For a level-set sub-transition, its foliation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_set: Option<LevelSetDef>,
    /// The gripper whose grasp changes (grasp/release transitions and their steps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gripper: Option<String>,
    /// The handle whose grasp changes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub handle: Option<String>,
    /// The controller executing it; `None` for waypoint transitions, whose segments are
    /// executed by their sub-transitions' controllers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
}
