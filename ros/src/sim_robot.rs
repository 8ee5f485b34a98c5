//! [`run_sim_robot`]: the simulated world of `agimus run` as a ROS 2 node that behaves as a
//! ros2_control robot with a forward velocity command controller, a gripper controller and
//! a fiducial tracker would — the node `agimus serve` is tested against.
//!
//! Every control period (the world's time kept with the wall clock: periods missed while
//! the process did not run are stepped at once, at most 20): the latest
//! command (`Float64MultiArray` in the command joints' order: velocities, or positions that
//! a position-controlled joint reaches within the period) and gripper command
//! (per gripper the closure rate, 1/s) are applied for one step of the world (physical by
//! default); the joint states are published (true positions, commanded velocities); every
//! 10 periods the gripper state (per gripper closure, then grip force in N); at the camera
//! rate the tracker's poses on tf (one noisy marker reading per object, fixture and
//! end-effector marker, children of the world frame, from the simulated sensors; a body
//! the deployment lists under `pose_topics` as `geometry_msgs/PoseStamped` on its topic). Like a
//! forward command controller it holds the last command, but a command older than
//! `command_timeout_s` is replaced by zero (what a driver's safety timeout does).
//!
//! A robot with a floating base (a humanoid) has it carried by its legs: after every period
//! the base is placed where the balance feet keep their start poses, and its pose is
//! published on tf every period (as the robot's state estimator would).
//!
//! A silent robot can be simulated (`silent_after_s`): its sensors stop publishing while
//! it still takes commands.
//!
//! The velocity commands are received on a thread of their own, as a ros2_control
//! controller's subscription writes a real-time buffer its control loop reads: the thread
//! wakes when a command arrives and puts it in the latest-command slot. The latency of
//! each command (its DDS source timestamp to its arrival on that thread, one clock on one
//! machine) is counted into one histogram; its age when a control period applies it (up to
//! one period more) into another. Bounded: the node stops at the stop flag or after
//! `max_duration_s` of wall time.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use futures::channel::oneshot;
use futures::future::Either;

use agimus_runtime::artifact::Artifact;
use agimus_runtime::artifact::ConstraintKind;
use agimus_runtime::exec::system::{simulated_robot, ModelKinematics, RunOptions};
use agimus_runtime::exec::{
    average_poses, free_flyer_pose, CameraFrame, FrameRef, GripperCommand, SimWorld, TickHistogram,
    TickTimes, WorldEvent,
};
use agimus_runtime::math::Se3;
use agimus_runtime::model::Model;
use agimus_runtime::stop::StopFlag;
use nalgebra::DVector;
use ros2_client::{MessageInfo, Subscription};

use crate::deployment::{CommandInterface, WiredBase, Wiring};
use crate::msg::{
    joint_state_type, tf_message_type, type_name, Float64MultiArray, Header, JointState, Pose,
    PoseStamped, TfMessage, Time, Transform, TransformStamped, FLOAT64_MULTI_ARRAY, POSE_STAMPED,
};
use crate::transport::Transport;
use crate::RosError;

/// Most periods stepped at once to catch up with the wall clock.
const MAX_CATCH_UP: u64 = 20;

/// Periods between two gripper-state messages.
const GRIPPER_STATE_EVERY: u64 = 10;

/// Options of the simulated robot.
#[derive(Clone, Debug)]
pub struct SimRobotOptions {
    /// The simulated world's options (seed, faults, world kind, start perturbation).
    pub run: RunOptions,
    /// Longest run (s of wall time).
    pub max_duration_s: f64,
    /// Age after which the last command is replaced by zero (s).
    pub command_timeout_s: f64,
    /// A silent robot (a fault): the joint states and tracked poses stop this long (s)
    /// after the first non-zero velocity command, the commands are still taken.
    pub silent_after_s: Option<f64>,
    /// A stop request (SIGINT / SIGTERM).
    pub stop: StopFlag,
}

/// What the simulated robot did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimRobotSummary {
    /// Control periods stepped.
    pub ticks: u64,
    /// Velocity commands received.
    pub commands: u64,
    /// Periods stepped late, to catch up with the wall clock (the process was not running
    /// when they were due).
    pub late_ticks: u64,
    /// Command latency, DDS source timestamp to its arrival on the receiving thread (µs).
    pub command_latency_us: Option<TickTimes>,
    /// Command age when a control period applies it: the latency plus the wait for the
    /// period (µs).
    pub command_age_us: Option<TickTimes>,
    /// Simulated time (s).
    pub simulated_s: f64,
    /// Why it stopped.
    pub stopped: String,
    /// The last velocity command received, as it came.
    pub last_command: Option<Vec<f64>>,
    /// What happened in the simulated world (grasps, releases, objects settling, tipping,
    /// falling), in order: what a failed run is diagnosed from.
    pub world_events: Vec<WorldEvent>,
}

