//! [`RunReport`]: what a supervised run did and how it ended.
//!
//! Conventions: wall-clock timings in seconds of computation (simulation stepping excluded
//! from nothing: `execution_s` is the wall time of the control loop, which simulates
//! faster than real time), simulated time in seconds, pose errors in metres and degrees.

use serde::Serialize;

use super::BodyCorrection;

/// The stage of the pipeline something happened in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// State estimation.
    Estimation,
    /// Planning.
    Planning,
    /// Execution of the segments.
    Execution,
    /// The final check against the goal.
    GoalCheck,
}

/// What kind of failure was seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum FailureKind {
    /// No state of the graph matches the measured world (e.g. the object fell).
    NoMatchingState,
    /// The planner found no path.
    PlanningFailed,
    /// A controller's end condition timed out (e.g. no contact: the grasp missed).
    ControllerFailed,
    /// After a mode change the world is not where the plan says (e.g. the object slipped).
    WorldMismatch,
    /// At pregrasp the gripper is not where the model says relative to the handle
    /// (calibration error); a correction was applied.
    CalibrationMismatch,
    /// The plan was executed but the object is not at its goal.
    GoalNotReached,
    /// The re-planning budget is used up.
    ReplanBudgetExhausted,
    /// A stop was asked (SIGINT or SIGTERM): the run ended at the next tick or stage.
    Stopped,
    /// A held object slipped out of the hand (its grasp broke).
    ObjectDropped,
    /// An object came to rest off every support (on the floor).
    ObjectFell,
    /// A released object came to rest turned over.
    ObjectTipped,
    /// A resting object was moved by an unplanned contact.
    ObjectDisturbed,
    /// A robot link penetrates the environment beyond the threshold.
    RobotContact,
    /// The robot stopped answering (no joint states within the watchdog's time, or its
    /// node left): the commands were zeroed and the run stopped.
    RobotLost,
}

/// One failure seen during the run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailureRecord {
    /// Simulated time (s).
    pub t_s: f64,
    /// Stage.
    pub stage: Stage,
    /// Executed-segment index, when in execution.
    pub segment: Option<usize>,
    /// Transition of that segment.
    pub transition: Option<String>,
    /// Kind.
    pub kind: FailureKind,
    /// Explanation.
    pub reason: String,
    /// Whether the supervisor recovered from it (re-estimated and re-planned).
    pub recovered: bool,
}

/// Wall-clock time spent per stage (s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimings {
    /// Estimation (all estimates of the run).
    pub estimation_s: f64,
    /// Planning (all plans of the run).
    pub planning_s: f64,
    /// Execution: the control loop and simulation.
    pub execution_s: f64,
    /// The whole run.
    pub total_s: f64,
}

/// Final pose error of an object with respect to its goal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObjectPoseError {
    /// Object name.
    pub object: String,
    /// Position error (m).
    pub position_m: f64,
    /// Rotation error (degrees).
    pub rotation_deg: f64,
}

/// A calibration correction the supervisor applied.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CalibrationRecord {
    /// Simulated time (s).
    pub t_s: f64,
    /// Gripper.
    pub gripper: String,
    /// Translation of the correction (m).
    pub translation: [f64; 3],
    /// Rotation angle of the correction (rad).
    pub rotation_rad: f64,
}

/// A grasp the world saw close, with its true error (what a test of the approach reads).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspRecord {
    /// Simulated time (s).
    pub t_s: f64,
    /// Gripper.
    pub gripper: String,
    /// Handle.
    pub handle: String,
    /// Distance of the gripper frame from the handle frame at closure (m).
    pub error_m: f64,
    /// Angle between them (rad).
    pub error_rad: f64,
}

/// One estimate of the run, summarised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EstimateSummary {
    /// Simulated time (s).
    pub t_s: f64,
    /// State recognised.
    pub state: String,
    /// Projection corrections.
    pub corrections: Vec<BodyCorrection>,
}

/// Wall time of the controller ticks (µs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TickTimes {
    /// Number of ticks.
    pub ticks: u64,
    /// Median (µs).
    pub median: f64,
    /// 99th percentile (µs).
    pub p99: f64,
    /// Largest (µs).
    pub max: f64,
}

/// What the executor measured over a run, on the true robot configuration.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ExecutorStatistics {
    /// Wall time of one tick of the controller (reference sampling, belief, stack solve).
    pub tick_time_us: Option<TickTimes>,
    /// Largest distance of a balancing robot's foot from where it stood at the start (m);
    /// `None` without a balancing robot.
    pub max_foot_drift_m: Option<f64>,
    /// Smallest signed distance of a balancing robot's centre of mass (x, y) to the edges of
    /// the support polygon of its feet (m, positive inside); `None` without one.
    pub min_com_margin_m: Option<f64>,
    /// Largest excursion of a robot joint beyond its position limits (rad or m; 0 = none).
    pub max_joint_limit_violation: f64,
}

