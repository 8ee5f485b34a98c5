//! The runtime constraint graph, built once from an [`crate::artifact::Artifact`].
//!
//! Names become typed ids ([`StateId`], [`TransitionId`], [`ControllerId`],
//! [`ConstraintId`], [`GripperId`], [`HandleId`]) at load time; every reference of the artifact is checked then, so
//! lookups afterwards cannot fail. A transition and its controller are found by name in
//! constant time (hash maps name -> id).

mod constraint_graph;
mod error;
mod ids;
pub mod layout;

pub use constraint_graph::{ConstraintGraph, State, Transition};
pub use error::GraphError;
pub use ids::{ConstraintId, ControllerId, GripperId, HandleId, StateId, TransitionId};
