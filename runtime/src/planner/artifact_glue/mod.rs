//! The artifact glue: the planner on a real compiled system. [`PlanGraph`] is the
//! constraint graph as the search walks it, [`SystemContext`] the
//! [`PlanningContext`](crate::planner::PlanningContext) of a model (its configuration
//! space, the artifact's constraints projected by Newton-Raphson, certified collision
//! checking), and [`plan`] / [`plan_artifact`] plan an artifact's problem end to end.
//!
//! Contract: configurations in the model's joint order; constraints are built from the
//! artifact's definitions by [`crate::constraints::from_definition`], supports inset by
//! [`SUPPORT_INSET_M`]; projectors and validators are built on first use per transition or state and
//! kept in a bounded cache, so memory stays bounded on graphs with many states.

mod bounded_cache;
mod context;
mod plan_artifact;
mod plan_graph;

/// How far inside the edges of a support (m) the planner places an object's face centre:
/// execution lands objects up to ~2 cm from where they were planned, and an object whose
/// centre is over the edge falls. At most half the support's inradius
/// ([`ContactPolygon::inset`](crate::constraints::ContactPolygon::inset)).
pub const SUPPORT_INSET_M: f64 = 0.03;
pub use context::SystemContext;
pub use plan_artifact::{
    initial_configuration, plan, plan_artifact, planning_problem, project_onto_nearest_state,
    search_contexts, settle_start, state_of, Settled,
};
pub use plan_graph::{PlanGraph, PlanGraphBuilder, PlanState, PlanTransition};