/// The largest error of one task over a segment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskErrorMax {
    /// Task name.
    pub task: String,
    /// Largest error norm (the task's units).
    pub max_error: f64,
}

/// One executed segment, summarised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentSummary {
    /// Executed-segment index.
    pub index: usize,
    /// Transition (its controller has the same name).
    pub transition: String,
    /// Simulated time it started and ended (s).
    pub start_s: f64,
    /// End (s).
    pub end_s: f64,
    /// Largest error of every task of its controller.
    pub tasks: Vec<TaskErrorMax>,
}

/// How the segments were executed.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ExecutionSummary {
    /// The executor (`"stack of tasks"`: each segment by its transition's compiled stack).
    pub executor: String,
    /// What the executor measured.
    #[serde(flatten)]
    pub statistics: ExecutorStatistics,
    /// The simulated world (`"physical"` or `"kinematic"`).
    pub world: String,
    /// Wall time of one step of the world's dynamics (physical world only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub physics_step_us: Option<TickTimes>,
    /// Every executed segment.
    pub segments: Vec<SegmentSummary>,
}

/// The report of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RunReport {
    /// Whether the task succeeded (the measured objects are at their goal).
    pub success: bool,
    /// Number of re-plans (plans after the first).
    pub replans: usize,
    /// Failures seen, in order.
    pub failures: Vec<FailureRecord>,
    /// Timings.
    pub timings: StageTimings,
    /// Simulated time at the end (s).
    pub simulated_time_s: f64,
    /// Segments executed (across plans).
    pub segments_executed: usize,
    /// The transitions executed, in order.
    pub executed_transitions: Vec<String>,
    /// The states visited, in order (the path through the graph).
    pub visited_states: Vec<String>,
    /// Final object pose errors vs the goal (true poses of the simulation).
    pub final_errors: Vec<ObjectPoseError>,
    /// Estimates made.
    pub estimates: Vec<EstimateSummary>,
    /// Calibration corrections applied.
    pub calibrations: Vec<CalibrationRecord>,
    /// Grasps closed, with their errors.
    pub grasps: Vec<GraspRecord>,
    /// How the segments were executed.
    pub execution: ExecutionSummary,
    /// Where the run stopped, when it did not succeed.
    pub stopped: Option<String>,
    /// Injected faults that never acted (their segment held or closed nothing), as written
    /// on the command line.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults_without_effect: Vec<String>,
}

impl ExecutionSummary {
    /// One line: the executor, its tick times and, on humanoids, balance.
    pub fn summary(&self) -> String {
        let mut s = format!("executed by: {}", self.executor);
        let st = &self.statistics;
        if let Some(t) = &st.tick_time_us {
            s += &format!(
                ", {} ticks (median {:.1} µs, p99 {:.1} µs, max {:.1} µs)",
                t.ticks, t.median, t.p99, t.max
            );
        }
        if let Some(t) = &self.physics_step_us {
            s += &format!(
                "; {} world, dynamics step median {:.1} µs (p99 {:.1} µs)",
                self.world, t.median, t.p99
            );
        } else if !self.world.is_empty() {
            s += &format!("; {} world", self.world);
        }
        if let Some(d) = st.max_foot_drift_m {
            s += &format!("; feet drifted at most {:.3} mm", d * 1e3);
        }
        if let Some(m) = st.min_com_margin_m {
            s += &format!(
                "; centre of mass at least {:.1} mm inside the support polygon",
                m * 1e3
            );
        }
        if st.max_joint_limit_violation > 0.0 {
            s += &format!(
                "; joint limits exceeded by up to {:.2e}",
                st.max_joint_limit_violation
            );
        }
        s
    }
}

impl RunReport {
    /// The CLI exit status: 0 when the task succeeded, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        if self.success {
            0
        } else {
            1
        }
    }

    /// A one-paragraph human summary.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} after {} segment(s), {} re-plan(s), {:.2} s simulated; wall: estimation {:.3} s, planning {:.3} s, execution {:.3} s, total {:.3} s",
            if self.success { "success" } else { "FAILURE" },
            self.segments_executed,
            self.replans,
            self.simulated_time_s,
            self.timings.estimation_s,
            self.timings.planning_s,
            self.timings.execution_s,
            self.timings.total_s,
        );
        for e in &self.final_errors {
            s.push_str(&format!(
                "; {}: {:.4} m, {:.2} deg from goal",
                e.object, e.position_m, e.rotation_deg
            ));
        }
        if let Some(stop) = &self.stopped {
            s.push_str(&format!("; stopped: {stop}"));
        }
        s
    }
}
