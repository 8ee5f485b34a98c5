//! Manipulation planning: Manipulation-RRT on the constraint graph, random shortcut within
//! leaves, time parameterisation, and the [`Plan`] the supervisor executes.
//!
//! The search is written against three small traits — [`ConfigurationSpace`],
//! [`LeafProjector`] and [`SegmentValidator`] (together a [`PlanningContext`]) — and a
//! [`PlanGraph`], so that it runs on the real system or on mock ones. Conventions: SI units,
//! configurations in the model's joint order, quaternions (x, y, z, w), distances in the
//! configuration-space metric, times in seconds.

// Manipulation planner (issue 6).
mod artifact_constraints;
mod bounded_cache;
mod diagnostics;
mod error;
mod leaf_projector;
mod manipulation_path;
mod manipulation_rrt;
#[cfg(test)]
mod mock_world;
mod plan_artifact;
mod plan_graph;
mod plan_output;
mod plan_with_context;
mod polyline;
mod problem;
mod random_shortcut;
mod roadmap;
mod segment_validator;
mod settings;
mod space;
mod system_context;
#[cfg(test)]
mod tests;
mod time_parameterization;
// Collision validation of configurations and paths (issue 5).
mod validation;
mod validation_bounds;
mod validation_continuous;
mod validation_error;

pub use artifact_constraints::constraint_from_definition;
pub use diagnostics::{Diagnostics, PairCount, StopReason, TransitionDiagnostics};
pub use error::PlanFailure;
pub use leaf_projector::LeafProjector;
pub use manipulation_path::{ManipulationPath, PathPiece};
pub use manipulation_rrt::{manipulation_rrt, PlanningContext, SearchResult};
pub use plan_artifact::{
    initial_configuration, plan, plan_artifact, planning_problem, project_onto_nearest_state,
    settle_start, state_of, Settled,
};
pub use plan_graph::{PlanGraph, PlanGraphBuilder, PlanState, PlanTransition};
pub use plan_output::{Plan, PlanSample, PlanSegment, PlanStatistics, PLAN_FORMAT_VERSION};
pub use plan_with_context::{plan_with_context, timed_plan, PlanReport};
pub use polyline::Polyline;
pub use problem::{Goal, PlanningProblem};
pub use random_shortcut::{random_shortcut, ShortcutReport};
pub use segment_validator::{CollisionPair, PolylineValidity, SegmentValidator, SegmentValidity};
pub use settings::PlannerSettings;
pub use space::ConfigurationSpace;
pub use system_context::SystemContext;
pub use time_parameterization::{time_parameterize, TimedPath, TimingLimits};
pub use validation::ConfigurationValidator;
pub use validation_bounds::{joint_speeds, JointSpeed, MotionBounds};
pub use validation_continuous::{
    ConfigurationPath, ContinuousOptions, ContinuousValidator, PathFailure, PathFailureKind,
    PathValidation, PolylinePath, StraightPath,
};
pub use validation_error::ValidationError;
