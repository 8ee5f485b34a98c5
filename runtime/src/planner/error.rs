//! [`PlanFailure`]: why [`super::plan`] returned no plan.

use super::Diagnostics;

/// Errors of planning.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanFailure {
    /// The search ended without a path; the diagnostics say what was tried.
    #[error("no plan found ({reason}); {failing} transitions never succeeded", reason = diagnostics.stop_reason.map_or_else(|| "stopped".to_owned(), |r| r.to_string()), failing = diagnostics.failing_transitions().count())]
    NotFound {
        /// The planner's report.
        diagnostics: Box<Diagnostics>,
    },
    /// A configuration has the wrong size.
    #[error("the {what} configuration has {found} coordinates, the model has nq = {expected}")]
    ConfigurationLength {
        /// `"initial"` or `"goal"`.
        what: &'static str,
        /// The model's nq.
        expected: usize,
        /// The given size.
        found: usize,
    },
    /// A configuration lies in no state of the graph.
    #[error("the {what} configuration satisfies the constraints of no state of the graph")]
    NoState {
        /// `"initial"` or `"goal"`.
        what: &'static str,
    },
    /// A configuration is in collision.
    #[error("the {what} configuration is in collision{}", pair.as_ref().map(|(a, b)| format!(" ({a} / {b})")).unwrap_or_default())]
    InCollision {
        /// `"initial"` or `"goal"`.
        what: &'static str,
        /// The colliding geometries, when known.
        pair: Option<(String, String)>,
    },
    /// The goal names an unknown state.
    #[error("the goal state `{name}` is not in the graph")]
    UnknownState {
        /// The name.
        name: String,
    },
    /// The initial configuration cannot be projected onto the problem's initial state.
    #[error("the initial configuration cannot be projected onto the initial state `{state}` (its objects could not be put in the grippers that hold them): give initial poses of the held objects near their grippers")]
    InitialStateUnreachable {
        /// The state's name.
        state: String,
    },
    /// The problem names an unknown joint or body.
    #[error("the problem names `{name}`, which is no joint or free-flyer body of the model")]
    UnknownJoint {
        /// The name.
        name: String,
    },
    /// The constraints of the artifact could not be built.
    #[error("cannot build the constraints of the graph")]
    Constraints {
        /// The underlying error.
        #[source]
        source: crate::constraints::ConstraintError,
    },
    /// A projector could not be set up.
    #[error("cannot set up the projectors")]
    Solver {
        /// The underlying error.
        #[source]
        source: crate::solver::SolverError,
    },
    /// The collision geometry could not be built.
    #[error("cannot build the collision geometry")]
    Geometry {
        /// The underlying error.
        #[source]
        source: crate::geometry::GeometryError,
    },
    /// Continuous collision checking could not be set up.
    #[error("cannot set up path validation")]
    Validation {
        /// The underlying error.
        #[source]
        source: super::ValidationError,
    },
    /// Configurations cannot be sampled (a translation without bounds).
    #[error("cannot sample configurations")]
    Sampling {
        /// The underlying error.
        #[source]
        source: crate::model::ModelError,
    },
    /// The problem's configurations cannot be built.
    #[error("cannot build the problem's configurations")]
    Problem {
        /// The underlying error.
        #[source]
        source: crate::model::NamedConfigurationError,
    },
}
