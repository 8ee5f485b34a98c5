//! The validated task: what `spec` produces and `factory` consumes.
//!
//! Every name here is fully qualified (`<owner>/<name>`), every reference has been checked
//! against the models, every quaternion is unit. Orders are declaration orders of the task
//! file and are significant: state names list grippers in this order, and the handle index
//! in abbreviated state names (`"0-1:1-0"`) is the position in [`TaskIr::handles`].
//!
//! Conventions: SI units, quaternions (x, y, z, w), placements `X_LF` = frame F in link L.

use agimus_runtime::math::Pose;
use agimus_runtime::model::SystemDescription;

/// The validated task. Only [`crate::spec::load`] builds one (see [`Validated`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TaskIr {
    /// Task name (from the file, or its stem).
    pub name: String,
    /// The bodies to compose into the system model (URDF files resolved).
    pub system: SystemDescription,
    /// All grippers, robots in declaration order, each robot's grippers in order.
    pub grippers: Vec<GripperIr>,
    /// All objects, in declaration order.
    pub objects: Vec<ObjectIr>,
    /// All handles, objects in declaration order, each object's handles in order.
    pub handles: Vec<HandleIr>,
    /// Contact surfaces of the environment bodies (where objects may be placed).
    pub environment_contacts: Vec<ContactIr>,
    /// Grasp rules; `None` = no rules = every grasp vector allowed.
    pub rules: Option<Vec<RuleIr>>,
    /// Balance constraints of humanoid robots.
    pub balance: Vec<BalanceIr>,
    /// Numeric settings of the graph.
    pub settings: GraphSettings,
    /// Initial configuration and goal.
    pub problem: ProblemIr,
    /// Joints held at a value everywhere (`<robot>/<joint>`, value in rad or m).
    pub locked_joints: Vec<(String, f64)>,
    /// Position bounds replacing the URDF limits (`<robot>/<joint>`, lower, upper).
    pub joint_bounds: Vec<(String, f64, f64)>,
    /// Planner settings the task sets (the others keep the planner's defaults).
    pub planner: PlannerIr,
    /// The collision mesh files the bodies' URDFs name (embedded in the artifact).
    pub meshes: Vec<MeshIr>,
    /// The convex decompositions of the meshes that ask for one, computed once here
    /// (embedded in the artifact).
    pub convex_parts: agimus_runtime::artifact::ConvexParts,
}

impl TaskIr {
    /// The collision meshes as a model-builder store (resolved files): the model built with
    /// it is the one the artifact, which embeds them, builds.
    pub fn mesh_store(&self) -> agimus_runtime::model::MeshStore {
        mesh_store_of(&self.meshes)
    }
}

/// The model-builder store of resolved mesh files.
pub(crate) fn mesh_store_of(meshes: &[MeshIr]) -> agimus_runtime::model::MeshStore {
    let mut store = agimus_runtime::model::MeshStore::new();
    for m in meshes {
        store.insert(
            &m.body,
            &m.uri,
            agimus_runtime::model::MeshSource::File(m.path.clone()),
        );
    }
    store
}

/// Planner settings written in the task; `None` = the planner's default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlannerIr {
    /// Error threshold of every projection.
    pub error_threshold: Option<f64>,
    /// Newton iterations of one projection.
    pub max_projection_iterations: Option<usize>,
    /// Manipulation-RRT iterations.
    pub max_iterations: Option<usize>,
    /// Step of the progressive path projection.
    pub path_projection_step: Option<f64>,
    /// Probability of a state-guided extension.
    pub state_guidance: Option<f64>,
    /// Share of the time budget walking a shortest state sequence first.
    pub sequence_walk: Option<f64>,
}

/// A collision mesh file named by a body's URDF.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshIr {
    /// Body name.
    pub body: String,
    /// The file name as the URDF writes it (`package://...`, relative, `file://`).
    pub uri: String,
    /// Where it was found.
    pub path: std::path::PathBuf,
}

/// A gripper: a frame on a robot link whose x axis is the approach direction.
#[derive(Clone, Debug, PartialEq)]
pub struct GripperIr {
    /// `<robot>/<gripper>`.
    pub name: String,
    /// The body carrying it: a robot, or an object (a magnet of an assembly).
    pub robot: String,
    /// `<robot>/<link>`.
    pub link: String,
    /// `X_LG`.
    pub placement: Pose,
    /// Clearance (m): distance kept along the approach axis at pregrasp.
    pub clearance: f64,
    /// Finger joints (`<robot>/<joint>`), opened/closed by the gripper task.
    pub joints: Vec<String>,
    /// Handles this gripper may hold (`<object>/<handle>`), from `possible_grasps`;
    /// `None` = any handle (subject to the rules).
    pub possible_handles: Option<Vec<String>>,
}

