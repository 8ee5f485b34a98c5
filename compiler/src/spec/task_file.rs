//! The task file, version 1, as written: plain `serde` + `schemars` types.
//!
//! These types mirror the YAML one to one (unknown keys are errors); they hold names as
//! written (unqualified) and poses as written (`rpy` or `quat_xyzw`). [`super::validate`]
//! checks them against the models and turns them into the [`crate::ir::TaskIr`].
//!
//! Conventions: SI units (m, rad), Euler angles `rpy` = roll, pitch, yaw about the fixed
//! axes x, y, z (URDF convention, R = Rz(yaw) Ry(pitch) Rx(roll)), quaternions (x, y, z, w).
//!
//! Top-level sections are optional in the types so that a missing or broken section does
//! not hide errors in the others; validation reports missing required ones (`version`,
//! `robots`), and the JSON Schema marks them required.

use agimus_runtime::model::{MeshModel, RootJoint};
use schemars::JsonSchema;
use serde::Deserialize;

use super::tolerant::{NamedMap, Tolerant};

/// A task file.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "agimus task file, version 1")]
pub struct TaskFile {
    /// Format version; must be 1.
    #[schemars(required, range(min = 1, max = 1))]
    pub version: Option<Tolerant<u32>>,
    /// Task name (default: the file stem).
    #[serde(default)]
    pub name: Option<Tolerant<String>>,
    /// Robots, by name: the bodies that carry grippers.
    #[schemars(required)]
    pub robots: Option<Tolerant<NamedMap<RobotSpec>>>,
    /// Objects, by name: free bodies with handles and contact surfaces.
    #[serde(default)]
    pub objects: Option<Tolerant<NamedMap<ObjectSpec>>>,
    /// Environment bodies, by name: tables, shelves; they carry contact surfaces.
    #[serde(default)]
    pub environment: Option<Tolerant<NamedMap<EnvironmentSpec>>>,
    /// Grasp rules, first applicable decides; absent = every grasp combination allowed.
    #[serde(default)]
    pub rules: Option<Tolerant<Vec<Tolerant<RuleSpec>>>>,
    /// The grippers of the graph, qualified (`r0/gripper`, `cylinder0/magnet0`), in this
    /// order (HPP's `factory.setGrippers`): the order fixes the state names. Default: every
    /// gripper, bodies in declaration order.
    #[serde(default)]
    pub grippers: Option<Vec<String>>,
    /// Numeric settings of the constraint graph.
    #[serde(default)]
    pub settings: Option<Tolerant<SettingsSpec>>,
    /// Settings of the planner (HPP's `setErrorThreshold`, `setMaxIterProjection`,
    /// `setMaxIterPathPlanning`, the progressive projector's step).
    #[serde(default)]
    pub planner: Option<Tolerant<PlannerSpec>>,
    /// Initial configuration and goal.
    #[serde(default)]
    pub problem: Option<Tolerant<ProblemSpec>>,
}

/// A rigid placement: translation and one of `rpy` or `quat_xyzw` (identity rotation if
/// neither).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Translation (m); default zero.
    #[serde(default)]
    pub xyz: Option<[f64; 3]>,
    /// Roll, pitch, yaw (rad) about the fixed x, y, z axes.
    #[serde(default)]
    pub rpy: Option<[f64; 3]>,
    /// Unit quaternion (x, y, z, w); a non-unit one is normalised with a warning.
    #[serde(default)]
    pub quat_xyzw: Option<[f64; 4]>,
}

/// A robot.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF file, relative to the task file, or a `package://` URI (no xacro).
    pub urdf: String,
    /// SRDF file (groups, disabled collisions, HPP `<gripper>` elements).
    #[serde(default)]
    pub srdf: Option<String>,
    /// How the root link is attached to the world (default `fixed`).
    #[serde(default)]
    pub root_joint: Option<Tolerant<RootJoint>>,
    /// Placement of the root joint in the world (default identity).
    #[serde(default)]
    pub base_pose: Option<PoseSpec>,
    /// Bounds of the root translation (m), `[[xmin, xmax], [ymin, ymax], [zmin, zmax]]`,
    /// for a `freeflyer` or `planar` root (z ignored for planar); default unbounded.
    #[serde(default)]
    pub translation_bounds: Option<[[f64; 2]; 3]>,
    /// How the body's meshes become collision shapes (default: `auto` for every mesh).
    #[serde(default)]
    pub collision: Option<Tolerant<CollisionSpec>>,
    /// Grippers, by name (more may come from the SRDF).
    #[serde(default)]
    pub grippers: Option<NamedMap<GripperSpec>>,
    /// Static balance (humanoids): the feet that stay on the ground.
    #[serde(default)]
    pub balance: Option<BalanceSpec>,
    /// gripper -> handle patterns (full-match regexes) it may hold (HPP's
    /// `setPossibleGrasps`); as in HPP, once any robot has `possible_grasps`, a gripper
    /// listed nowhere holds nothing.
    #[serde(default)]
    pub possible_grasps: Option<NamedMap<Vec<String>>>,
    /// 1-dof joints held at a value in every state and transition (HPP's
    /// `createLockedJoint` added to the graph): joint -> value (rad or m).
    #[serde(default)]
    pub locked_joints: Option<NamedMap<f64>>,
    /// New position bounds of 1-dof joints (HPP's `setJointBounds`): joint -> [lower,
    /// upper] (rad or m), replacing the URDF limits.
    #[serde(default)]
    pub joint_bounds: Option<NamedMap<[f64; 2]>>,
}

