//! The compiled artifact: what `agimus compile` writes and the runtime loads.
//!
//! The runtime owns this format (like an instruction set owned by the machine that runs
//! it); the compiler targets it. One artifact is one JSON document ([`Artifact`]) holding the
//! system description (URDF/SRDF texts embedded, each with its sha256 checked on load), the
//! grippers, handles and contact surfaces, the named numerical constraints, the constraint
//! graph (states, transitions) and one controller (stack of tasks) per executable
//! transition.
//!
//! Conventions: SI units (m, s, N), angles in radians, quaternions (x, y, z, w), frames by
//! qualified name `<body>/<frame>`, placements `X_LF` = frame F in its link L, polygons in
//! their link frame. Everything refers to everything else by name; [`crate::graph`] turns
//! the names into typed ids once, at load time.
//!
//! Versioning: [`FORMAT_VERSION`] is bumped whenever a field changes meaning or a required
//! field is added; [`load_artifact`] refuses any other version.

pub mod base64;
mod constraint;
mod controller;
mod document;
mod embedded_mesh;
mod error;
mod graph_def;
mod load;
mod problem;
mod pruning;
mod scene;
mod setup;

pub use constraint::{ConstraintDef, ConstraintKind};
pub use controller::{ControllerDef, EndCondition, Reference, StepKind, TaskDef, TaskKind};
pub use document::{Artifact, ConvexParts, ModelHash, FORMAT_VERSION};
pub use embedded_mesh::{build_model, mesh_store, MeshDef};
pub use error::ArtifactError;
pub use graph_def::{
    LevelSetDef, StateDef, TransitionDef, TransitionKind, WaypointDef, WaypointKind,
};
pub use load::{artifact_from_json, load_artifact, model_hashes, sha256_bytes_hex, sha256_hex};
pub use problem::{ConfigurationDef, ProblemDef, RuleStatistics, RuleVerdictCount};
pub use pruning::{Feasibility, PruningReport, StateFeasibility};
pub use scene::{ContactDef, GripperDef, HandleDef, ObjectDef, ObjectPhysics};
pub use setup::{JointBoundsDef, LockedJointDef, PlannerDef};