/// A handle: a frame on an object link; a grasp superposes a gripper frame on it.
#[derive(Clone, Debug, PartialEq)]
pub struct HandleIr {
    /// `<object>/<handle>`.
    pub name: String,
    /// Object name.
    pub object: String,
    /// `<object>/<link>`.
    pub link: String,
    /// `X_LH`.
    pub placement: Pose,
    /// Clearance (m).
    pub clearance: f64,
    /// Which of (x, y, z, rx, ry, rz) the grasp constrains; the others are its complement.
    pub mask: [bool; 6],
}

/// A convex planar contact polygon on a body link.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactIr {
    /// `<owner>/<contact>`.
    pub name: String,
    /// Body (object or environment) name.
    pub owner: String,
    /// `<owner>/<link>`.
    pub link: String,
    /// Vertices in the link frame (m), counter-clockwise seen from outside, so that the
    /// outward normal is (p1 - p0) x (p2 - p1).
    pub points: Vec<[f64; 3]>,
}

/// An object: a free body with handles and contact surfaces.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectIr {
    /// Object name.
    pub name: String,
    /// Indices into [`TaskIr::handles`].
    pub handles: Vec<usize>,
    /// Contact surfaces of the object, by which it may rest on an environment contact.
    pub contacts: Vec<ContactIr>,
    /// Its physical parameters, as the task sets them.
    pub physics: Option<agimus_runtime::artifact::ObjectPhysics>,
}

/// A grasp rule: patterns are full-match regular expressions; `""` = holds nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleIr {
    /// (gripper pattern, handle pattern) pairs.
    pub grasps: Vec<(String, String)>,
    /// Verdict when the rule applies.
    pub allow: bool,
}

/// Static balance of a humanoid: both feet fixed, centre of mass over the support polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceIr {
    /// Robot name.
    pub robot: String,
    /// Foot frames (`<robot>/<link>`).
    pub feet: Vec<String>,
}

/// Numeric settings of the graph constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphSettings {
    /// Lift of the preplacement waypoint along the contact normal (m); HPP's default 0.05.
    pub preplacement_distance: f64,
    /// Gap kept between an object placed and its support (m); HPP's default 1e-4.
    pub placement_margin: f64,
    /// Hold the placement complement between the intersection and preplacement waypoints
    /// (HPP's `setPreplaceGuide`); default false.
    pub preplace_guide: bool,
    /// Transition weights set by the task: (full-match pattern, weight), in order.
    pub transition_weights: Vec<(String, i8)>,
}

impl Default for GraphSettings {
    fn default() -> Self {
        GraphSettings {
            preplacement_distance: 0.05,
            placement_margin: 1e-4,
            preplace_guide: false,
            transition_weights: Vec::new(),
        }
    }
}

/// Joint values and body poses, by name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConfigurationIr {
    /// `<robot>/<joint>` -> value (rad or m), for 1-dof joints.
    pub joints: Vec<(String, f64)>,
    /// Body name -> pose of its free-flyer root in the world.
    pub poses: Vec<(String, Pose)>,
}

/// The problem: where it starts, where it must end.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProblemIr {
    /// Initial configuration (joints not given take their neutral value).
    pub initial: ConfigurationIr,
    /// Goal configuration values (a partial configuration: what is given must be reached).
    pub goal: ConfigurationIr,
    /// Goal grasp state: gripper name -> handle name; grippers not listed hold nothing.
    /// `None` = the goal state is the one its configuration implies (usually `free`).
    pub goal_grasps: Option<Vec<(String, String)>>,
    /// Initial grasp state: gripper name -> handle name; grippers not listed hold
    /// nothing. `None` = the problem starts where nothing is held (`free`).
    pub initial_grasps: Option<Vec<(String, String)>>,
}

/// A task that passed validation. Only [`crate::spec`] constructs it, so the later stages
/// (`factory`, `controllers`, `emit`) can rely on every invariant stated above.
#[derive(Clone, Debug, PartialEq)]
pub struct Validated<T>(T);

impl<T> Validated<T> {
    /// Wraps a value that validation has checked. Crate-private by design.
    pub(crate) fn new_unchecked(value: T) -> Self {
        Validated(value)
    }

    /// Wraps a value as if validation had checked it (feature `test-support`: a test that
    /// edits a validated task).
    #[cfg(feature = "test-support")]
    pub fn assume_valid(value: T) -> Self {
        Validated(value)
    }

    /// The validated value.
    pub fn get(&self) -> &T {
        &self.0
    }

    /// Unwraps the value.
    pub fn into_inner(self) -> T {
        self.0
    }
}

impl<T> std::ops::Deref for Validated<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}
