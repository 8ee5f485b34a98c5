//! Controllers: one stack of tasks per executable transition, highest priority first.
//!
//! A controller is named after the transition whose path segments it executes (the
//! supervisor looks it up by the segment's transition name). `levels[0]` has the highest
//! priority; tasks of one level share it. Gains in 1/s (the task error decays as
//! `e' = -gain e`), forces in N, durations in s, lengths in m. Frames by qualified name.

use serde::{Deserialize, Serialize};

/// The step of a manipulation a transition (or sub-transition) performs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StepKind {
    /// Motion inside one state (loop transition): keep the grasps, track the path.
    Transit,
    /// From a state to the pregrasp of a new grasp: only keep the existing grasps.
    ToPregrasp,
    /// From pregrasp to contact: close the gripper until contact.
    Approach,
    /// From the grasp on a resting object to preplacement: lift the object along the
    /// support normal (the object leaves its support).
    Lift,
    /// From preplacement to the state holding the object: carry it away.
    Depart,
    /// From a state holding the object to its preplacement above the support.
    ToPreplace,
    /// From preplacement down to the support, along the support normal.
    Lower,
    /// Open the gripper until the contact breaks; record the object pose in the hand.
    Release,
    /// From pregrasp back to the state without the grasp.
    Retreat,
}

/// How a task knows it is done.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum EndCondition {
    /// Never ends on its own: regulated for the whole segment.
    Persistent,
    /// Ends when the reference path is finished and the error norm is below
    /// `error_threshold` (units of the task error: m and rad mixed), or after `timeout_s`.
    PathEnd {
        /// Error norm under which the task is done.
        error_threshold: f64,
        /// Time-out after the end of the reference path (s).
        timeout_s: f64,
    },
    /// Ends when the gripper's contact force exceeds `force_threshold_n` (contact made),
    /// or fails after `timeout_s`.
    Contact {
        /// Force (N).
        force_threshold_n: f64,
        /// Time-out (s).
        timeout_s: f64,
    },
    /// Ends when the gripper's contact force drops below `force_threshold_n` (contact
    /// broken), or fails after `timeout_s`.
    ContactBreak {
        /// Force (N).
        force_threshold_n: f64,
        /// Time-out (s).
        timeout_s: f64,
    },
}

/// Where a task's reference comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Reference {
    /// The planned path of the segment (its value and velocity at the current time).
    PlannedPath,
    /// The task's value at the start of the segment, held fixed.
    SegmentStart,
    /// The planned path gives the task's reference, as [`Reference::PlannedPath`]; its current
    /// value is measured by the camera (markers on the grippers and the objects, filtered),
    /// not computed from the believed configuration: a position-based visual servo.
    Measured,
    /// A force to reach (N), the gripper closing or opening at `speed` (joint units/s).
    Force {
        /// Target force (N).
        force_n: f64,
        /// Finger joint speed (m/s or rad/s).
        speed: f64,
    },
}

/// What a task regulates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TaskKind {
    /// Horizontal position (world x, y) of the robot's centre of mass, inside the support
    /// polygon of its feet.
    CenterOfMass {
        /// Robot name.
        robot: String,
        /// Foot frames making the support.
        feet: Vec<String>,
    },
    /// Full pose of a foot frame in the world (6 rows).
    FootPose {
        /// Robot name.
        robot: String,
        /// Foot frame.
        foot: String,
    },
    /// Relative pose of `frame` in `relative_to` (rows selected by `mask`): a grasp held
    /// (`relative_to` the handle frame) or, when two grippers hold one object, the second
    /// gripper relative to the first.
    RelativePose {
        /// Controlled frame (a gripper).
        frame: String,
        /// Reference frame (a handle, or the other gripper).
        relative_to: String,
        /// Rows of (x, y, z, rx, ry, rz).
        mask: [bool; 6],
        /// The grasp this task keeps: `(gripper, handle)`.
        gripper: String,
        /// Handle held.
        handle: String,
    },
    /// Close the gripper's finger joints on a handle until contact.
    GripperClose {
        /// Gripper.
        gripper: String,
        /// Handle being grasped.
        handle: String,
        /// Finger joints.
        joints: Vec<String>,
    },
    /// Open the gripper until the contact breaks; at separation record `X_GO`, the pose of
    /// the object root in the gripper frame.
    GripperOpen {
        /// Gripper.
        gripper: String,
        /// Handle released.
        handle: String,
        /// Finger joints.
        joints: Vec<String>,
        /// Object whose pose in the hand is recorded.
        object: String,
    },
    /// Move the object along the normal of its support: away from it by `distance_m`
    /// (lift) or toward it (lower), tracking the planned path.
    ContactNormal {
        /// Object moved.
        object: String,
        /// Gripper carrying it.
        gripper: String,
        /// Environment contact polygons (the support).
        environment_contacts: Vec<String>,
        /// Distance along the normal (m).
        distance_m: f64,
        /// `true` = away from the support, `false` = toward it.
        away: bool,
    },
    /// Pose of a held object's root frame in the world (rows selected by `mask`), moved by
    /// the gripper carrying it: lifting it off, or putting it down on, its support.
    ObjectPose {
        /// Object moved.
        object: String,
        /// Gripper carrying it.
        gripper: String,
        /// Rows of (x, y, z, rx, ry, rz).
        mask: [bool; 6],
    },
    /// Posture: track the planned configuration of the robots' joints.
    Posture {
        /// Robots whose joints are tracked.
        robots: Vec<String>,
    },
}

/// One task of a stack.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TaskDef {
    /// Task name, unique in its controller (`"talos/left_gripper holds box/handle1"`).
    pub name: String,
    /// What it regulates.
    pub task: TaskKind,
    /// Gain (1/s).
    pub gain: f64,
    /// When it is done.
    pub end: EndCondition,
    /// Where its reference comes from.
    pub reference: Reference,
}

/// The controller of one transition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControllerDef {
    /// Controller name = the transition name.
    pub name: String,
    /// The transition it executes.
    pub transition: String,
    /// The manipulation step.
    pub step: StepKind,
    /// Priority levels, highest first.
    pub levels: Vec<Vec<TaskDef>>,
}
