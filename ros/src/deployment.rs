//! [`Deployment`]: the deployment file next to a task — the ROS 2 names, QoS and mappings a
//! robot needs that the task does not say: the namespace and domain, the topic names, the
//! QoS of each topic, the robot's joint names for the model's joints and the order of the
//! command array, the tracker's frame names for the scene's bodies, the watchdog.
//!
//! The file is deserialized (with the task file's diagnostics) by the CLI; [`Deployment::
//! resolve`] checks it against the model and the scene and gives the [`Wiring`] the nodes
//! use, or every [`Problem`] with the document path it is about.
//!
//! Conventions: topic names are ROS 2 names (`/joint_states` absolute, `joint_states`
//! relative to the namespace); the command array is in `command_joints` order (joint
//! velocities in rad/s or m/s); times in ms in the file, s in the wiring.

use std::collections::BTreeMap;

use agimus_runtime::exec::Scene;
use agimus_runtime::math::JointSpace;
use agimus_runtime::model::Model;
use schemars::JsonSchema;
use serde::Deserialize;

/// The deployment file (`version: 1`).
#[derive(Clone, Debug, Deserialize, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Deployment {
    /// Format version: 1.
    pub version: u32,
    /// Namespace of the nodes and relative topic names (`""`: the root).
    #[serde(default)]
    pub namespace: String,
    /// DDS domain (`ROS_DOMAIN_ID`); absent: the environment's, else 0.
    #[serde(default)]
    pub domain_id: Option<u16>,
    /// Discovery and traffic on the loopback interface only (one machine).
    #[serde(default)]
    pub loopback_only: bool,
    /// Topic names.
    #[serde(default)]
    pub topics: Topics,
    /// QoS per kind of topic.
    #[serde(default)]
    pub qos: QosSettings,
    /// The robot's names of the model's joints (model name → robot name); a joint not
    /// listed keeps its model name.
    #[serde(default)]
    pub joints: BTreeMap<String, String>,
    /// The robot's joints in the order of the velocity command array (robot names); absent:
    /// every actuated joint of the task's robots, in model order.
    #[serde(default)]
    pub command_joints: Option<Vec<String>>,
    /// The tracker's frame names of the scene's objects, fixtures, end-effector markers and
    /// free-flying robot bases (scene name → tf child frame); a body not listed is looked
    /// up by its own name.
    #[serde(default)]
    pub frames: BTreeMap<String, String>,
    /// Bodies whose pose comes as `geometry_msgs/msg/PoseStamped` on a topic of its own
    /// (scene name → topic; the header's frame is the world frame) instead of on tf.
    #[serde(default)]
    pub pose_topics: BTreeMap<String, String>,
    /// The tf parent frame of the tracked poses.
    #[serde(default = "default_world_frame")]
    pub world_frame: String,
    /// Longest silence of the joint states before the commands are zeroed and the run
    /// stopped (ms).
    #[serde(default = "default_watchdog_ms")]
    pub watchdog_ms: f64,
    /// Longest wait for the robot's first joint states and tracked poses (ms).
    #[serde(default = "default_connect_timeout_ms")]
    pub connect_timeout_ms: f64,
    /// What the command array carries: joint velocities (a forward velocity controller) or
    /// joint positions (a forward position controller).
    #[serde(default)]
    pub command_interface: CommandInterface,
    /// The ROS 2 middleware implementation of the peers, which decides how services and
    /// actions are framed on DDS; absent: `RMW_IMPLEMENTATION`, else `rmw_fastrtps_cpp`
    /// (ROS 2's default). Topics are the same for both.
    #[serde(default)]
    pub rmw_implementation: Option<RmwImplementation>,
}

/// What the command array carries.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CommandInterface {
    /// Joint velocities (rad/s or m/s) on `topics.velocity_command`.
    #[default]
    Velocity,
    /// Joint positions (rad or m) on `topics.position_command`: the controller's velocity
    /// integrated over each period from the measured position at the segment's start.
    Position,
}

/// A ROS 2 middleware implementation (the `RMW_IMPLEMENTATION` names).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, JsonSchema)]
pub enum RmwImplementation {
    /// eProsima Fast DDS (ROS 2's default): request ids in the RTPS inline QoS.
    #[serde(rename = "rmw_fastrtps_cpp")]
    FastRtps,
    /// Eclipse Cyclone DDS: request ids in a header before the request.
    #[serde(rename = "rmw_cyclonedds_cpp")]
    CycloneDds,
}

