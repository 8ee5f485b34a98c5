//! [`ExecObserver`]: callbacks the supervisor calls as a run progresses, for progress bars
//! (the CLI), logs and output writers; the library itself never prints.
//!
//! Conventions: times are simulated seconds since the start of the run; slices are valid
//! only during the call (copy what you keep); every method has an empty default.

use super::{ControlStatus, Estimate, FailureRecord, RunReport, Stage, WorldEvent};
use crate::math::Se3;
use crate::planner::{Plan, PlanSegment};

/// One control tick, as observers see it.
#[derive(Clone, Copy, Debug)]
pub struct TickRecord<'a> {
    /// Simulated time (s).
    pub t_s: f64,
    /// Executed-segment index.
    pub segment: usize,
    /// Active controller.
    pub controller: &'a str,
    /// True configuration of the simulated world.
    pub q: &'a [f64],
    /// Task errors of the active controller.
    pub task_errors: &'a [f64],
    /// Per task, the norms of its error rows in m and in rad
    /// ([`crate::control::ErrorUnit::ALL`] order; NaN: the task has no row of the unit).
    pub task_errors_by_unit: &'a [[f64; 2]],
    /// Task names of the active controller.
    pub task_names: &'a [String],
    /// True object poses, scene order.
    pub objects: &'a [Se3],
    /// Names of the objects.
    pub object_names: &'a [String],
    /// Grip forces (N).
    pub forces: &'a [f64],
}

/// Observer of a supervised run.
#[allow(unused_variables)]
pub trait ExecObserver {
    /// A stage starts (attempt = planning request number).
    fn on_stage(&mut self, stage: Stage, attempt: usize) {}
    /// An estimate was made.
    fn on_estimate(&mut self, estimate: &Estimate) {}
    /// A plan was made.
    fn on_plan(&mut self, plan: &Plan, attempt: usize) {}
    /// The goal poses `X_WO` of the objects the task places, by object name (before
    /// execution).
    fn on_goal(&mut self, goals: &[(String, Se3)]) {}
    /// A segment starts.
    fn on_segment_start(&mut self, index: usize, segment: &PlanSegment, task_names: &[String]) {}
    /// A control tick (every control period).
    fn on_tick(&mut self, tick: &TickRecord<'_>) {}
    /// A segment ended with this status.
    fn on_segment_end(&mut self, index: usize, segment: &PlanSegment, status: &ControlStatus) {}
    /// Something happened in the world.
    fn on_world_event(&mut self, event: &WorldEvent) {}
    /// A failure was seen.
    fn on_failure(&mut self, failure: &FailureRecord) {}
    /// The run is over.
    fn on_finish(&mut self, report: &RunReport) {}
}

/// An observer that ignores everything.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl ExecObserver for NoObserver {}

/// Forwards every call to two observers.
pub struct Fanout<'a> {
    /// First.
    pub first: &'a mut dyn ExecObserver,
    /// Second.
    pub second: &'a mut dyn ExecObserver,
}

impl ExecObserver for Fanout<'_> {
    fn on_stage(&mut self, stage: Stage, attempt: usize) {
        self.first.on_stage(stage, attempt);
        self.second.on_stage(stage, attempt);
    }
    fn on_estimate(&mut self, estimate: &Estimate) {
        self.first.on_estimate(estimate);
        self.second.on_estimate(estimate);
    }
    fn on_plan(&mut self, plan: &Plan, attempt: usize) {
        self.first.on_plan(plan, attempt);
        self.second.on_plan(plan, attempt);
    }
    fn on_goal(&mut self, goals: &[(String, Se3)]) {
        self.first.on_goal(goals);
        self.second.on_goal(goals);
    }
    fn on_segment_start(&mut self, index: usize, segment: &PlanSegment, task_names: &[String]) {
        self.first.on_segment_start(index, segment, task_names);
        self.second.on_segment_start(index, segment, task_names);
    }
    fn on_tick(&mut self, tick: &TickRecord<'_>) {
        self.first.on_tick(tick);
        self.second.on_tick(tick);
    }
    fn on_segment_end(&mut self, index: usize, segment: &PlanSegment, status: &ControlStatus) {
        self.first.on_segment_end(index, segment, status);
        self.second.on_segment_end(index, segment, status);
    }
    fn on_world_event(&mut self, event: &WorldEvent) {
        self.first.on_world_event(event);
        self.second.on_world_event(event);
    }
    fn on_failure(&mut self, failure: &FailureRecord) {
        self.first.on_failure(failure);
        self.second.on_failure(failure);
    }
    fn on_finish(&mut self, report: &RunReport) {
        self.first.on_finish(report);
        self.second.on_finish(report);
    }
}