/// Runs the simulated robot of `artifact` (see the module documentation).
pub fn run_sim_robot(
    artifact: &Artifact,
    model: &Arc<Model>,
    wiring: &Wiring,
    options: &SimRobotOptions,
) -> Result<SimRobotSummary, RosError> {
    let mut robot = simulated_robot(artifact, model, &options.run)?;
    let d = &wiring.deployment;
    let mut transport = Transport::open("agimus_sim_robot", wiring)?;
    let f64_array = || type_name(FLOAT64_MULTI_ARRAY);
    let joint_states = transport.publisher::<JointState>(
        &d.topics.joint_states,
        joint_state_type(),
        &d.qos.sensors,
    )?;
    let tracked = transport.publisher::<TfMessage>(
        &d.topics.tracked_poses,
        tf_message_type(),
        &d.qos.sensors,
    )?;
    let mut poses = Vec::new();
    for (frame, topic) in &wiring.pose_topics {
        let p =
            transport.publisher::<PoseStamped>(topic, type_name(POSE_STAMPED), &d.qos.sensors)?;
        poses.push((frame.clone(), p));
    }
    let gripper_state = transport.publisher::<Float64MultiArray>(
        &d.topics.gripper_state,
        f64_array(),
        &d.qos.sensors,
    )?;
    let commands = CommandInbox::spawn(transport.subscription::<Float64MultiArray>(
        wiring.command_topic(),
        f64_array(),
        &d.qos.commands,
    )?);
    let gripper_commands = transport.subscription::<Float64MultiArray>(
        &d.topics.gripper_command,
        f64_array(),
        &d.qos.commands,
    )?;
    let nv = model.nv();
    let ng = robot.world.scene().grippers.len();
    let dt_s = options.run.world.dt_s;
    let dt = Duration::from_secs_f64(dt_s);
    let camera_period = 1.0 / robot.sensor.settings().camera_rate_hz.max(1e-3);
    let mut v = DVector::zeros(nv);
    let mut grippers = vec![GripperCommand::Hold; ng];
    let mut js = JointState {
        header: Header::default(),
        name: wiring.state_joints.iter().map(|j| j.name.clone()).collect(),
        position: vec![0.0; wiring.state_joints.len()],
        velocity: vec![0.0; wiring.state_joints.len()],
        effort: Vec::new(),
    };
    let mut gs = Float64MultiArray::labelled("closure_force", 2 * ng);
    let mut frame = CameraFrame::default();
    let mut kin = ModelKinematics::new(model.clone());
    let stances = stances(artifact, wiring, &mut kin, robot.world.q().as_slice())?;
    let mut carried = Vec::new();
    let mut age = TickHistogram::new();
    let mut summary = SimRobotSummary::default();
    let started = Instant::now();
    let mut next_camera_s = 0.0;
    let mut last_command: Option<Instant> = None;
    let mut first_motion: Option<Instant> = None;
    // Position mode: the commanded positions, command joints' order (the start's at first).
    let mut position: Option<Vec<f64>> =
        (d.command_interface == CommandInterface::Position).then(|| {
            let q = robot.world.q();
            wiring.command_joints.iter().map(|j| q[j.idx_q]).collect()
        });
    let stopped = loop {
        if options.stop.is_raised() {
            break "stopped by signal".to_string();
        }
        if started.elapsed().as_secs_f64() > options.max_duration_s {
            break format!("ran its limit of {} s", options.max_duration_s);
        }
        // The latest command, when a new one arrived.
        if let Some((msg, info)) = commands.take_latest() {
            if let Some(a) = source_age(&info) {
                age.record(a);
            }
            last_command = Some(Instant::now());
            let moves = match &position {
                None => msg.data.iter().any(|x| *x != 0.0),
                Some(target) => msg.data.iter().zip(target).any(|(x, t)| x != t),
            };
            if first_motion.is_none() && moves {
                first_motion = last_command;
            }
            match &mut summary.last_command {
                Some(l) => {
                    l.clear();
                    l.extend_from_slice(&msg.data);
                }
                None => summary.last_command = Some(msg.data.clone()),
            }
            match position {
                None => {
                    v.fill(0.0);
                    for (j, x) in wiring.command_joints.iter().zip(&msg.data) {
                        if x.is_finite() {
                            v[j.idx_v] = *x;
                        }
                    }
                }
                Some(ref mut target) => {
                    for (t, x) in target.iter_mut().zip(&msg.data) {
                        if x.is_finite() {
                            *t = *x;
                        }
                    }
                }
            }
        } else if last_command
            .is_some_and(|t| t.elapsed().as_secs_f64() > options.command_timeout_s)
        {
            // A stale command: stop (velocity) or stay where the robot is (position).
            v.fill(0.0);
            if let Some(target) = &mut position {
                let q = robot.world.q();
                for (t, j) in target.iter_mut().zip(&wiring.command_joints) {
                    *t = q[j.idx_q];
                }
            }
            last_command = None;
        }
        while let Ok(Some((msg, _))) = gripper_commands.take() {
            for (g, rate) in grippers.iter_mut().zip(&msg.data) {
                *g = if !rate.is_finite() || *rate == 0.0 {
                    GripperCommand::Hold
                } else if *rate > 0.0 {
                    GripperCommand::Close { speed: *rate }
                } else {
                    GripperCommand::Open { speed: -*rate }
                };
            }
        }
        // The world keeps time with the wall clock, as a robot does: the periods missed
        // while this process was not running are stepped now (at most MAX_CATCH_UP).
        let due = (started.elapsed().as_secs_f64() / dt_s) as u64 + 1;
        let steps = due.saturating_sub(summary.ticks).clamp(1, MAX_CATCH_UP);
        summary.late_ticks += steps - 1;
        for _ in 0..steps {
            if let Some(target) = &position {
                // A position-controlled joint reaches its commanded position in one period.
                let q = robot.world.q();
                for (t, j) in target.iter().zip(&wiring.command_joints) {
                    v[j.idx_v] = (t - q[j.idx_q]) / dt_s;
                }
            }
            robot.world.step(v.as_slice(), &grippers);
            for st in &stances {
                st.carry(&mut robot.world, &mut kin, &mut carried);
            }
        }
        summary.ticks += steps;
        let silent = match (options.silent_after_s, first_motion) {
            (Some(after), Some(t)) => t.elapsed().as_secs_f64() > after,
            _ => false,
        };
        // What the robot's sensors say.
        let stamp = Time::now();
        let q = robot.world.q();
        for (k, j) in wiring.state_joints.iter().enumerate() {
            js.position[k] = q[j.idx_q];
            js.velocity[k] = v[j.idx_v];
        }
        js.header.stamp = stamp;
        if !silent {
            let _ = joint_states.publish(js.clone());
            if !stances.is_empty() {
                // The bases' poses, as a humanoid's state estimator publishes them.
                let q = robot.world.q().as_slice();
                let bases = stances.iter().map(|st| TransformStamped {
                    header: Header {
                        stamp,
                        frame_id: d.world_frame.clone(),
                    },
                    child_frame_id: st.base.frame.clone(),
                    transform: Transform::from_se3(&free_flyer_pose(
                        q,
                        st.base.idx_q,
                        &st.base.base,
                    )),
                });
                let _ = tracked.publish(TfMessage {
                    transforms: bases.collect(),
                });
            }
        }
        if summary.ticks / GRIPPER_STATE_EVERY != (summary.ticks - steps) / GRIPPER_STATE_EVERY {
            for g in 0..ng {
                gs.data[2 * g] = robot.world.gripper_closure(g);
                gs.data[2 * g + 1] = robot.world.gripper_force(g);
            }
            let _ = gripper_state.publish(gs.clone());
        }
        if !silent && robot.world.time() >= next_camera_s {
            next_camera_s = robot.world.time() + camera_period;
            robot.sensor.camera_frame(&mut robot.world, &mut frame);
            let mut msg = tf_of(&frame, wiring, stamp);
            // Bodies with a pose topic of their own are published there, not on tf.
            for (f, publisher) in &poses {
                if let Some(k) = msg.transforms.iter().position(|t| &t.child_frame_id == f) {
                    let t = msg.transforms.swap_remove(k);
                    let _ = publisher.publish(PoseStamped {
                        header: t.header,
                        pose: Pose {
                            position: t.transform.translation,
                            orientation: t.transform.rotation,
                        },
                    });
                }
            }
            let _ = tracked.publish(msg);
        }
        let next_tick = started + dt.mul_f64((summary.ticks) as f64);
        let now = Instant::now();
        if next_tick > now {
            std::thread::sleep(next_tick - now);
        }
    };
    let (received, latency) = commands.stop();
    summary.commands = received;
    summary.command_latency_us = latency.times();
    summary.command_age_us = age.times();
    summary.simulated_s = robot.world.time();
    summary.stopped = stopped;
    summary.world_events = robot.world.events().to_vec();
    Ok(summary)
}

