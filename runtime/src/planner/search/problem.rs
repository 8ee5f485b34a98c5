//! [`PlanningProblem`]: where planning starts and what it must reach.
//!
//! Conventions: configurations of length `nq` in the model's joint order (rad, m,
//! quaternions x y z w); `locked` goal coordinates are indices into q.

use crate::graph::StateId;

/// What planning must reach.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// One full configuration, lying in `state`.
    Configuration {
        /// The goal configuration.
        q: Vec<f64>,
        /// Its state.
        state: StateId,
    },
    /// Any configuration of `state` whose listed coordinates have the given values (object
    /// poses, robot posture): goal configurations are sampled by projection.
    Partial {
        /// The goal state.
        state: StateId,
        /// `(index in q, value)` of the coordinates that are given (kept by the projection).
        values: Vec<(usize, f64)>,
        /// `(index in q, value)` of coordinates that start at a value instead of a random
        /// one (e.g. the environment at its initial pose); the projection may move them.
        guesses: Vec<(usize, f64)>,
        /// When no projection keeps the given values exactly (a posture a hair off balance, an
        /// object pose given in the world above an estimated table), the largest deviation of
        /// a given coordinate (m or rad) a projection that starts from them may make; 0 keeps
        /// them exact.
        tolerance: f64,
        /// The goal gives no coordinate of any object: their poses are free (an assembly
        /// put down anywhere, the robots back to a posture). Goal configurations sampled
        /// beforehand then lie on leaves the search's trees almost never share, so the
        /// search first walks a state sequence and makes its goal configuration on the leaf
        /// the walk reaches ([`crate::planner::PlannerSettings::sequence_walk`]).
        frees_objects: bool,
    },
}

impl Goal {
    /// The goal's graph state.
    pub fn state(&self) -> StateId {
        match self {
            Goal::Configuration { state, .. } | Goal::Partial { state, .. } => *state,
        }
    }
}

/// A manipulation planning problem on a [`crate::planner::PlanGraph`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanningProblem {
    /// The initial configuration.
    pub q_init: Vec<f64>,
    /// Its state.
    pub init_state: StateId,
    /// The goal.
    pub goal: Goal,
    /// Groups of states of which any plan passes through one at least: for each object the
    /// goal puts elsewhere than it starts, the states that hold it. They make the shortest
    /// state sequence reported with a plan one that could solve the problem (the goal's
    /// state is often the initial one).
    pub must_visit: Vec<Vec<StateId>>,
}