/// A gripper: a frame on a robot link; its x axis is the approach direction.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GripperSpec {
    /// Link of the robot the gripper frame is attached to.
    pub link: String,
    /// Gripper frame in the link frame (default identity).
    #[serde(default)]
    pub pose: Option<PoseSpec>,
    /// Distance (m) kept along the approach axis at pregrasp.
    pub clearance: f64,
    /// Finger joints, opened and closed by the gripper task.
    #[serde(default)]
    pub joints: Option<Vec<String>>,
}

/// Static balance of a humanoid.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BalanceSpec {
    /// Foot links (usually two) that stay fixed on the ground.
    pub feet: Vec<String>,
}

/// An object: a body with handles and contact surfaces.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// URDF file, relative to the task file, or a `package://` URI.
    pub urdf: String,
    /// SRDF file (HPP `<handle>` and `<contact>` elements).
    #[serde(default)]
    pub srdf: Option<String>,
    /// Root joint (default `freeflyer`).
    #[serde(default)]
    pub root_joint: Option<Tolerant<RootJoint>>,
    /// Frame the root joint is expressed in (default identity).
    #[serde(default)]
    pub base_pose: Option<PoseSpec>,
    /// Bounds of the root translation (m), `[[xmin, xmax], [ymin, ymax], [zmin, zmax]]`,
    /// for a `freeflyer` or `planar` root (z ignored for planar); default unbounded.
    #[serde(default)]
    pub translation_bounds: Option<[[f64; 2]; 3]>,
    /// How the body's meshes become collision shapes (default: `auto` for every mesh).
    #[serde(default)]
    pub collision: Option<Tolerant<CollisionSpec>>,
    /// Handles, by name (more may come from the SRDF).
    #[serde(default)]
    pub handles: Option<NamedMap<HandleSpec>>,
    /// Contact surfaces, by name (more may come from the SRDF).
    #[serde(default)]
    pub contacts: Option<NamedMap<ContactSpec>>,
    /// Grippers carried by the object (magnets of an assembly), by name (more may come from
    /// the SRDF's `<gripper>` elements).
    #[serde(default)]
    pub grippers: Option<NamedMap<GripperSpec>>,
    /// New masks of handles (YAML or SRDF ones), HPP's `handle.setMask`: handle ->
    /// (x, y, z, rx, ry, rz) flags.
    #[serde(default)]
    pub handle_masks: Option<NamedMap<[MaskFlag; 6]>>,
    /// The handles to use, in this order (YAML or SRDF names; HPP's `handlesPerObject`);
    /// default: all, YAML ones first.
    #[serde(default)]
    pub use_handles: Option<Vec<String>>,
    /// The contact surfaces to use, in this order (HPP's `contactsPerObject`; the name of an
    /// SRDF contact of several polygons selects them all); default: all.
    #[serde(default)]
    pub use_contacts: Option<Vec<String>>,
    /// How the object behaves in the simulated world (`agimus run`); absent keys take the
    /// simulation's defaults (friction 0.6, restitution 0, grasps break at 20 times the
    /// object's weight).
    #[serde(default)]
    pub physics: Option<PhysicsSpec>,
}

/// How a body's meshes become collision shapes. Primitives (boxes, spheres, cylinders,
/// capsules) are always exact.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CollisionSpec {
    /// The model of the body's meshes: `auto` (default: the convex hull, or the exact
    /// mesh when the mesh is closed and encloses less than half its hull's volume),
    /// `convex_hull`, `convex_decomposition` (convex parts, VHACD) or `mesh` (the exact
    /// triangles; solid when the mesh is closed).
    #[serde(default)]
    pub model: Option<Tolerant<MeshModel>>,
    /// Link (as the URDF names it) -> the model of that link's meshes.
    #[serde(default)]
    pub links: Option<NamedMap<Tolerant<MeshModel>>>,
    /// Parameters of `convex_decomposition`.
    #[serde(default)]
    pub decomposition: Option<DecompositionSpec>,
}

