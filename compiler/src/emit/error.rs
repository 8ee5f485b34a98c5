//! [`CompileError`] and [`EmitError`].

use std::path::PathBuf;

use crate::factory::FactoryError;

/// Errors of [`super::compile`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CompileError {
    /// The graph factory refused the task.
    #[error(transparent)]
    Factory(#[from] FactoryError),
    /// The initial or goal grasps name a gripper that does not exist.
    #[error("{which} grasps: unknown gripper `{gripper}`")]
    UnknownProblemGripper {
        /// `"initial"` or `"goal"`.
        which: &'static str,
        /// The name.
        gripper: String,
    },
    /// The initial or goal grasps name a handle that does not exist.
    #[error("{which} grasps: unknown handle `{handle}` (held by `{gripper}`)")]
    UnknownProblemHandle {
        /// `"initial"` or `"goal"`.
        which: &'static str,
        /// Gripper.
        gripper: String,
        /// The name.
        handle: String,
    },
    /// The initial or goal state is not in the graph.
    #[error("{which} state `{state}` is not in the graph: {reason}")]
    ProblemStateAbsent {
        /// `"initial"` or `"goal"`.
        which: &'static str,
        /// The state's name.
        state: String,
        /// Why (see [`crate::explain`]).
        reason: String,
    },
}

/// Errors of writing an artifact.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EmitError {
    /// A model file could not be read for embedding.
    #[error("cannot read the URDF of body `{body}` at {path}: {source}")]
    ReadModel {
        /// Body.
        body: String,
        /// File.
        path: PathBuf,
        /// Cause.
        source: agimus_runtime::files::ReadError,
    },
    /// An output file could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// Serialisation failed (not expected for well-formed values; non-finite numbers).
    #[error("cannot serialise the artifact: {source}")]
    Json {
        /// Cause.
        source: serde_json::Error,
    },
}
