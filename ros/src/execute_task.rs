//! The `agimus_msgs/action/ExecuteTask` action `agimus serve --goals` serves: its goal,
//! result and feedback as serde types whose CDR form is the definition shipped in
//! `ros/interfaces/agimus_msgs/action/ExecuteTask.action`, and [`goal_artifact`], which
//! turns a goal into the artifact whose problem the run solves.
//!
//! A goal has the form of the task file's `problem.goal`: a graph state to end in (empty:
//! the one the goal configuration implies), joint values to reach (model names such as
//! `ur5/elbow_joint`, or the deployment's robot names) and poses of bodies with a free-
//! flying root (objects) in the world frame. A goal with every field empty is the task's
//! own `problem.goal`. Units: rad or m; poses `X_WB` with quaternions (x, y, z, w).

use agimus_runtime::artifact::{Artifact, ConfigurationDef};
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::math::Pose;
use agimus_runtime::model::Model;
use ros2_client::{ActionTypeName, Message};
use serde::{Deserialize, Serialize};

use crate::deployment::Wiring;
use crate::msg::Pose as PoseMsg;

/// The action's type: package `agimus_msgs`, action `ExecuteTask`.
pub fn action_type() -> ActionTypeName {
    ActionTypeName::new("agimus_msgs", "ExecuteTask")
}

/// The goal (`ExecuteTask_Goal`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExecuteTaskGoal {
    /// Graph state to end in; empty: the one the goal configuration implies.
    pub state: String,
    /// Joints to reach (model or robot names).
    pub joint_names: Vec<String>,
    /// Their values (rad or m), one per name.
    pub joint_positions: Vec<f64>,
    /// Bodies to place (objects).
    pub object_names: Vec<String>,
    /// Their poses in the world frame, one per name.
    pub object_poses: Vec<PoseMsg>,
}
impl Message for ExecuteTaskGoal {}

impl ExecuteTaskGoal {
    /// Whether every field is empty: the task's own goal.
    pub fn is_task_goal(&self) -> bool {
        self.state.is_empty()
            && self.joint_names.is_empty()
            && self.joint_positions.is_empty()
            && self.object_names.is_empty()
            && self.object_poses.is_empty()
    }
}

/// The result (`ExecuteTask_Result`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExecuteTaskResult {
    /// Whether the goal was reached (the measured objects at their goal poses).
    pub success: bool,
    /// What went wrong (empty on success): a goal the task cannot have, where the run
    /// stopped, the last failure.
    pub message: String,
    /// The states visited, in order (the path through the graph).
    pub visited_states: Vec<String>,
    /// The transitions executed, in order.
    pub transitions: Vec<String>,
    /// Plans made after the first.
    pub replans: u32,
}
impl Message for ExecuteTaskResult {}

/// The feedback (`ExecuteTask_Feedback`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExecuteTaskFeedback {
    /// `estimation`, `planning`, `execution` or `goal_check`.
    pub stage: String,
    /// Index of the segment executing (from 0; across re-plans).
    pub segment: u32,
    /// Segments of the current plan.
    pub segments: u32,
    /// The transition executing (empty before the first segment).
    pub transition: String,
}
impl Message for ExecuteTaskFeedback {}

/// The artifact whose problem is `goal`: `artifact` itself for the task's own goal, else a
/// copy with the goal replaced (the graph and controllers unchanged). Names are checked
/// against the model, the graph and the wiring; the error says which name is unknown and
/// the closest known one.
pub fn goal_artifact(
    goal: &ExecuteTaskGoal,
    artifact: &Artifact,
    model: &Model,
    graph: &ConstraintGraph,
    wiring: &Wiring,
) -> Result<Artifact, String> {
    if goal.is_task_goal() {
        return Ok(artifact.clone());
    }
    if goal.joint_names.len() != goal.joint_positions.len() {
        return Err(format!(
            "{} joint names but {} joint positions: give one position per name",
            goal.joint_names.len(),
            goal.joint_positions.len()
        ));
    }
    if goal.object_names.len() != goal.object_poses.len() {
        return Err(format!(
            "{} object names but {} object poses: give one pose per name",
            goal.object_names.len(),
            goal.object_poses.len()
        ));
    }
    let mut def = ConfigurationDef::default();
    for (name, &value) in goal.joint_names.iter().zip(&goal.joint_positions) {
        let model_name = wiring
            .state_joints
            .iter()
            .find(|j| &j.name == name)
            .map_or(name.as_str(), |j| j.model_name.as_str());
        let Some(id) = model.joint_id(model_name) else {
            let known = model.joints().iter().map(|j| j.name.as_str());
            return Err(unknown("joint", name, known));
        };
        if model.joint(id).nq != 1 {
            return Err(format!(
                "joint `{name}` has {} coordinates: a goal gives values of 1-dof joints",
                model.joint(id).nq
            ));
        }
        if !value.is_finite() {
            return Err(format!(
                "joint `{name}`: the position {value} is not finite"
            ));
        }
        def.joints.push((model_name.to_string(), value));
    }
    for (name, pose) in goal.object_names.iter().zip(&goal.object_poses) {
        let root = model
            .body_id(name)
            .and_then(|b| model.body(b).root_joint)
            .filter(|&j| model.joint(j).nq == 7);
        if root.is_none() {
            let known = artifact.objects.iter().map(|o| o.name.as_str());
            return Err(unknown("object", name, known));
        }
        let p = pose.position;
        let r = pose.orientation;
        let n = (r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w).sqrt();
        let finite = [p.x, p.y, p.z, r.x, r.y, r.z, r.w]
            .iter()
            .all(|x| x.is_finite());
        if !finite || n < 1e-9 {
            return Err(format!(
                "object `{name}`: the pose is not finite or its quaternion is zero"
            ));
        }
        def.poses.push((
            name.clone(),
            Pose {
                xyz: [p.x, p.y, p.z],
                quat_xyzw: [r.x / n, r.y / n, r.z / n, r.w / n],
            },
        ));
    }
    let goal_state = if goal.state.is_empty() {
        None
    } else if graph
        .states()
        .any(|(_, s)| s.name == goal.state && !s.is_waypoint)
    {
        Some(goal.state.clone())
    } else {
        // Waypoint states are not goals: a plan ends in a grasp state.
        let known = (graph.states())
            .filter(|(_, s)| !s.is_waypoint)
            .map(|(_, s)| s.name.as_str());
        return Err(unknown("state", &goal.state, known));
    };
    let mut out = artifact.clone();
    out.problem.goal = def;
    out.problem.goal_state = goal_state;
    Ok(out)
}

/// "unknown {what} `name`", with the closest known names when some are close.
fn unknown<'a>(what: &str, name: &str, known: impl Iterator<Item = &'a str>) -> String {
    let closest = agimus_runtime::suggest::closest_names(name, known);
    match agimus_runtime::suggest::did_you_mean(&closest) {
        Some(hint) => format!("unknown {what} `{name}` ({hint})"),
        None => format!("unknown {what} `{name}`"),
    }
}
