//! [`Plan`]: what the planner writes (`plan.json`) and the supervisor executes.
//!
//! A plan is a sequence of segments; each lies in one transition (a sub-edge for waypoint
//! transitions, named as in the graph) executed by the controller of that name, starts and
//! ends at rest, and carries its timed samples. Conventions: times in seconds from the start
//! of the plan, configurations in the model's joint order (rad, m, quaternions x y z w),
//! velocities in the tangent space (rad/s, m/s; free-flyer velocities in the body frame).
//! The document is deterministic: the same seed and inputs give byte-identical JSON; it is
//! compact unless asked pretty, and `schemas/plan.schema.json` is its JSON Schema.

use std::path::Path;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Version of the plan format.
pub const PLAN_FORMAT_VERSION: u32 = 1;

/// One timed sample of a segment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PlanSample {
    /// Time (s) from the start of the plan.
    pub t: f64,
    /// Configuration (length nq).
    pub q: Vec<f64>,
    /// Velocity (length nv).
    pub v: Vec<f64>,
}

/// One segment of a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PlanSegment {
    /// The transition (sub-edge) the segment lies in.
    pub transition: String,
    /// The waypoint transition the sub-edge belongs to, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoint_transition: Option<String>,
    /// The controller executing it (named after the transition).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    /// State the segment starts in.
    pub from_state: String,
    /// State the segment ends in.
    pub to_state: String,
    /// Start time (s).
    pub start_time_s: f64,
    /// End time (s).
    pub end_time_s: f64,
    /// Length (configuration-space distance).
    pub length: f64,
    /// Timed samples, first at `start_time_s`, last at `end_time_s`, both at rest.
    pub samples: Vec<PlanSample>,
}

/// Figures of the search kept in the plan (no wall-clock time, so that the document stays
/// reproducible).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PlanStatistics {
    /// Manipulation-RRT iterations.
    pub iterations: usize,
    /// Roadmap nodes.
    pub roadmap_nodes: usize,
    /// Path length before the random shortcut.
    pub length_before_shortcut: f64,
    /// Path length after.
    pub length_after_shortcut: f64,
    /// Shortcuts kept.
    pub shortcuts_accepted: usize,
    /// Detours through other graph states cut before the shortcut (a release and re-grasp
    /// of one handle joined by the state's loop, say; a pick-and-place followed by the other
    /// hand's grasp relayed by that grasp where the object lay).
    #[serde(default)]
    pub detours_cut: usize,
    /// The probability of a state-guided extension the search ran with
    /// ([`crate::planner::PlannerSettings::state_guidance`]; 0: plain Manipulation-RRT).
    #[serde(default)]
    pub state_guidance: f64,
    /// The share of the budgets the search walked a shortest state sequence for
    /// ([`crate::planner::PlannerSettings::sequence_walk`]; 0: none).
    #[serde(default)]
    pub sequence_walk: f64,
    /// What found the path: the walk, or Manipulation-RRT.
    #[serde(default)]
    pub solved_by: crate::planner::SearchStage,
    /// The graph states the plan passes through, in order (waypoint states aside, a state
    /// written once however long the plan stays in it).
    #[serde(default)]
    pub state_sequence: Vec<String>,
    /// A shortest sequence of graph states from the initial state to the goal's (empty when
    /// the graph has none): the fewest transitions any plan of the problem could take.
    #[serde(default)]
    pub shortest_state_sequence: Vec<String>,
}

/// A manipulation plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Plan {
    /// [`PLAN_FORMAT_VERSION`].
    pub format_version: u32,
    /// The seed it was planned with.
    pub seed: u64,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
    /// The name of every coordinate of q, in order (`<joint>`; a free-flyer's `<joint>/x`,
    /// `/y`, `/z`, `/qx`, `/qy`, `/qz`, `/qw`; a planar joint's `<joint>/x`, `/y`, `/cos`,
    /// `/sin`); filled by the writer that knows the model, empty otherwise.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub q_names: Vec<String>,
    /// Total duration (s).
    pub duration_s: f64,
    /// Search figures.
    pub statistics: PlanStatistics,
    /// Segments, in order.
    pub segments: Vec<PlanSegment>,
}

impl Plan {
    /// The plan as compact JSON, one line (deterministic).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string(self).expect("plan serialises");
        s.push('\n');
        s
    }

    /// The plan as indented JSON (deterministic).
    pub fn to_json_pretty(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("plan serialises");
        s.push('\n');
        s
    }

    /// Reads a plan from JSON.
    pub fn from_json(text: &str) -> Result<Plan, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// Writes `plan.json` into `dir` (created if missing), indented if `pretty`; returns
    /// the file written.
    pub fn write_to_dir(&self, dir: &Path, pretty: bool) -> std::io::Result<std::path::PathBuf> {
        std::fs::create_dir_all(dir)?;
        let file = dir.join("plan.json");
        let text = if pretty {
            self.to_json_pretty()
        } else {
            self.to_json()
        };
        crate::files::write_atomic(&file, text.as_bytes())?;
        Ok(file)
    }

    /// The segment active at time `t` (s), clamped to the plan.
    pub fn segment_at(&self, t: f64) -> Option<&PlanSegment> {
        self.segments
            .iter()
            .find(|s| t <= s.end_time_s)
            .or(self.segments.last())
    }
}
