//! # agimus-ros
//!
//! agimus on ROS 2, over DDS/RTPS (ros2-client on RustDDS, pure Rust; interoperable with the
//! Cyclone DDS and Fast DDS that ROS 2 distributions ship): `agimus serve` — the runtime as
//! a node that estimates from joint states and tracked poses, plans and executes each
//! segment with its compiled controller, sending a ros2_control robot joint-velocity and
//! gripper commands — and `agimus sim-robot` — the simulated world as a second node that
//! behaves as that robot plus a fiducial tracker would.
//!
//! Modules: `msg` (the ROS 2 messages as serde types), `deployment` (the deployment file and
//! its resolution against the model), `transport` (a node, its publishers and
//! subscriptions), `ros_robot` (the runtime's `RobotPort` over the middleware, with the
//! watchdog), `monitor` (what `serve` publishes for a user), `execute_task` and
//! `goal_server` (the `agimus_msgs/action/ExecuteTask` action `serve --goals` takes goals
//! on), `serve` and `sim_robot` (the two nodes' loops).
//!
//! Conventions: SI units, poses `X_WF`, quaternions (x, y, z, w); times on the wire are the
//! wall clock (`builtin_interfaces/Time` since the Unix epoch).

pub mod deployment;
pub mod execute_task;
pub mod goal_server;
pub mod monitor;
pub mod msg;
pub mod ros_robot;
pub mod serve;
pub mod sim_robot;
pub mod transport;

pub use deployment::{Deployment, PathStep, Problem, Wiring};

/// What can go wrong on the middleware side.
#[derive(Debug, thiserror::Error)]
pub enum RosError {
    /// The middleware refused something.
    #[error("{what}: {detail}")]
    Middleware {
        /// What was attempted.
        what: String,
        /// The middleware's error.
        detail: String,
    },
    /// A node or topic name ROS 2 does not accept.
    #[error("`{name}` is not a valid ROS 2 name ({detail})")]
    Name {
        /// The name.
        name: String,
        /// Why.
        detail: String,
    },
    /// The robot did not answer in time.
    #[error("{0}")]
    NoRobot(String),
    /// The run could not be set up.
    #[error(transparent)]
    Exec(#[from] agimus_runtime::exec::ExecError),
}
