//! Manipulation planning: Manipulation-RRT on the constraint graph (after a walk along a
//! shortest state sequence for goals that leave the objects free; its extensions on one
//! thread per planning context), detours cut and random shortcut within leaves, time
//! parameterisation, and the [`Plan`] the supervisor executes.
//!
//! The search is written against three small traits — [`ConfigurationSpace`],
//! [`LeafProjector`] and [`SegmentValidator`] (together a [`PlanningContext`]) — and a
//! [`PlanGraph`], so that it runs on the real system or on mock ones. Conventions: SI units,
//! configurations in the model's joint order, quaternions (x, y, z, w), distances in the
//! configuration-space metric, times in seconds.
//!
//! Layout: [`search`] (the algorithms and the traits they need), [`validation`] (collision
//! checking of configurations and paths), [`timing`] (time parameterisation),
//! [`artifact_glue`] (the traits implemented on an artifact's system); here, the pipeline
//! that chains them ([`plan_with_context`]), its settings, failures and the [`Plan`] it
//! writes.
//!
//! "System" means one thing in this crate: the robots, objects and environment of a task
//! composed into one model ([`crate::model::SystemDescription`]). [`SystemContext`] is the
//! planning context on that system (as opposed to a mock one); a *linear* system is called
//! a least-squares problem here.

pub mod artifact_glue;
mod error;
#[cfg(test)]
mod mock_world;
mod plan_output;
mod plan_with_context;
pub mod search;
mod settings;
#[cfg(test)]
mod tests;
pub mod timing;
pub mod validation;

pub use artifact_glue::*;
pub use error::PlanFailure;
pub use plan_output::{Plan, PlanSample, PlanSegment, PlanStatistics, PLAN_FORMAT_VERSION};
pub use plan_with_context::{plan_with_context, plan_with_contexts, timed_plan, PlanReport};
pub use search::*;
pub use settings::{PlannerSettings, AUTO_SEQUENCE_WALK};
pub use timing::*;
pub use validation::*;
