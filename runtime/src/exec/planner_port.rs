//! [`PlannerPort`]: the manipulation planner as the supervisor sees it.
//!
//! Conventions: configurations in the model's joint order; the start state is a state
//! name of the constraint graph; `attempt` counts planning requests of the run (0 first),
//! so a planner can derive a fresh seed for each re-plan.

use super::ExecError;
use crate::math::Se3;
use crate::planner::{Plan, PlanFailure};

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

/// Why planning failed (for the run report), with the planner's error as its cause.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanningFailure {
    /// The request's start state is not a state of the graph.
    #[error("unknown start state `{state}`")]
    UnknownStartState {
        /// The name asked for.
        state: String,
    },
    /// The system planner failed (set-up, problem or search).
    #[error(transparent)]
    Planner(#[from] PlanFailure),
    /// Another planner's error (a planner outside `crate::planner`, a test double).
    #[error(transparent)]
    Other(Box<dyn std::error::Error + Send + Sync>),
}

/// A manipulation planner.
pub trait PlannerPort {
    /// Plans from the request's start to the problem's goal.
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanningFailure>;
    /// Corrects the model's placement of gripper `gripper` (`X_WG := X_WG · correction`)
    /// for all later plans; an error leaves the planner as it was.
    fn apply_calibration(&mut self, gripper: &str, correction: &Se3) -> Result<(), ExecError>;
}
