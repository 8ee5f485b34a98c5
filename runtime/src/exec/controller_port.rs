//! [`ControllerPort`]: the controller executing one plan segment, tick by tick.
//!
//! The supervisor calls [`ControllerPort::begin_plan`] before the first segment of every plan
//! (the robot stands still after estimation and planning), starts the controller of each
//! segment with [`ControllerPort::begin`] (found by the segment's controller name, which is
//! its transition name), then calls [`ControllerPort::step`] every control period with the
//! encoders, the gripper force sensors and, at the camera rate, a camera frame; the
//! controller returns the joint velocity, the gripper commands, its task errors and whether
//! it is done (its end conditions hold: error under threshold at the end of the path, contact
//! made, contact broken) or failed (a time-out).
//!
//! Conventions: velocities in the tangent space (nv), SI units, `t_s` is the time since the
//! segment started (s), task errors in each task's units (m and rad mixed, N for force
//! tasks), one finite error per task.

use nalgebra::DVector;

use super::{CameraFrame, ExecError, ExecutorStatistics, GripperCommand};
use crate::math::Se3;
use crate::planner::PlanSegment;

/// What the controller reads at one tick.
#[derive(Clone, Copy, Debug)]
pub struct ControlInput<'a> {
    /// Time since the segment started (s).
    pub t_s: f64,
    /// The encoders: the robots' coordinates are meaningful; the controller keeps its own
    /// belief of the objects and fixtures.
    pub q: &'a [f64],
    /// Grip forces (N), scene gripper order.
    pub forces: &'a [f64],
    /// A camera frame, at the ticks one arrives.
    pub camera: Option<&'a CameraFrame>,
}

/// What the controller writes at one tick.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlOutput {
    /// Joint velocity (nv).
    pub v: DVector<f64>,
    /// One command per gripper, scene order.
    pub grippers: Vec<GripperCommand>,
    /// One error norm per task, [`ControllerPort::task_names`] order.
    pub task_errors: Vec<f64>,
    /// Per task, the norms of its rows in m and in rad (NaN: no row of the unit).
    pub task_errors_by_unit: Vec<[f64; 2]>,
    /// Where along the segment's reference the controller is (s since the segment start).
    pub path_time_s: f64,
}

impl ControlOutput {
    /// Zeroed output for `nv` velocities and `grippers` grippers.
    pub fn new(nv: usize, grippers: usize) -> ControlOutput {
        ControlOutput {
            v: DVector::zeros(nv),
            grippers: vec![GripperCommand::Hold; grippers],
            task_errors: Vec::new(),
            task_errors_by_unit: Vec::new(),
            path_time_s: 0.0,
        }
    }
}

/// The controller's verdict after a tick.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlStatus {
    /// Still running.
    Running,
    /// Its end conditions hold: the segment is done.
    Done,
    /// It cannot finish (time-out of an end condition); the reason is for the report.
    Failed {
        /// What did not happen.
        reason: String,
    },
}

/// A controller for the segments of a plan.
pub trait ControllerPort {
    /// What executes the segments (for the run report).
    fn name(&self) -> &str;
    /// A new plan starts: forget what the last segments left (velocity, held objects).
    fn begin_plan(&mut self);
    /// Starts executing `segment` (executed-segment `index`) from believed configuration `q`.
    fn begin(&mut self, index: usize, segment: &PlanSegment, q: &[f64]) -> Result<(), ExecError>;
    /// The names of the tasks of the current segment's controller.
    fn task_names(&self) -> &[String];
    /// One control period.
    fn step(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) -> ControlStatus;
    /// Corrects the model's placement of gripper `gripper` (`X_WG := X_WG · correction`);
    /// an error leaves the controller as it was.
    fn apply_calibration(&mut self, gripper: &str, correction: &Se3) -> Result<(), ExecError>;
    /// What the executor measured over the run so far (tick times, balance, limits).
    fn statistics(&self) -> ExecutorStatistics;
}