impl RmwImplementation {
    /// The implementation named `name` (`RMW_IMPLEMENTATION`'s values).
    pub fn from_name(name: &str) -> Option<RmwImplementation> {
        match name.trim() {
            "rmw_fastrtps_cpp" | "rmw_fastrtps_dynamic_cpp" => Some(RmwImplementation::FastRtps),
            "rmw_cyclonedds_cpp" => Some(RmwImplementation::CycloneDds),
            _ => None,
        }
    }
}

fn default_world_frame() -> String {
    "world".to_string()
}
fn default_watchdog_ms() -> f64 {
    100.0
}
fn default_connect_timeout_ms() -> f64 {
    10_000.0
}

/// The topic names.
#[derive(Clone, Debug, Deserialize, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Topics {
    /// `sensor_msgs/msg/JointState` from the robot.
    #[serde(default = "t_joint_states")]
    pub joint_states: String,
    /// `tf2_msgs/msg/TFMessage` from the fiducial tracker.
    #[serde(default = "t_tf")]
    pub tracked_poses: String,
    /// `std_msgs/msg/Float64MultiArray` joint velocities to the robot (a forward command
    /// controller).
    #[serde(default = "t_command")]
    pub velocity_command: String,
    /// `std_msgs/msg/Float64MultiArray` gripper commands to the robot: per gripper (scene
    /// order) the closure rate (1/s; > 0 closes, < 0 opens, 0 holds).
    #[serde(default = "t_gripper_command")]
    pub gripper_command: String,
    /// `std_msgs/msg/Float64MultiArray` gripper state from the robot: per gripper, closure
    /// in [0, 1] then grip force (N).
    #[serde(default = "t_gripper_state")]
    pub gripper_state: String,
    /// `tf2_msgs/msg/TFMessage` of the world `agimus serve` believes.
    #[serde(default = "t_believed")]
    pub believed_tf: String,
    /// `std_msgs/msg/String`: the active transition.
    #[serde(default = "t_transition")]
    pub transition: String,
    /// `std_msgs/msg/Float64MultiArray`: the active controller's task errors (labelled).
    #[serde(default = "t_task_errors")]
    pub task_errors: String,
    /// `std_msgs/msg/String`: the supervisor's events, one JSON object each.
    #[serde(default = "t_events")]
    pub events: String,
    /// `std_msgs/msg/Float64MultiArray` joint positions to the robot (a forward position
    /// controller), when `command_interface` is `position`.
    #[serde(default = "t_position_command")]
    pub position_command: String,
    /// The `agimus_msgs/action/ExecuteTask` action of `agimus serve --goals`.
    #[serde(default = "t_execute_task")]
    pub execute_task: String,
}

fn t_joint_states() -> String {
    "/joint_states".into()
}
fn t_tf() -> String {
    "/tf".into()
}
fn t_command() -> String {
    "/forward_velocity_controller/commands".into()
}
fn t_gripper_command() -> String {
    "/gripper_controller/commands".into()
}
fn t_gripper_state() -> String {
    "/gripper_controller/state".into()
}
fn t_believed() -> String {
    "agimus/believed_tf".into()
}
fn t_transition() -> String {
    "agimus/transition".into()
}
fn t_task_errors() -> String {
    "agimus/task_errors".into()
}
fn t_events() -> String {
    "agimus/events".into()
}
fn t_position_command() -> String {
    "/forward_position_controller/commands".into()
}
fn t_execute_task() -> String {
    "agimus/execute_task".into()
}

