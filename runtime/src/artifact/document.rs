//! [`Artifact`]: the root of the compiled-artifact document.

use serde::{Deserialize, Serialize};

use super::{
    ConstraintDef, ContactDef, ControllerDef, GripperDef, HandleDef, JointBoundsDef,
    LockedJointDef, MeshDef, ObjectDef, PlannerDef, ProblemDef, RuleStatistics, StateDef,
    TransitionDef,
};
use crate::model::SystemDescription;

/// Version of the artifact format written by this crate's compiler and read by this runtime.
pub const FORMAT_VERSION: u32 = 1;

/// The sha256 of one embedded model text (URDF or SRDF), checked by
/// [`super::load_artifact`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelHash {
    /// Body name.
    pub body: String,
    /// `"urdf"` or `"srdf"`.
    pub file: String,
    /// Lower-case hex sha256 of the embedded text (UTF-8 bytes).
    pub sha256: String,
}

/// Convex decompositions by key (a hash of the mesh and the parameters): the parts, each
/// the vertices of one convex polyhedron in its geometry's shape frame (m).
pub type ConvexParts = std::collections::BTreeMap<String, Vec<Vec<[f64; 3]>>>;

/// A compiled task: system, constraints, constraint graph, controllers and problem.
///
/// Lists are in a deterministic order (declaration order of the task file for the scene,
/// creation order of the factory for the graph), so that the same input gives a
/// byte-identical document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Artifact {
    /// Must equal [`FORMAT_VERSION`].
    pub format_version: u32,
    /// Task name.
    pub name: String,
    /// The bodies, with their URDF embedded as [`crate::model::UrdfSource::Text`] and their
    /// SRDF text, so the artifact is self-contained (with [`Artifact::meshes`]; build the
    /// model with [`super::build_model`]).
    pub system: SystemDescription,
    /// sha256 of every embedded model text, in body order (URDF then SRDF).
    pub model_hashes: Vec<ModelHash>,
    /// The collision mesh files the URDFs use, embedded (each with its sha256).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<MeshDef>,
    /// Convex decompositions computed at compile time, by the key of their mesh and
    /// parameters (see `crate::geometry::GeometryModel::build_with_parts`): each part is
    /// the vertices of a convex polyhedron in its geometry's shape frame (m).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub convex_parts: ConvexParts,
    /// Joints locked at a value (in every state and transition).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub locked_joints: Vec<LockedJointDef>,
    /// Joint bounds replacing the URDF limits.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joint_bounds: Vec<JointBoundsDef>,
    /// Planner settings the task sets.
    #[serde(default, skip_serializing_if = "PlannerDef::is_empty")]
    pub planner: PlannerDef,
    /// Grippers, in task declaration order (the order of grasp vectors).
    pub grippers: Vec<GripperDef>,
    /// Handles, objects in declaration order, each object's handles in order.
    pub handles: Vec<HandleDef>,
    /// Objects.
    pub objects: Vec<ObjectDef>,
    /// Contact surfaces of objects and of the environment.
    pub contacts: Vec<ContactDef>,
    /// Named numerical constraints (states and transitions refer to them by name).
    pub constraints: Vec<ConstraintDef>,
    /// States of the constraint graph (grasp states, then waypoint states as created).
    pub states: Vec<StateDef>,
    /// Transitions of the constraint graph.
    pub transitions: Vec<TransitionDef>,
    /// Controllers, named after the transitions they execute.
    pub controllers: Vec<ControllerDef>,
    /// Initial configuration and goal.
    pub problem: ProblemDef,
    /// What the rules removed.
    pub rule_statistics: RuleStatistics,
    /// What automatic pruning tried and removed (`agimus compile --prune auto`), if it ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pruning: Option<super::PruningReport>,
}
