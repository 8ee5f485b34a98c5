//! [`serve`]: the runtime as a ROS 2 node — the robot reached through [`RosRobot`], the
//! estimation, planning and execution of `agimus run` on it ([`run_on_robot`]: the same
//! supervisor and the same compiled controllers), and the [`Monitor`]'s topics.
//!
//! Sequence: open the node; subscribe and advertise; wait (bounded by the deployment's
//! `connect_timeout_ms`) for every robot joint and every tracked object and fixture; run
//! the task's problem (its goal); command zero velocity at the end, whatever happened.
//! A robot that goes silent for the watchdog's time ends the run with a `robot_lost`
//! failure (the report says where).
//!
//! [`GoalNode`]: the same node serving goals on the `ExecuteTask` action ([`GoalServer`])
//! instead of running the task's problem once: between goals it holds the robot (zero
//! velocity every control period, the watchdog armed); each goal is checked against the
//! task ([`goal_artifact`]), run as the task's problem would be, its progress published as
//! the action's feedback (stage, segment, transition), and ended SUCCEEDED, ABORTED (an
//! invalid goal, a failed run; the message says why) or CANCELED.

use std::sync::Arc;

use agimus_runtime::artifact::Artifact;
use agimus_runtime::exec::system::{
    run_on_robot, start_configuration, ModelKinematics, RunOptions,
};
use agimus_runtime::exec::{
    ExecError, ExecObserver, Fanout, GripperCommand, RobotPort, RunReport, Scene, Stage,
};
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::model::Model;
use agimus_runtime::planner::{Plan, PlanSegment};
use agimus_runtime::stop::StopFlag;
use ros2_client::action::GoalId;

use crate::deployment::Wiring;
use crate::execute_task::{goal_artifact, ExecuteTaskFeedback, ExecuteTaskResult};
use crate::goal_server::{AcceptedGoal, GoalEnd, GoalServer};
use crate::monitor::Monitor;
use crate::ros_robot::RosRobot;
use crate::transport::Transport;
use crate::RosError;

/// The node's robot and monitoring, connected (every joint and tracked body heard), and
/// the artifact's graph.
struct Connected {
    graph: ConstraintGraph,
    robot: RosRobot,
    monitor: Monitor,
    // Dropped after the robot and the monitor (field order): their endpoints first.
    transport: Transport,
}

impl Connected {
    fn open(
        artifact: &Artifact,
        model: &Arc<Model>,
        wiring: &Wiring,
        options: &RunOptions,
        camera_rate_hz: f64,
    ) -> Result<Connected, RosError> {
        let graph = ConstraintGraph::from_artifact(artifact)
            .map_err(|source| ExecError::Graph { source })?;
        let q0 = start_configuration(model, artifact, &graph, &options.planner)?;
        let mut kin = ModelKinematics::new(model.clone());
        let scene = Scene::from_artifact(artifact, &mut kin, &q0)?;
        let mut transport = Transport::open("agimus_serve", wiring)?;
        let monitor = Monitor::new(&mut transport, wiring)?;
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
        Ok(Connected {
            graph,
            robot,
            monitor,
            transport,
        })
    }
}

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
    let mut c = Connected::open(artifact, &model, wiring, options, camera_rate_hz)?;
    let mut fan = Fanout {
        first: observer,
        second: &mut c.monitor,
    };
    let report = run_on_robot(artifact, model, &mut c.robot, options, &mut fan);
    c.robot.hold();
    Ok(report?)
}

/// What became of one goal.
#[derive(Debug)]
pub struct GoalRun {
    /// The goal's id (32 hexadecimal digits).
    pub id: String,
    /// How it ended.
    pub end: GoalEnd,
    /// The result sent to the client.
    pub result: ExecuteTaskResult,
    /// The run's report (none for a goal refused before running).
    pub report: Option<RunReport>,
}

/// The node serving goals (see the module documentation).
pub struct GoalNode {
    server: GoalServer,
    connected: Connected,
    zeros: Vec<f64>,
    holds: Vec<GripperCommand>,
}

impl GoalNode {
    /// Opens the node, waits for the robot, and serves the action named in the wiring;
    /// `stop` (SIGINT) also stops the goal executing.
    pub fn open(
        artifact: &Artifact,
        model: Arc<Model>,
        wiring: &Wiring,
        options: &RunOptions,
        camera_rate_hz: f64,
    ) -> Result<GoalNode, RosError> {
        let mut connected = Connected::open(artifact, &model, wiring, options, camera_rate_hz)?;
        let d = &wiring.deployment;
        let server = connected
            .transport
            .execute_task_server(&d.topics.execute_task, d.rmw_implementation)?;
        let server = GoalServer::spawn(server, options.stop.clone());
        let ng = connected.robot.scene().grippers.len();
        Ok(GoalNode {
            server,
            connected,
            zeros: vec![0.0; model.nv()],
            holds: vec![GripperCommand::Hold; ng],
        })
    }