impl Topics {
    /// Every topic with its key in the file.
    pub fn all(&self) -> [(&'static str, &str); 11] {
        [
            ("joint_states", &self.joint_states),
            ("tracked_poses", &self.tracked_poses),
            ("velocity_command", &self.velocity_command),
            ("gripper_command", &self.gripper_command),
            ("gripper_state", &self.gripper_state),
            ("believed_tf", &self.believed_tf),
            ("transition", &self.transition),
            ("task_errors", &self.task_errors),
            ("events", &self.events),
            ("position_command", &self.position_command),
            ("execute_task", &self.execute_task),
        ]
    }
}

impl Default for Topics {
    fn default() -> Self {
        Topics {
            joint_states: t_joint_states(),
            tracked_poses: t_tf(),
            velocity_command: t_command(),
            gripper_command: t_gripper_command(),
            gripper_state: t_gripper_state(),
            believed_tf: t_believed(),
            transition: t_transition(),
            task_errors: t_task_errors(),
            events: t_events(),
            position_command: t_position_command(),
            execute_task: t_execute_task(),
        }
    }
}

/// QoS of the topics by kind.
#[derive(Clone, Debug, Deserialize, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct QosSettings {
    /// Sensor streams (joint states, tracked poses, gripper state).
    #[serde(default = "QosSpec::sensor")]
    pub sensors: QosSpec,
    /// Commands (velocity, gripper).
    #[serde(default = "QosSpec::command")]
    pub commands: QosSpec,
    /// What `agimus serve` publishes for a user (believed tf, transition, errors, events).
    #[serde(default = "QosSpec::monitor")]
    pub monitoring: QosSpec,
}

/// One QoS profile.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct QosSpec {
    /// Reliability.
    pub reliability: Reliability,
    /// History depth (keep last).
    pub depth: usize,
}

/// Reliability.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Reliability {
    /// Lost samples are not resent.
    BestEffort,
    /// Lost samples are resent.
    Reliable,
}

impl QosSpec {
    fn sensor() -> QosSpec {
        QosSpec {
            reliability: Reliability::BestEffort,
            depth: 5,
        }
    }
    fn command() -> QosSpec {
        QosSpec {
            reliability: Reliability::Reliable,
            depth: 1,
        }
    }
    fn monitor() -> QosSpec {
        QosSpec {
            reliability: Reliability::Reliable,
            depth: 10,
        }
    }
}

impl Default for QosSettings {
    fn default() -> Self {
        QosSettings {
            sensors: QosSpec::sensor(),
            commands: QosSpec::command(),
            monitoring: QosSpec::monitor(),
        }
    }
}

impl Default for Deployment {
    fn default() -> Self {
        Deployment {
            version: 1,
            namespace: String::new(),
            domain_id: None,
            loopback_only: false,
            topics: Topics::default(),
            qos: QosSettings::default(),
            joints: BTreeMap::new(),
            command_joints: None,
            frames: BTreeMap::new(),
            pose_topics: BTreeMap::new(),
            world_frame: default_world_frame(),
            watchdog_ms: default_watchdog_ms(),
            connect_timeout_ms: default_connect_timeout_ms(),
            command_interface: CommandInterface::default(),
            rmw_implementation: None,
        }
    }
}

/// One step of a document path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PathStep {
    /// A mapping key.
    Key(String),
    /// A sequence index.
    Index(usize),
}

/// A problem of a deployment file that its types do not catch (a name the model does not
/// know, a bad value).
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Where in the document.
    pub path: Vec<PathStep>,
    /// Whether it is about the key of the last step (rather than its value).
    pub key: bool,
    /// What is wrong.
    pub message: String,
    /// The unknown name, when the problem is one.
    pub name: String,
    /// The names that would be accepted there (the CLI suggests the closest to `name`).
    pub known: Vec<String>,
}

/// A robot joint the nodes exchange: its robot name and the model's slot.
#[derive(Clone, Debug, PartialEq)]
pub struct WiredJoint {
    /// The name on the wire.
    pub name: String,
    /// The model's joint name.
    pub model_name: String,
    /// Index in the configuration vector.
    pub idx_q: usize,
    /// Index in the tangent space.
    pub idx_v: usize,
}

/// A robot's free-flying base: its tf frame and the model's slots.
#[derive(Clone, Debug, PartialEq)]
pub struct WiredBase {
    /// The robot.
    pub robot: String,
    /// The tf child frame of its pose.
    pub frame: String,
    /// First coordinate of its free-flyer in the configuration.
    pub idx_q: usize,
    /// Placement of the root joint (`X_W,joint` at zero).
    pub base: agimus_runtime::math::Se3,
}

