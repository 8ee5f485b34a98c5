//! [`ExecError`]: what can go wrong while setting up or running an execution.
//!
//! Conventions: lengths in metres, angles in radians, times in seconds; every variant names
//! the item concerned so the message stands on its own.

use std::path::PathBuf;

/// Errors of the execution layer (simulation set-up, fault parsing, supervision, outputs).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExecError {
    /// An `--inject` fault string could not be parsed.
    #[error("cannot parse fault `{text}`: {reason} (expected one of calibration:<m>, noise:<m>, bias:<m>, slip:<segment>, miss-grasp:<segment>)")]
    FaultSyntax {
        /// The string given.
        text: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A calibration names a gripper the artifact does not have.
    #[error("no gripper `{gripper}` in the artifact to calibrate")]
    UnknownGripper {
        /// The gripper's name.
        gripper: String,
    },
    /// The model rebuilt with a gripper's calibration correction does not build.
    #[error(
        "the model corrected for the calibration of gripper `{gripper}` does not build: {source}"
    )]
    CalibratedModel {
        /// The gripper's name.
        gripper: String,
        /// Why the model does not build.
        source: Box<crate::artifact::ArtifactError>,
    },
    /// A frame the scene needs is not in the kinematic model.
    #[error("frame `{frame}` (needed by {needed_by}) is not in the kinematic model")]
    UnknownFrame {
        /// The qualified frame name.
        frame: String,
        /// Which scene item needs it.
        needed_by: String,
    },
    /// A body of the scene is not a free-flyer where one is required.
    #[error("body `{body}` must have a free-flyer root joint to be {role}")]
    NotFreeFlyer {
        /// The body name.
        body: String,
        /// `"an object"`, `"an estimated environment"`.
        role: &'static str,
    },
    /// A configuration has the wrong number of coordinates.
    #[error("{what} has {got} coordinates, expected {expected}")]
    DimensionMismatch {
        /// What was given.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length.
        expected: usize,
    },
    /// A contact polygon is degenerate (see [`crate::geometry::ConvexPolygon::new`]).
    #[error("contact polygon `{contact}` is degenerate: {reason}")]
    DegeneratePolygon {
        /// The contact name.
        contact: String,
        /// Why.
        reason: &'static str,
    },
    /// A controller of the artifact cannot be built or run.
    #[error("controller `{controller}`: {source}")]
    Control {
        /// Controller name.
        controller: String,
        /// The control layer's error.
        #[source]
        source: crate::control::ControlError,
    },
    /// A controller named by a plan segment does not exist.
    #[error("no controller `{controller}` for segment {segment}")]
    UnknownController {
        /// Controller name.
        controller: String,
        /// Segment index in the plan.
        segment: usize,
    },
    /// A state named by a plan or estimate does not exist.
    #[error("no state `{state}` in the constraint graph")]
    UnknownState {
        /// State name.
        state: String,
    },
    /// The estimator found no state of the graph matching the measured world.
    #[error("no state of the graph matches the measured world: {reason}")]
    NoMatchingState {
        /// Why (which object is neither held nor resting).
        reason: String,
    },
    /// The scene's grippers or handles are not the graph's, in its order.
    #[error("the scene's {what} ({scene}) are not the constraint graph's ({graph})")]
    GraphMismatch {
        /// `grippers` or `handles`.
        what: &'static str,
        /// The scene's names, in order.
        scene: String,
        /// The graph's names, in order.
        graph: String,
    },
    /// The artifact's graph does not resolve.
    #[error("the artifact's constraint graph is invalid: {source}")]
    Graph {
        /// The cause.
        #[source]
        source: crate::graph::GraphError,
    },
    /// The artifact's problem (initial configuration) is invalid.
    #[error("the artifact's problem is invalid: {source}")]
    Problem {
        /// The cause.
        #[source]
        source: Box<crate::planner::PlanFailure>,
    },
    /// An object has a moving part: the physical world simulates rigid objects only.
    #[error("object `{object}` has a moving part (geometry `{geometry}`): the physical world simulates rigid objects only (use `--world kinematic`)")]
    ArticulatedObject {
        /// The object.
        object: String,
        /// A geometry that its root joint does not carry.
        geometry: String,
    },
    /// The collision geometry of the physical world could not be built.
    #[error("cannot build the physical world's geometry: {source}")]
    Geometry {
        /// The cause.
        #[source]
        source: crate::geometry::GeometryError,
    },
    /// An output file could not be written.
    #[error("cannot write `{path}`: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A tick reported a task the trajectory CSV has no column for.
    #[error("`{path}` has no column for task `{task}` (its columns are the tasks of the artifact's controllers)")]
    UnknownTask {
        /// The file.
        path: PathBuf,
        /// The task.
        task: String,
    },
    /// The MCAP writer failed.
    #[error("cannot write MCAP log `{path}`: {message}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The mcap crate's message.
        message: String,
    },
    /// The live view's server could not start.
    #[error("cannot serve the run live on 127.0.0.1:{port}: {source} (another run or program may hold the port: give another with --live-port, or 0 for any free one)")]
    Live {
        /// The port asked for.
        port: u16,
        /// The SDK's error.
        #[source]
        source: foxglove::FoxgloveError,
    },
    /// JSON serialisation failed.
    #[error("cannot serialise {what} to JSON: {source}")]
    Json {
        /// What was serialised.
        what: &'static str,
        /// The cause.
        #[source]
        source: serde_json::Error,
    },
}
