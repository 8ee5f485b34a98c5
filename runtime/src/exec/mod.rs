//! Execution: the simulated world, state estimation, the supervisor that maps a plan to a
//! sequence of controllers, and the run's output writers.
//!
//! The layers below are reached through small traits ([`KinematicsPort`], planner,
//! controller and projector ports) so this layer can be tested with hand-written mechanisms
//! and wired to the real model, planner and controllers by adapters.
//!
//! Conventions: SI units (m, rad, s, N), quaternions (x, y, z, w), placements `X_AB`
//! (frame B in frame A), frames named `<owner>/<name>`, simulated time in seconds from the
//! start of the run, the control period 1 ms unless configured otherwise.

mod config_layout;
mod controller_port;
mod error;
mod estimator;
mod fault;
mod kinematics_port;
mod markers;
mod object_monitor;
mod observer;
pub mod output;
mod pacing;
mod physics;
mod plan_sampling;
mod planner_port;
mod pose_filter;
mod projector_port;
mod report;
mod resting;
mod robot_port;
mod run_monitor;
mod scene;
mod sim_world;
mod stack_executor;
mod supervisor;
pub mod system;

pub use config_layout::{ConfigLayout, JointSlot};
pub use controller_port::{ControlInput, ControlOutput, ControlStatus, ControllerPort};
pub use error::ExecError;
pub use estimator::{describe_grasps, BodyCorrection, Estimate, Estimator, EstimatorSettings};
pub use fault::{Fault, FaultSet};
pub use kinematics_port::{
    free_flyer_pose, set_free_flyer_pose, BodyRoot, KinematicsPort, ScalarJoint,
};
pub use markers::{average_poses, CameraFrame, MarkerSensor, Measurements, SensorSettings};
pub use object_monitor::{MonitorSettings, ObjectMonitor};
pub use observer::{ExecObserver, Fanout, NoObserver, TickRecord};
pub use pacing::WallPacer;
pub use physics::{BodyMaterial, PhysicsScene, PhysicsSettings};
pub use plan_sampling::{sample_segment, segment_duration, segment_end};
pub use planner_port::{PlanRequest, PlannerPort, PlanningFailure};
pub use projector_port::{ClosedFormProjector, ProjectionOutcome, ProjectorPort};
pub use report::{
    CalibrationRecord, EstimateSummary, ExecutionSummary, ExecutorStatistics, FailureKind,
    FailureRecord, GraspRecord, ObjectPoseError, RunReport, SegmentSummary, Stage, StageTimings,
    TaskErrorMax, TickTimes,
};
pub use resting::{rest_on_support, rotation_between, RestingPlace, RestingTolerances};
pub use robot_port::{RobotPort, SimRobot};
pub use run_monitor::TickHistogram;
pub use scene::{
    grasp_error, state_grasps, transition_grasp, FrameRef, Scene, SceneFixture, SceneGripper,
    SceneHandle, SceneObject, SceneSupport,
};
pub use sim_world::{
    GripperCommand, ObjectStatus, SimWorld, WorldEvent, WorldEventKind, WorldSettings,
};
pub use stack_executor::{ExecutorSettings, StackExecutor};
pub use supervisor::{pose_error, GoalPoses, Supervisor, SupervisorSettings};