/// A deployment resolved against a model and a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Wiring {
    /// The file's settings.
    pub deployment: Deployment,
    /// The joints of the joint states (every scalar joint of the robots, fingers included).
    pub state_joints: Vec<WiredJoint>,
    /// The joints of the velocity command array, in its order.
    pub command_joints: Vec<WiredJoint>,
    /// Tracker frame of each scene object, scene order.
    pub object_frames: Vec<String>,
    /// Tracker frame of each scene fixture, scene order.
    pub fixture_frames: Vec<String>,
    /// Tracker frame of each scene gripper's end-effector marker, scene order.
    pub gripper_frames: Vec<String>,
    /// The bodies read from `PoseStamped` topics: (their tracker frame, the topic).
    pub pose_topics: Vec<(String, String)>,
    /// The free-flying bases of the robots (a humanoid's pelvis), whose pose comes on tf
    /// (a state estimator's or a motion-capture system's `world → base` transform).
    pub bases: Vec<WiredBase>,
    /// The DDS domain.
    pub domain_id: u16,
}

impl Wiring {
    /// "DDS domain N", with " (loopback only)" when the traffic stays on this machine.
    pub fn domain_label(&self) -> String {
        let scope = if self.deployment.loopback_only {
            " (loopback only)"
        } else {
            ""
        };
        format!("DDS domain {}{scope}", self.domain_id)
    }

    /// The topic the command array goes to.
    pub fn command_topic(&self) -> &str {
        let t = &self.deployment.topics;
        match self.deployment.command_interface {
            CommandInterface::Velocity => &t.velocity_command,
            CommandInterface::Position => &t.position_command,
        }
    }
}

