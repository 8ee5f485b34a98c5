//! [`PlannerPort`]: the manipulation planner as the supervisor sees it.
//!
//! Conventions: configurations in the model's joint order; the start state is a state
//! name of the constraint graph; `attempt` counts planning requests of the run (0 first),
//! so a planner can derive a fresh seed for each re-plan.

use crate::math::Se3;
use crate::planner::Plan;

/// A planning request.
#[derive(Clone, Copy, Debug)]
pub struct PlanRequest<'a> {
    /// Start configuration (on the start state's constraints).
    pub q_start: &'a [f64],
    /// Start state.
    pub start_state: &'a str,
    /// Request number in the run (0 first).
    pub attempt: usize,
}

/// Why planning failed, in the planner's words (for the run report).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanningFailure {
    /// The planner's message.
    pub reason: String,
}

/// A manipulation planner.
pub trait PlannerPort {
    /// Plans from the request's start to the problem's goal.
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanningFailure>;
    /// Corrects the model's placement of gripper `gripper` (`X_WG := X_WG · correction`)
    /// for all later plans.
    fn apply_calibration(&mut self, gripper: &str, correction: &Se3);
}
