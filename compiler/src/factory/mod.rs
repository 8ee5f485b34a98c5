//! The constraint-graph factory: grasp-vector enumeration, rules, waypoints, constraint
//! sets, with HPP's names and structure (hpp-manipulation / hpp-python
//! `ConstraintGraphFactory`).
//!
//! Pipeline: [`enumerate_grasps`] walks the grasp vectors reachable from `free` one grasp
//! at a time through vectors the rules allow ([`RuleSet`]), then `build_graph` makes the
//! states (grasp states and waypoint states), transitions (loops, grasp/release waypoint
//! transitions with their sub-transitions, level-set transitions) and their numerical
//! constraints ([`ConstraintTable`]).
//!
//! Conventions: grippers, handles and objects are numbered in [`crate::ir::TaskIr`] order
//! ([`GripperId`], [`HandleId`], [`ObjectId`]); a grasp vector gives, per gripper, the handle
//! it holds or [`NO_HANDLE`]. Every name is built once into a [`NameArena`]; states and
//! transitions hold ids and ranges into shared pools, never their own heap data.
//!
//! Differences from HPP, on purpose: rule patterns are full-match regular expressions
//! (HPP's Python uses prefix matching), and a grasp vector the rules allow but that can only
//! be reached through refused vectors is left out (HPP keeps it as an isolated state).

mod build;
mod constraints;
mod enumerate;
mod error;
#[cfg(feature = "test-support")]
pub mod fixtures;
mod graph;
mod ids;
mod names;
mod rules;

#[cfg(feature = "test-support")]
pub use build::build_graph;
pub(crate) use build::build_graph_pruned;
pub use constraints::{ConstraintTable, FactoryConstraint};
pub use enumerate::{enumerate_grasps, GraspEdge, GraspEnumeration};
pub use error::FactoryError;
pub use graph::{Graph, GraspState, PoolRange, State, StateKind, Transition};
pub use ids::{
    ConstraintId, GripperId, HandleId, NameId, ObjectId, StateId, TransitionId, NO_HANDLE,
};
pub use names::NameArena;
pub use rules::{RuleSet, Verdict};