impl Deployment {
    /// Checks the file against `model` and `scene` (the task's robots are the model's bodies
    /// named in `robots`); `env_domain` is `ROS_DOMAIN_ID` when set.
    pub fn resolve(
        &self,
        model: &Model,
        scene: &Scene,
        robots: &[&str],
        env_domain: Option<u16>,
    ) -> Result<Wiring, Vec<Problem>> {
        let mut problems = Vec::new();
        let key = |k: &str| PathStep::Key(k.to_string());
        if self.version != 1 {
            problems.push(Problem {
                path: vec![key("version")],
                key: false,
                message: format!("unsupported version {}: write `version: 1`", self.version),
                name: String::new(),
                known: Vec::new(),
            });
        }
        for (what, v) in [
            ("watchdog_ms", self.watchdog_ms),
            ("connect_timeout_ms", self.connect_timeout_ms),
        ] {
            if !(v.is_finite() && v > 0.0) {
                problems.push(Problem {
                    path: vec![key(what)],
                    key: false,
                    message: format!("`{what}` must be a positive number of milliseconds"),
                    name: String::new(),
                    known: Vec::new(),
                });
            }
        }
        for (field, q) in [
            ("sensors", self.qos.sensors),
            ("commands", self.qos.commands),
            ("monitoring", self.qos.monitoring),
        ] {
            if q.depth == 0 {
                problems.push(Problem {
                    path: vec![key("qos"), key(field), key("depth")],
                    key: false,
                    message: "a history depth of 0 keeps nothing: write 1 or more".into(),
                    name: String::new(),
                    known: Vec::new(),
                });
            }
        }
        for (field, topic) in self.topics.all() {
            if let Err(e) = crate::transport::topic_name(topic) {
                problems.push(Problem {
                    path: vec![key("topics"), key(field)],
                    key: false,
                    message: e.to_string(),
                    name: String::new(),
                    known: Vec::new(),
                });
            }
        }
        if !self.namespace.is_empty() {
            let ns = self.namespace.trim_start_matches('/');
            if crate::transport::topic_name(ns).is_err() {
                problems.push(Problem {
                    path: vec![key("namespace")],
                    key: false,
                    message: format!("`{}` is not a valid ROS 2 namespace", self.namespace),
                    name: String::new(),
                    known: Vec::new(),
                });
            }
        }
        // The robots' scalar joints, fingers included.
        let mut state_joints = Vec::new();
        let mut model_names = Vec::new();
        for j in model.joints() {
            if j.kind.space() != JointSpace::Scalar
                || j.mimic.is_some()
                || !robots.contains(&model.body(j.body).name.as_str())
            {
                continue;
            }
            model_names.push(j.name.clone());
            let name = self.joints.get(&j.name).cloned().unwrap_or(j.name.clone());
            state_joints.push(WiredJoint {
                name,
                model_name: j.name.clone(),
                idx_q: j.idx_q,
                idx_v: j.idx_v,
            });
        }
        for model_name in self.joints.keys() {
            if !model_names.contains(model_name) {
                problems.push(Problem {
                    path: vec![key("joints"), key(model_name)],
                    key: true,
                    message: format!("no joint `{model_name}` among the robots' joints"),
                    name: model_name.clone(),
                    known: model_names.clone(),
                });
            }
        }
        let fingers: Vec<usize> = scene
            .grippers
            .iter()
            .flat_map(|g| g.fingers.iter().map(|f| f.idx_v))
            .collect();
        let command_joints = match &self.command_joints {
            None => state_joints
                .iter()
                .filter(|j| !fingers.contains(&j.idx_v))
                .cloned()
                .collect(),
            Some(names) => {
                let known: Vec<String> = state_joints.iter().map(|j| j.name.clone()).collect();
                let mut out = Vec::new();
                for (i, n) in names.iter().enumerate() {
                    match state_joints.iter().find(|j| &j.name == n) {
                        Some(j) if out.iter().any(|o: &WiredJoint| o.name == j.name) => {
                            problems.push(Problem {
                                path: vec![key("command_joints"), PathStep::Index(i)],
                                key: false,
                                message: format!("joint `{n}` is listed twice"),
                                name: String::new(),
                    known: Vec::new(),
                            })
                        }
                        Some(j) => out.push(j.clone()),
                        None => problems.push(Problem {
                            path: vec![key("command_joints"), PathStep::Index(i)],
                            key: false,
                            message: format!(
                                "no robot joint `{n}` (robot names: the model's, renamed by `joints`)"
                            ),
                            name: n.clone(),
                            known: known.clone(),
                        }),
                    }
                }
                out
            }
        };
        let mut bases = Vec::new();
        for robot in robots {
            let Some(b) = model.body_id(robot).map(|b| model.body(b)) else {
                continue;
            };
            let Some(root) = b.root_joint.map(|j| model.joint(j)) else {
                continue;
            };
            if root.kind.space() == JointSpace::FreeFlyer
                && !bases.iter().any(|w: &WiredBase| &w.robot == robot)
            {
                bases.push(WiredBase {
                    robot: robot.to_string(),
                    frame: String::new(),
                    idx_q: root.idx_q,
                    base: b.base_pose,
                });
            }
        }
        let mut bodies: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
        bodies.extend(scene.fixtures.iter().map(|f| f.name.clone()));
        bodies.extend(scene.grippers.iter().map(|g| g.name.clone()));
        bodies.extend(bases.iter().map(|b| b.robot.clone()));
        for name in self.frames.keys() {
            if !bodies.contains(name) {
                problems.push(Problem {
                    path: vec![key("frames"), key(name)],
                    key: true,
                    message: format!(
                        "no object, fixture, gripper or free-flying robot `{name}` in the task"
                    ),
                    name: name.clone(),
                    known: bodies.clone(),
                });
            }
        }
        for (name, topic) in &self.pose_topics {
            if !bodies.contains(name) {
                problems.push(Problem {
                    path: vec![key("pose_topics"), key(name)],
                    key: true,
                    message: format!(
                        "no object, fixture, gripper or free-flying robot `{name}` in the task"
                    ),
                    name: name.clone(),
                    known: bodies.clone(),
                });
            } else if let Err(e) = crate::transport::topic_name(topic) {
                problems.push(Problem {
                    path: vec![key("pose_topics"), key(name)],
                    key: false,
                    message: e.to_string(),
                    name: String::new(),
                    known: Vec::new(),
                });
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let frame = |n: &str| self.frames.get(n).cloned().unwrap_or(n.to_string());
        for b in &mut bases {
            b.frame = frame(&b.robot);
        }
        Ok(Wiring {
            pose_topics: (self.pose_topics.iter())
                .map(|(body, topic)| (frame(body), topic.clone()))
                .collect(),
            bases,
            deployment: self.clone(),
            state_joints,
            command_joints,
            object_frames: scene.objects.iter().map(|o| frame(&o.name)).collect(),
            fixture_frames: scene.fixtures.iter().map(|f| frame(&f.name)).collect(),
            gripper_frames: scene.grippers.iter().map(|g| frame(&g.name)).collect(),
            domain_id: self.domain_id.or(env_domain).unwrap_or(0),
        })
    }
}

/// The JSON Schema of deployment files (`schemas/deployment.schema.json`).
pub fn deployment_schema_json() -> String {
    let schema = schemars::schema_for!(Deployment);
    let mut text = serde_json::to_string_pretty(&schema).unwrap_or_default();
    text.push('\n');
    text
}
