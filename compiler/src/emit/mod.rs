//! Back end: the compile pipeline driver and the writers of its results.
//!
//! [`compile`] runs `factory` and `controllers` on a validated task and returns a
//! [`Compiled`] (graph, controllers, [`CompileSummary`]); [`to_artifact`] turns it into the
//! runtime's [`agimus_runtime::artifact::Artifact`] (URDF files read and embedded as text,
//! their sha256 recorded), [`artifact_json`] serialises it (pretty JSON, deterministic:
//! same input, same bytes), [`write_artifact`] writes the artifact (and optionally the
//! graph as DOT and SVG) into a directory; [`to_dot`] and [`to_svg`] draw the graph
//! (grasp states as ellipses, waypoint states as hexagons; the SVG is laid out in-process,
//! see [`layout`]).

mod artifact;
mod compile;
mod dot;
mod error;
pub mod layout;
mod summary;
mod svg;

pub use artifact::{
    artifact_json, controller_def_of, to_artifact, write_artifact, EmitOptions, WrittenFiles,
};
#[cfg(feature = "test-support")]
pub use compile::compile_ir;
pub(crate) use compile::compile_task;
pub use compile::{compile, state_name_of, CompileOptions, Compiled};
pub use dot::to_dot;
pub use error::{CompileError, EmitError};
pub use summary::{CompileSummary, RuleSummary};
pub use svg::to_svg;
