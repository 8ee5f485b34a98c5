//! The search: Manipulation-RRT over the constraint graph (and, first, a walk along a
//! shortest state sequence when the goal leaves the objects free), written against three traits
//! ([`ConfigurationSpace`], [`LeafProjector`], [`SegmentValidator`]; together a
//! [`PlanningContext`]) so that it runs on the real system or on a mock one, and what
//! shortens its path afterwards (detours through other states cut, then the random
//! shortcut within leaves).
//!
//! Contract: configurations have length `nq` in the model's joint order, tangent vectors length
//! `nv`; distances are in the configuration-space metric; every random choice comes from the seeded
//! generator the caller passes, so a search is a function of its seed, on any number of threads. A
//! [`ManipulationPath`] is a sequence of pieces, each inside one transition's leaf (right-hand side
//! fixed by the piece's first configuration); consecutive pieces share their end configuration.
//! Roadmap node 0 is the initial configuration.

mod detours;
mod diagnostics;
mod extension;
mod leaf_projector;
mod manipulation_path;
mod manipulation_rrt;
mod polyline;
mod problem;
mod random_shortcut;
mod roadmap;
mod segment_validator;
mod space;

#[cfg(test)]
pub(crate) use detours::state_sequences;
pub use detours::{remove_detours, DetourReport};
pub use diagnostics::{Diagnostics, PairCount, SearchStage, StopReason, TransitionDiagnostics};
pub use leaf_projector::LeafProjector;
pub use manipulation_path::{ManipulationPath, PathPiece};
pub use manipulation_rrt::{manipulation_rrt, PlanningContext, SearchResult};
pub use polyline::Polyline;
pub use problem::{Goal, PlanningProblem};
pub use random_shortcut::{random_shortcut, ShortcutReport};
pub use segment_validator::{CollisionPair, PolylineValidity, SegmentValidator, SegmentValidity};
pub use space::ConfigurationSpace;