/// Parameters of the convex decomposition (VHACD); absent keys keep the defaults.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DecompositionSpec {
    /// Voxel grid resolution along the mesh's longest axis, 8 to 512 (default 64).
    #[serde(default)]
    pub resolution: Option<u32>,
    /// Largest concavity of a part as a fraction of the mesh's size, in (0, 1] (default
    /// 0.01; smaller = more parts, closer to the mesh).
    #[serde(default)]
    pub concavity: Option<f64>,
    /// Most convex parts, at least 1 (default 32).
    #[serde(default)]
    pub max_parts: Option<u32>,
}

/// The physical parameters of an object in the simulated world.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PhysicsSpec {
    /// Coulomb friction coefficient with whatever it touches (>= 0).
    #[serde(default)]
    pub friction: Option<f64>,
    /// Restitution, in [0, 1] (0: no bounce).
    #[serde(default)]
    pub restitution: Option<f64>,
    /// Force (N) at which the grasp of a gripper breaks and the object slips (> 0).
    #[serde(default)]
    pub grasp_break_force: Option<f64>,
}

/// A handle: a frame on an object link; its x axis points where a gripper approaches from.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HandleSpec {
    /// Link of the object the handle frame is attached to.
    pub link: String,
    /// Handle frame in the link frame (default identity).
    #[serde(default)]
    pub pose: Option<PoseSpec>,
    /// Distance (m) kept along the approach axis at pregrasp.
    pub clearance: f64,
    /// Constrained coordinates (x, y, z, rx, ry, rz) of the grasp, 0/1 or false/true
    /// (default all constrained).
    #[serde(default)]
    pub mask: Option<[MaskFlag; 6]>,
}

/// One flag of a handle mask: `1`/`0` or `true`/`false` (HPP scripts write Python
/// booleans, `[True, True, True, False, True, True]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum MaskFlag {
    /// `true` (constrained) or `false` (free).
    Bool(bool),
    /// `1` (constrained) or `0` (free).
    Int(u8),
}

impl MaskFlag {
    /// The flag, `None` for an integer other than 0 and 1.
    pub fn value(self) -> Option<bool> {
        match self {
            MaskFlag::Bool(b) => Some(b),
            MaskFlag::Int(0) => Some(false),
            MaskFlag::Int(1) => Some(true),
            MaskFlag::Int(_) => None,
        }
    }
}

/// A contact surface: a convex planar polygon on a link.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Link the polygon is attached to.
    pub link: String,
    /// Vertices in the link frame (m), counter-clockwise seen from outside (the outward
    /// normal is (p1 - p0) x (p2 - p1)); at least 3, coplanar, convex.
    pub polygon: Vec<[f64; 3]>,
}

/// An environment body (table, shelf).
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// URDF file, relative to the task file, or a `package://` URI.
    pub urdf: String,
    /// SRDF file (HPP `<contact>` elements).
    #[serde(default)]
    pub srdf: Option<String>,
    /// Root joint (default `fixed`; `freeflyer` when its pose is estimated).
    #[serde(default)]
    pub root_joint: Option<Tolerant<RootJoint>>,
    /// Placement of the root joint in the world (default identity).
    #[serde(default)]
    pub base_pose: Option<PoseSpec>,
    /// Bounds of the root translation (m), `[[xmin, xmax], [ymin, ymax], [zmin, zmax]]`,
    /// for a `freeflyer` or `planar` root (z ignored for planar); default unbounded.
    #[serde(default)]
    pub translation_bounds: Option<[[f64; 2]; 3]>,
    /// How the body's meshes become collision shapes (default: `auto` for every mesh).
    #[serde(default)]
    pub collision: Option<Tolerant<CollisionSpec>>,
    /// Contact surfaces, by name (more may come from the SRDF).
    #[serde(default)]
    pub contacts: Option<NamedMap<ContactSpec>>,
    /// The contact surfaces to use, in this order (HPP's `environmentContacts`; the name of
    /// an SRDF contact of several polygons selects them all); default: all.
    #[serde(default)]
    pub use_contacts: Option<Vec<String>>,
}

/// A grasp rule.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleSpec {
    /// gripper pattern -> handle pattern; full-match regexes on qualified names
    /// (`ur5/gripper`, `box/h[12]`); `""` as handle pattern = holds nothing.
    pub grasps: NamedMap<String>,
    /// Verdict when the rule applies.
    pub allow: bool,
}