/// A robot's floating base, not actuated: after every period it is placed where the stance
/// feet (the task's balance feet) keep the world poses they had at the start — the leg
/// kinematics of a humanoid standing on both feet. Without balance feet it stays put.
struct Stance {
    base: WiredBase,
    feet: Vec<(FrameRef, Se3)>,
}

/// The stances of the wired bases at `q`.
fn stances(
    artifact: &Artifact,
    wiring: &Wiring,
    kin: &mut ModelKinematics,
    q: &[f64],
) -> Result<Vec<Stance>, RosError> {
    let mut out = Vec::new();
    for b in &wiring.bases {
        let feet = (artifact.constraints.iter())
            .find_map(|c| match &c.kind {
                ConstraintKind::BalanceFeet { robot, feet } if robot == &b.robot => Some(feet),
                _ => None,
            })
            .cloned()
            .unwrap_or_default();
        let mut stance = Stance {
            base: b.clone(),
            feet: Vec::new(),
        };
        for f in &feet {
            let frame = FrameRef::resolve(kin, f, &b.robot, f, &Se3::identity())?;
            let target = frame.placement(kin, q);
            stance.feet.push((frame, target));
        }
        out.push(stance);
    }
    Ok(out)
}

impl Stance {
    /// Places the base so that the feet are back at their start poses (the mean of each
    /// foot's answer); `scratch` is reused.
    fn carry(&self, world: &mut SimWorld, kin: &mut ModelKinematics, scratch: &mut Vec<Se3>) {
        if self.feet.is_empty() {
            return;
        }
        let q = world.q().as_slice();
        let x_wb = free_flyer_pose(q, self.base.idx_q, &self.base.base);
        scratch.clear();
        for (frame, target) in &self.feet {
            let x_wf = frame.placement(kin, q);
            scratch.push(target * x_wf.inverse() * x_wb);
        }
        let x = average_poses(scratch);
        world.place_free_flyer(self.base.idx_q, &self.base.base, &x);
    }
}

