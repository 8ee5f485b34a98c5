//! [`serve`]: the runtime as a ROS 2 node — the robot reached through [`RosRobot`], the
//! estimation, planning and execution of `agimus run` on it ([`run_on_robot`]: the same
//! supervisor and the same compiled controllers), and the [`Monitor`]'s topics.
//!
//! Sequence: open the node; subscribe and advertise; wait (bounded by the deployment's
//! `connect_timeout_ms`) for every robot joint and every tracked object and fixture; run
//! the task's problem (its goal); command zero velocity at the end, whatever happened.
//! A robot that goes silent for the watchdog's time ends the run with a `robot_lost`
//! failure (the report says where).

use std::sync::Arc;

use agimus_runtime::artifact::Artifact;
use agimus_runtime::exec::system::{
    run_on_robot, start_configuration, ModelKinematics, RunOptions,
};
use agimus_runtime::exec::{ExecError, ExecObserver, Fanout, RobotPort, RunReport, Scene};
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::model::Model;

use crate::deployment::Wiring;
use crate::monitor::Monitor;
use crate::ros_robot::RosRobot;
use crate::transport::Transport;
use crate::RosError;

/// Runs the artifact's problem on the robot the deployment wires (see the module
/// documentation); `observer` is told what happens, besides the monitoring topics.
pub fn serve(
    artifact: &Artifact,
    model: Arc<Model>,
    wiring: &Wiring,
    options: &RunOptions,
    camera_rate_hz: f64,
    observer: &mut dyn ExecObserver,
) -> Result<RunReport, RosError> {
    let graph =
        ConstraintGraph::from_artifact(artifact).map_err(|source| ExecError::Graph { source })?;
    let q0 = start_configuration(&model, artifact, &graph, &options.planner)?;
    let mut kin = ModelKinematics::new(model.clone());
    let scene = Scene::from_artifact(artifact, &mut kin, &q0)?;
    let mut transport = Transport::open("agimus_serve", wiring)?;
    let mut monitor = Monitor::new(&mut transport, wiring)?;
    let mut robot = RosRobot::new(
        &mut transport,
        wiring.clone(),
        scene,
        kin,
        &q0,
        options.world.dt_s,
        camera_rate_hz,
    )?;
    robot.wait_for_robot()?;
    let mut fan = Fanout {
        first: observer,
        second: &mut monitor,
    };
    let report = run_on_robot(artifact, model, &mut robot, options, &mut fan);
    robot.hold();
    Ok(report?)
}