    /// Holds the robot until a goal arrives (`Ok(None)` when `stop` is raised first); a
    /// robot that goes silent meanwhile is an error.
    pub fn wait_goal(&mut self, stop: &StopFlag) -> Result<Option<AcceptedGoal>, RosError> {
        let robot = &mut self.connected.robot;
        robot.hold();
        loop {
            if let Some(reason) = robot.lost_reason() {
                return Err(RosError::NoRobot(format!(
                    "the robot stopped answering: {reason}"
                )));
            }
            if stop.is_raised() {
                return Ok(None);
            }
            if let Some(goal) = self.server.next_goal() {
                return Ok(Some(goal));
            }
            robot.step(&self.zeros, &self.holds);
        }
    }

    /// The artifact whose problem is `goal` ([`goal_artifact`]), or, for a goal the task
    /// cannot have, the goal ended ABORTED (its result says why).
    #[allow(clippy::result_large_err)]
    pub fn prepare(
        &self,
        goal: &AcceptedGoal,
        artifact: &Artifact,
        model: &Model,
        wiring: &Wiring,
    ) -> Result<Artifact, GoalRun> {
        goal_artifact(&goal.goal, artifact, model, &self.connected.graph, wiring).map_err(
            |message| {
                let result = ExecuteTaskResult {
                    message: format!("goal refused: {message}"),
                    ..ExecuteTaskResult::default()
                };
                self.server
                    .finish(goal.id, GoalEnd::Aborted, result.clone());
                GoalRun {
                    id: goal_hex(goal.id),
                    end: GoalEnd::Aborted,
                    result,
                    report: None,
                }
            },
        )
    }

    /// Runs `goal`, whose problem `task` is ([`GoalNode::prepare`]), on the robot as
    /// `agimus run` would; `observer` is told what happens, besides the monitoring topics
    /// and the action's feedback.
    pub fn execute(
        &mut self,
        goal: &AcceptedGoal,
        task: &Artifact,
        model: Arc<Model>,
        options: &RunOptions,
        observer: &mut dyn ExecObserver,
    ) -> Result<GoalRun, RosError> {
        let id = goal_hex(goal.id);
        let node_stop = options.stop.clone();
        let options = RunOptions {
            stop: goal.stop.clone(),
            ..options.clone()
        };
        let mut feedback = Feedback {
            server: &self.server,
            id: goal.id,
            msg: ExecuteTaskFeedback::default(),
        };
        let mut inner = Fanout {
            first: &mut self.connected.monitor,
            second: &mut feedback,
        };
        let mut fan = Fanout {
            first: observer,
            second: &mut inner,
        };
        let report = run_on_robot(task, model, &mut self.connected.robot, &options, &mut fan);
        self.connected.robot.hold();
        let report = report?;
        let end = if report.success {
            GoalEnd::Succeeded
        } else if goal.stop.is_raised() && !node_stop.is_raised() {
            GoalEnd::Canceled
        } else {
            GoalEnd::Aborted
        };
        let message = if report.success {
            String::new()
        } else if let Some(s) = &report.stopped {
            s.clone()
        } else {
            (report.failures.last())
                .map(|f| format!("{:?}: {}", f.kind, f.reason))
                .unwrap_or_else(|| "the goal was not reached".into())
        };
        let result = ExecuteTaskResult {
            success: report.success,
            message,
            visited_states: report.visited_states.clone(),
            transitions: report.executed_transitions.clone(),
            replans: report.replans as u32,
        };
        self.server.finish(goal.id, end, result.clone());
        Ok(GoalRun {
            id,
            end,
            result,
            report: Some(report),
        })
    }
}

/// A goal id as 32 hexadecimal digits.
fn goal_hex(id: GoalId) -> String {
    id.uuid.as_simple().to_string()
}

/// The action's feedback of one goal, from the run's events.
struct Feedback<'a> {
    server: &'a GoalServer,
    id: GoalId,
    msg: ExecuteTaskFeedback,
}

impl Feedback<'_> {
    fn send(&self) {
        self.server.feedback(self.id, self.msg.clone());
    }
}

impl ExecObserver for Feedback<'_> {
    fn on_stage(&mut self, stage: Stage, _attempt: usize) {
        // The stage's name as the report and the events write it.
        self.msg.stage = serde_json::to_value(stage)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        self.send();
    }

    fn on_plan(&mut self, plan: &Plan, _attempt: usize) {
        self.msg.segments = plan.segments.len() as u32;
    }

    fn on_segment_start(&mut self, index: usize, segment: &PlanSegment, _tasks: &[String]) {
        self.msg.segment = index as u32;
        self.msg.transition.clone_from(&segment.transition);
        self.send();
    }
}