/// The velocity command subscription, read on a thread of its own (see the module
/// documentation): the latest command and its metadata wait in a slot for the control
/// loop; the thread counts the commands and their latency.
struct CommandInbox {
    slot: Arc<Mutex<Option<(Float64MultiArray, MessageInfo)>>>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<(u64, TickHistogram)>>,
}

impl CommandInbox {
    fn spawn(subscription: Subscription<Float64MultiArray>) -> CommandInbox {
        let slot = Arc::new(Mutex::new(None));
        let (stop, mut stopped) = oneshot::channel::<()>();
        let shared = slot.clone();
        let thread = std::thread::spawn(move || {
            let mut latency = TickHistogram::new();
            let mut received = 0u64;
            futures::executor::block_on(async {
                loop {
                    let next = subscription.async_take();
                    futures::pin_mut!(next);
                    match futures::future::select(next, &mut stopped).await {
                        Either::Left((Ok((msg, info)), _)) => {
                            received += 1;
                            if let Some(l) = source_age(&info) {
                                latency.record(l);
                            }
                            *shared.lock().unwrap_or_else(|p| p.into_inner()) = Some((msg, info));
                        }
                        // A sample that does not decode is dropped, as a driver would.
                        Either::Left((Err(_), _)) => {}
                        Either::Right(_) => break,
                    }
                }
            });
            (received, latency)
        });
        CommandInbox {
            slot,
            stop: Some(stop),
            thread: Some(thread),
        }
    }

    /// The command that arrived since the last call, if one did.
    fn take_latest(&self) -> Option<(Float64MultiArray, MessageInfo)> {
        self.slot.lock().unwrap_or_else(|p| p.into_inner()).take()
    }

    /// Stops the thread: the commands it received and their latency.
    fn stop(mut self) -> (u64, TickHistogram) {
        self.halt().unwrap_or((0, TickHistogram::new()))
    }

    fn halt(&mut self) -> Option<(u64, TickHistogram)> {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        self.thread.take().and_then(|t| t.join().ok())
    }
}

impl Drop for CommandInbox {
    fn drop(&mut self) {
        self.halt();
    }
}

/// How long ago a message was written (its DDS source timestamp, the wall clock).
fn source_age(info: &MessageInfo) -> Option<Duration> {
    let sent = info.source_timestamp()?.to_nanos();
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .ok()?
        .as_nanos() as i64;
    u64::try_from(now - sent).ok().map(Duration::from_nanos)
}

/// The tracker's tf message of a camera frame.
fn tf_of(frame: &CameraFrame, wiring: &Wiring, stamp: Time) -> TfMessage {
    let world = &wiring.deployment.world_frame;
    let one = |name: &String, x| TransformStamped {
        header: Header {
            stamp,
            frame_id: world.clone(),
        },
        child_frame_id: name.clone(),
        transform: Transform::from_se3(x),
    };
    let mut transforms = Vec::new();
    transforms.extend(
        wiring
            .object_frames
            .iter()
            .zip(&frame.objects)
            .map(|(n, x)| one(n, x)),
    );
    transforms.extend(
        wiring
            .fixture_frames
            .iter()
            .zip(&frame.fixtures)
            .map(|(n, x)| one(n, x)),
    );
    transforms.extend(
        wiring
            .gripper_frames
            .iter()
            .zip(&frame.grippers)
            .map(|(n, x)| one(n, x)),
    );
    TfMessage { transforms }
}