/// Numeric settings.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SettingsSpec {
    /// Lift of the preplacement waypoint along the contact normal (m, > 0; default 0.05).
    #[serde(default)]
    pub preplacement_distance: Option<f64>,
    /// Gap kept between a placed object and its support (m, >= 0; default 1e-4).
    #[serde(default)]
    pub placement_margin: Option<f64>,
    /// Also hold the placement complement (x, y, yaw on the support) between the
    /// intersection and preplacement waypoints (HPP's `setPreplaceGuide`; default false).
    #[serde(default)]
    pub preplace_guide: Option<bool>,
    /// URDF `<mimic>` joints: `follow` their leader (default) or `independent` (HPP and
    /// Pinocchio ignore `<mimic>`: each joint is a coordinate of its own).
    #[serde(default)]
    pub mimic_joints: Option<MimicJoints>,
    /// Selection weights of transitions (HPP's `graph.setWeight`): the planner extends a
    /// state by one of its transitions drawn with probability proportional to its weight
    /// (default: grasp and release 1, level-set 10, loops 0). Applied in order; the last
    /// entry whose pattern matches a transition's name sets its weight.
    #[serde(default)]
    pub transition_weights: Option<Vec<TransitionWeightSpec>>,
}

/// The weight of the transitions whose name a pattern matches.
#[derive(Clone, Debug, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TransitionWeightSpec {
    /// Full-match regular expression on transition names as HPP writes them
    /// (`ur5/gripper > box/handle | f`, `ur5/gripper < box/handle | 0-0`, `Loop | f`).
    pub transitions: String,
    /// Weight, 0 to 100 (0: never chosen to extend, still used to connect).
    pub weight: i64,
}

/// What `<mimic>` tags of the URDFs mean.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum MimicJoints {
    /// A mimic joint follows its leader (`q = multiplier * q_leader + offset`).
    #[default]
    Follow,
    /// Every joint is independent (the `<mimic>` tags are dropped).
    Independent,
}

/// Planner settings.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    /// Error threshold of every projection (> 0; m and rad mixed; default 1e-4).
    #[serde(default)]
    pub error_threshold: Option<f64>,
    /// Newton iterations of one projection (>= 1; default 40).
    #[serde(default)]
    pub max_projection_iterations: Option<usize>,
    /// Manipulation-RRT iterations before giving up (>= 1; default 5000).
    #[serde(default)]
    pub max_iterations: Option<usize>,
    /// Step of the progressive path projection (configuration-space distance, > 0;
    /// default 0.02).
    #[serde(default)]
    pub path_projection_step: Option<f64>,
    /// Probability that an extension takes a transition bringing its tree one graph state
    /// closer to the other end of the problem (a shortest state sequence) instead of
    /// Manipulation-RRT's draw by transition weight (0 to 1; 0 is plain Manipulation-RRT,
    /// as HPP, the default).
    #[serde(default)]
    pub state_guidance: Option<f64>,
    /// Share of the budgets (0 to 1: of `max_iterations` in extensions, of the time budget)
    /// the search first spends walking the start's tree along a shortest state sequence,
    /// depth first, before Manipulation-RRT goes on from what it built (0:
    /// Manipulation-RRT alone). Default: 0.5 when the goal gives no
    /// object pose (an assembly put down anywhere), else 0.
    #[serde(default)]
    pub sequence_walk: Option<f64>,
}

/// The problem to solve.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProblemSpec {
    /// Initial configuration.
    #[serde(default)]
    pub initial: Option<Tolerant<ConfigurationSpec>>,
    /// Goal.
    #[serde(default)]
    pub goal: Option<Tolerant<GoalSpec>>,
}

/// Where the problem starts: a grasp state and a (partial) configuration — joint values,
/// body poses and named SRDF group states.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConfigurationSpec {
    /// `<robot>/<gripper>` -> `<object>/<handle>` held at the start; grippers not listed
    /// hold nothing. Absent = nothing is held (`free`). The start configuration is
    /// projected onto that state when it does not satisfy it (held objects moved into
    /// their grippers).
    #[serde(default)]
    pub grasps: Option<NamedMap<String>>,
    /// `<body>/<joint>` -> value (rad or m) of a 1-dof joint.
    #[serde(default)]
    pub joints: Option<NamedMap<f64>>,
    /// Body -> pose of its free-flyer (or planar) root in the world.
    #[serde(default)]
    pub poses: Option<NamedMap<PoseSpec>>,
    /// Robot -> name of an SRDF `<group_state>` whose joint values apply (explicit
    /// `joints` win over it).
    #[serde(default)]
    pub group_states: Option<NamedMap<String>>,
}

/// The goal: a grasp state and/or a partial configuration.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    /// `<robot>/<gripper>` -> `<object>/<handle>` held at the goal; grippers not listed
    /// hold nothing. Absent = the state the goal configuration implies.
    #[serde(default)]
    pub grasps: Option<NamedMap<String>>,
    /// `<body>/<joint>` -> value to reach.
    #[serde(default)]
    pub joints: Option<NamedMap<f64>>,
    /// Body -> pose to reach.
    #[serde(default)]
    pub poses: Option<NamedMap<PoseSpec>>,
    /// Robot -> name of an SRDF `<group_state>` to reach (explicit `joints` win over it).
    #[serde(default)]
    pub group_states: Option<NamedMap<String>>,
}
