//! # agimus-runtime
//!
//! The runtime side of agimus: it defines the compiled-artifact format it loads, builds the
//! system's robot model, and does the numerics (Lie groups, kinematics, constraints,
//! projection), the planning, the hierarchical control and the execution.
//!
//! Layers, bottom to top (each only uses the ones before it):
//! `math` -> `model` -> `geometry` -> `constraints` -> `solver` -> `artifact` / `graph` ->
//! `planner` -> `control` -> `exec`; `files` (bounded reads, atomic writes, directory
//! locks), `stop` (a shared stop request), `suggest` (the closest known names to a
//! misspelt one, for every "did you mean") and [`error_chain()`] (an error with its causes,
//! as one line) serve them all.
//!
//! Conventions, stated once for the whole crate: SI units (m, rad, s, kg, N), angles in
//! radians, quaternions stored as (x, y, z, w), frames named `<owner>/<name>`, placements
//! written `X_AB` (pose of frame B in frame A, mapping B coordinates to A coordinates).

#![warn(missing_docs)]

pub mod artifact;
pub mod constraints;
pub mod control;
mod error_chain;
pub mod exec;
pub mod files;
pub mod geometry;
pub mod graph;
mod ids;
pub mod math;
pub mod model;
pub mod planner;
pub mod solver;
pub mod stop;
pub mod suggest;

pub use error_chain::error_chain;
