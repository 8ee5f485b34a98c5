//! [`RosRobot`]: the runtime's [`RobotPort`] over ROS 2 — the robot `agimus serve` executes
//! on, whatever answers on the deployment's topics (a ros2_control robot with a forward
//! velocity command controller and a fiducial tracker, or `agimus sim-robot`).
//!
//! Reads: `sensor_msgs/JointState` (the robots' scalar joints by their wired names; joints
//! not in a message keep their last value), `tf2_msgs/TFMessage` (poses of the objects,
//! fixtures and end-effector markers as children of the world frame, and of free-flying
//! robot bases, which are taken as they come, unaveraged; a body the deployment lists
//! under `pose_topics` comes as `geometry_msgs/PoseStamped` on its topic instead), the
//! gripper state
//! (`Float64MultiArray`: per gripper, closure then force). Writes: the command
//! (`Float64MultiArray`, the command joints' order) every control period — velocities
//! (rad/s or m/s), or positions (rad or m: the velocities integrated over each period from
//! the position measured when the segment began or the robot was held; holding repeats
//! the last position) — and the gripper command (per gripper the closure rate, 1/s: > 0
//! closes, < 0 opens, 0 holds) when it changes and every 100 ms.
//!
//! Pacing: [`RobotPort::step`] publishes, then sleeps until the next multiple of the control
//! period on the wall clock (a late tick restarts the schedule: no burst of catch-up ticks),
//! then takes everything received. Watchdog: when no joint state arrived for the
//! deployment's `watchdog_ms`, a zero velocity (or the held position) is published, a
//! [`WorldEventKind::RobotLost`] event is reported and every later command is zero.
//! `time()` is the wall time since the port was made (s).
//!
//! A camera frame carries the configuration of the joint state whose stamp is nearest its
//! markers' stamp (within 5 ms, over the last 256 joint states): a tracker's message
//! reaches the controller up to a frame period late, and the markers are compared with the
//! arm where it was when they were read, not where it has moved since.

use std::time::{Duration, Instant};

use agimus_runtime::exec::system::ModelKinematics;
use agimus_runtime::exec::{
    average_poses, free_flyer_pose, set_free_flyer_pose, CameraFrame, GripperCommand, Measurements,
    RobotPort, Scene, WallPacer, WorldEvent, WorldEventKind,
};
use agimus_runtime::math::Se3;
use nalgebra::DVector;
use ros2_client::{Publisher, Subscription};

use crate::deployment::{CommandInterface, Wiring};
use crate::msg::{
    joint_state_type, tf_message_type, type_name, Float64MultiArray, JointState, PoseStamped,
    TfMessage, FLOAT64_MULTI_ARRAY, POSE_STAMPED,
};
use crate::transport::Transport;
use crate::RosError;

/// Readings averaged by one measurement (as the simulated sensors average 10 frames).
const AVERAGED_READINGS: usize = 10;

/// Longest interval between two gripper commands (s).
const GRIPPER_REPEAT_S: f64 = 0.1;

/// Joint states kept to match a camera frame's stamp (a quarter of a second at 1 kHz).
const HISTORY: usize = 256;

/// Largest difference between a marker's stamp and the joint state matched to it (s).
const STAMP_MATCH_S: f64 = 0.005;

/// The last [`HISTORY`] configurations after a joint state, with its stamp (s).
#[derive(Clone, Debug)]
struct History {
    stamps: Vec<f64>,
    qs: Vec<DVector<f64>>,
    next: usize,
}

impl History {
    fn new(nq: usize) -> History {
        History {
            stamps: vec![f64::NAN; HISTORY],
            qs: vec![DVector::zeros(nq); HISTORY],
            next: 0,
        }
    }

    fn push(&mut self, stamp_s: f64, q: &DVector<f64>) {
        self.stamps[self.next] = stamp_s;
        self.qs[self.next].copy_from(q);
        self.next = (self.next + 1) % HISTORY;
    }

    /// The configuration whose stamp is nearest `stamp_s`, within [`STAMP_MATCH_S`].
    fn at(&self, stamp_s: f64) -> Option<&DVector<f64>> {
        let (k, gap) = (self.stamps.iter().enumerate())
            .map(|(k, s)| (k, (s - stamp_s).abs()))
            .filter(|(_, gap)| gap.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        (gap <= STAMP_MATCH_S).then(|| &self.qs[k])
    }
}

/// The last readings of one tracked frame.
#[derive(Clone, Debug, Default)]
struct Track {
    readings: Vec<Se3>,
    next: usize,
    latest: Option<Se3>,
    /// The stamp of the latest reading (s).
    latest_stamp_s: Option<f64>,
}

impl Track {
    fn push(&mut self, x: Se3, stamp_s: f64) {
        self.latest_stamp_s = Some(stamp_s);
        if self.readings.len() < AVERAGED_READINGS {
            self.readings.push(x);
        } else {
            self.readings[self.next] = x;
        }
        self.next = (self.next + 1) % AVERAGED_READINGS;
        self.latest = Some(x);
    }

    fn average(&self) -> Option<Se3> {
        (!self.readings.is_empty()).then(|| average_poses(&self.readings))
    }
}

/// The robot over ROS 2 (see the module documentation).
pub struct RosRobot {
    command: Publisher<Float64MultiArray>,
    gripper_command: Publisher<Float64MultiArray>,
    joint_states: Subscription<JointState>,
    tracked: Subscription<TfMessage>,
    /// The bodies read from `PoseStamped` topics: their tracker frame and subscription.
    poses: Vec<(String, Subscription<PoseStamped>)>,
    gripper_state: Subscription<Float64MultiArray>,
    wiring: Wiring,
    scene: Scene,
    kin: ModelKinematics,
    q: DVector<f64>,
    history: History,
    forces: Vec<f64>,
    closures: Vec<f64>,
    objects: Vec<Track>,
    fixtures: Vec<Track>,
    grippers: Vec<Track>,
    camera_rate_hz: f64,
    dt: Duration,
    started: Instant,
    /// The control period's schedule (a late tick restarts it).
    pacer: WallPacer,
    last_joint_state: Option<Instant>,
    joint_states_seen: usize,
    events: Vec<WorldEvent>,
    lost: bool,
    command_msg: Float64MultiArray,
    /// Position mode: the commanded positions, command joints' order.
    position: Option<Vec<f64>>,
    gripper_msg: Float64MultiArray,
    last_gripper_s: f64,
    /// Whether each state joint was heard at least once.
    heard: Vec<bool>,
    /// Whether each free-flying base was heard at least once.
    base_heard: Vec<bool>,
}

impl RosRobot {
    /// A robot reached through `transport` (which must outlive it) wired by `wiring`, believed at `q0` until its joint states and
    /// tracked poses arrive; `dt_s` is the control period, `camera_rate_hz` the rate of the
    /// tracker's frames.
    pub fn new(
        transport: &mut Transport,
        wiring: Wiring,
        scene: Scene,
        kin: ModelKinematics,
        q0: &[f64],
        dt_s: f64,
        camera_rate_hz: f64,
    ) -> Result<RosRobot, RosError> {
        let d = &wiring.deployment;
        let f64_array = || type_name(FLOAT64_MULTI_ARRAY);
        let command = transport.publisher(wiring.command_topic(), f64_array(), &d.qos.commands)?;
        let gripper_command =
            transport.publisher(&d.topics.gripper_command, f64_array(), &d.qos.commands)?;
        let joint_states =
            transport.subscription(&d.topics.joint_states, joint_state_type(), &d.qos.sensors)?;
        let tracked =
            transport.subscription(&d.topics.tracked_poses, tf_message_type(), &d.qos.sensors)?;
        let mut poses = Vec::new();
        for (frame, topic) in &wiring.pose_topics {
            let sub = transport.subscription(topic, type_name(POSE_STAMPED), &d.qos.sensors)?;
            poses.push((frame.clone(), sub));
        }
        let gripper_state =
            transport.subscription(&d.topics.gripper_state, f64_array(), &d.qos.sensors)?;
        let ng = scene.grippers.len();
        let now = Instant::now();
        Ok(RosRobot {
            command,
            gripper_command,
            joint_states,
            tracked,
            poses,
            gripper_state,
            command_msg: Float64MultiArray::labelled(
                match d.command_interface {
                    CommandInterface::Velocity => "velocity",
                    CommandInterface::Position => "position",
                },
                wiring.command_joints.len(),
            ),
            position: (d.command_interface == CommandInterface::Position).then(|| {
                (wiring.command_joints.iter())
                    .map(|j| q0.get(j.idx_q).copied().unwrap_or(0.0))
                    .collect()
            }),
            gripper_msg: Float64MultiArray::labelled("closure_rate", ng),
            heard: vec![false; wiring.state_joints.len()],
            base_heard: vec![false; wiring.bases.len()],
            wiring,
            q: DVector::from_column_slice(q0),
            history: History::new(q0.len()),
            forces: vec![0.0; ng],
            closures: vec![0.0; ng],
            objects: vec![Track::default(); scene.objects.len()],
            fixtures: vec![Track::default(); scene.fixtures.len()],
            grippers: vec![Track::default(); ng],
            scene,
            kin,
            camera_rate_hz,
            dt: Duration::from_secs_f64(dt_s),
            started: now,
            pacer: WallPacer::started(Duration::ZERO),
            last_joint_state: None,
            joint_states_seen: 0,
            events: Vec::new(),
            lost: false,
            last_gripper_s: f64::NEG_INFINITY,
        })
    }

    /// Waits (at most the deployment's `connect_timeout_ms`) until every state joint was
    /// heard and every object and fixture was tracked; says what is missing otherwise.
    pub fn wait_for_robot(&mut self) -> Result<(), RosError> {
        let timeout_ms = self.wiring.deployment.connect_timeout_ms;
        let deadline = Instant::now() + Duration::from_secs_f64(timeout_ms * 1e-3);
        loop {
            self.receive();
            let missing = self.missing();
            if missing.is_empty() {
                self.hold();
                return Ok(());
            }
            let d = &self.wiring.deployment;
            if Instant::now() >= deadline {
                return Err(RosError::NoRobot(format!(
                    "no answer from the robot within {} ms on domain {}: missing {} (topics `{}`, `{}`; check that the robot's nodes run, the domain id and the namespace)",
                    d.connect_timeout_ms,
                    self.wiring.domain_id,
                    missing.join(", "),
                    d.topics.joint_states,
                    d.topics.tracked_poses
                )));
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// What has not been heard yet.
    fn missing(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (j, heard) in self.wiring.state_joints.iter().zip(&self.heard) {
            if !heard {
                out.push(format!("joint state `{}`", j.name));
            }
        }
        for (t, name) in self.objects.iter().zip(&self.wiring.object_frames) {
            if t.latest.is_none() {
                out.push(format!("tf frame `{name}`"));
            }
        }
        for (t, name) in self.fixtures.iter().zip(&self.wiring.fixture_frames) {
            if t.latest.is_none() {
                out.push(format!("tf frame `{name}`"));
            }
        }
        for (heard, b) in self.base_heard.iter().zip(&self.wiring.bases) {
            if !heard {
                out.push(format!(
                    "tf frame `{}` (the base of `{}`)",
                    b.frame, b.robot
                ));
            }
        }
        out
    }

    /// Why the watchdog stopped the robot, once it did (its `RobotLost` event's reason).
    pub fn lost_reason(&self) -> Option<String> {
        self.events.iter().find_map(|e| match &e.kind {
            WorldEventKind::RobotLost { reason, .. } => Some(reason.clone()),
            _ => None,
        })
    }

    /// Joint-state messages received so far.
    pub fn joint_states_received(&self) -> usize {
        self.joint_states_seen
    }

    /// Takes everything received since the last call.
    fn receive(&mut self) {
        while let Ok(Some((js, _))) = self.joint_states.take() {
            self.joint_states_seen += 1;
            self.last_joint_state = Some(Instant::now());
            for (k, name) in js.name.iter().enumerate() {
                let Some(p) = js.position.get(k) else { break };
                if let Some(i) = self
                    .wiring
                    .state_joints
                    .iter()
                    .position(|j| &j.name == name)
                {
                    if p.is_finite() {
                        self.q[self.wiring.state_joints[i].idx_q] = *p;
                        self.heard[i] = true;
                    }
                }
            }
            self.history.push(js.header.stamp.as_secs(), &self.q);
        }
        while let Ok(Some((tf, _))) = self.tracked.take() {
            for t in &tf.transforms {
                if t.header.frame_id != self.wiring.deployment.world_frame {
                    continue;
                }
                if let Some(x) = t.transform.to_se3() {
                    self.track(&t.child_frame_id, x, t.header.stamp.as_secs());
                }
            }
        }
        for k in 0..self.poses.len() {
            while let Ok(Some((p, _))) = self.poses[k].1.take() {
                if p.header.frame_id != self.wiring.deployment.world_frame {
                    continue;
                }
                if let Some(x) = p.pose.to_se3() {
                    let frame = self.poses[k].0.clone();
                    self.track(&frame, x, p.header.stamp.as_secs());
                }
            }
        }
        while let Ok(Some((g, _))) = self.gripper_state.take() {
            for (i, pair) in g.data.chunks_exact(2).enumerate().take(self.forces.len()) {
                self.closures[i] = pair[0];
                self.forces[i] = pair[1];
            }
        }
    }

    /// A tracked pose `x` (world frame) of tf frame `child`, read at `stamp_s`.
    fn track(&mut self, child: &str, x: Se3, stamp_s: f64) {
        if let Some(i) = self.wiring.bases.iter().position(|b| b.frame == child) {
            let b = &self.wiring.bases[i];
            set_free_flyer_pose(self.q.as_mut_slice(), b.idx_q, &b.base, &x);
            self.base_heard[i] = true;
        } else if let Some(i) = self.wiring.object_frames.iter().position(|f| f == child) {
            self.objects[i].push(x, stamp_s);
            let o = &self.scene.objects[i];
            set_free_flyer_pose(self.q.as_mut_slice(), o.idx_q, &o.base, &x);
        } else if let Some(i) = self.wiring.fixture_frames.iter().position(|f| f == child) {
            self.fixtures[i].push(x, stamp_s);
        } else if let Some(i) = self.wiring.gripper_frames.iter().position(|f| f == child) {
            self.grippers[i].push(x, stamp_s);
        }
    }

    /// Checks the watchdog; on a silence, stops the robot and reports it once.
    fn watchdog(&mut self) {
        if self.lost {
            return;
        }
        let limit = self.wiring.deployment.watchdog_ms * 1e-3;
        let silent = self
            .last_joint_state
            .map_or(f64::INFINITY, |t| t.elapsed().as_secs_f64());
        if silent > limit {
            self.lost = true;
            self.publish_zero();
            self.events.push(WorldEvent {
                t_s: self.time(),
                kind: WorldEventKind::RobotLost {
                    silent_s: silent,
                    reason: format!(
                        "no joint states on `{}` for more than {} ms",
                        self.wiring.deployment.topics.joint_states,
                        self.wiring.deployment.watchdog_ms
                    ),
                },
            });
        }
    }

    /// Position mode: the commanded positions restart from the measured ones.
    fn reset_position(&mut self) {
        if let Some(p) = &mut self.position {
            for (c, j) in p.iter_mut().zip(&self.wiring.command_joints) {
                *c = self.q[j.idx_q];
            }
        }
    }

    fn publish_zero(&mut self) {
        match &self.position {
            None => self.command_msg.data.fill(0.0),
            Some(p) => self.command_msg.data.copy_from_slice(p),
        }
        // A failed write is seen by the robot as silence: its own timeout stops it.
        let _ = self.command.publish(self.command_msg.clone());
        self.gripper_msg.data.fill(0.0);
        let _ = self.gripper_command.publish(self.gripper_msg.clone());
    }

    /// The pose of scene gripper `g`: its end-effector marker when tracked, else the
    /// model's forward kinematics at the encoders.
    fn gripper_pose(&mut self, g: usize, averaged: bool) -> Se3 {
        let t = &self.grippers[g];
        let tracked = if averaged { t.average() } else { t.latest };
        tracked.unwrap_or_else(|| {
            self.scene.grippers[g]
                .frame
                .placement(&mut self.kin, self.q.as_slice())
        })
    }

    fn believed_pose(&self, q_idx: usize, base: &Se3, track: &Track, averaged: bool) -> Se3 {
        let tracked = if averaged {
            track.average()
        } else {
            track.latest
        };
        tracked.unwrap_or_else(|| free_flyer_pose(self.q.as_slice(), q_idx, base))
    }
}

impl RobotPort for RosRobot {
    fn scene(&self) -> &Scene {
        &self.scene
    }

    fn time(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    fn q(&self) -> &DVector<f64> {
        &self.q
    }

    fn gripper_force(&self, g: usize) -> f64 {
        self.forces[g]
    }

    fn camera_rate_hz(&self) -> f64 {
        self.camera_rate_hz
    }

    fn camera_frame(&mut self, frame: &mut CameraFrame) {
        self.receive();
        frame.t_s = self.time();
        frame.objects.clear();
        frame.fixtures.clear();
        frame.grippers.clear();
        for (i, o) in self.scene.objects.iter().enumerate() {
            let x = self.believed_pose(o.idx_q, &o.base, &self.objects[i], false);
            frame.objects.push(x);
        }
        for (i, f) in self.scene.fixtures.iter().enumerate() {
            let x = self.believed_pose(f.idx_q, &f.base, &self.fixtures[i], false);
            frame.fixtures.push(x);
        }
        for g in 0..self.scene.grippers.len() {
            let x = self.gripper_pose(g, false);
            frame.grippers.push(x);
        }
        // The markers the executor compares with the arm: the grippers' and the objects'.
        let stamp = (self.grippers.iter().chain(&self.objects))
            .filter_map(|t| t.latest_stamp_s)
            .max_by(f64::total_cmp);
        frame.q_at_frame.clear();
        if let Some(q) = stamp.and_then(|s| self.history.at(s)) {
            frame.q_at_frame.extend_from_slice(q.as_slice());
        }
    }

    fn measure(&mut self) -> Measurements {
        self.receive();
        let objects = (self.scene.objects.iter().enumerate())
            .map(|(i, o)| self.believed_pose(o.idx_q, &o.base, &self.objects[i], true))
            .collect();
        let fixtures = (self.scene.fixtures.iter().enumerate())
            .map(|(i, f)| self.believed_pose(f.idx_q, &f.base, &self.fixtures[i], true))
            .collect();
        let grippers = (0..self.scene.grippers.len())
            .map(|g| self.gripper_pose(g, true))
            .collect();
        Measurements {
            t_s: self.time(),
            encoders: self.q.clone(),
            objects,
            fixtures,
            grippers,
            closures: self.closures.clone(),
            forces: self.forces.clone(),
        }
    }

    fn begin_segment(&mut self, _index: usize, _duration_s: f64) {
        self.reset_position();
        self.pacer.restart();
    }

    fn step(&mut self, v: &[f64], grippers: &[GripperCommand]) {
        if self.lost {
            self.publish_zero();
        } else {
            let dt_s = self.dt.as_secs_f64();
            for (k, j) in self.wiring.command_joints.iter().enumerate() {
                let vk = v.get(j.idx_v).copied().unwrap_or(0.0);
                self.command_msg.data[k] = match &mut self.position {
                    None => vk,
                    Some(p) => {
                        p[k] += vk * dt_s;
                        p[k]
                    }
                };
            }
            let _ = self.command.publish(self.command_msg.clone());
            let mut changed = false;
            for (r, g) in self.gripper_msg.data.iter_mut().zip(grippers) {
                let rate = match *g {
                    GripperCommand::Hold => 0.0,
                    GripperCommand::Close { speed } => speed.abs(),
                    GripperCommand::Open { speed } => -speed.abs(),
                };
                changed |= *r != rate;
                *r = rate;
            }
            let now = self.time();
            if changed || now - self.last_gripper_s >= GRIPPER_REPEAT_S {
                self.last_gripper_s = now;
                let _ = self.gripper_command.publish(self.gripper_msg.clone());
            }
        }
        self.pacer.wait(self.dt);
        self.receive();
        self.watchdog();
    }

    fn hold(&mut self) {
        self.reset_position();
        self.publish_zero();
    }

    fn object_pose(&self, oi: usize) -> Se3 {
        let o = &self.scene.objects[oi];
        self.believed_pose(o.idx_q, &o.base, &self.objects[oi], false)
    }

    fn objects_at_rest(&self) -> bool {
        true
    }

    fn events(&self) -> &[WorldEvent] {
        &self.events
    }

    fn kind(&self) -> &str {
        "ros2"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_marker_stamp_is_matched_to_the_nearest_joint_state_within_the_tolerance() {
        let mut h = History::new(1);
        assert!(h.at(0.0).is_none());
        // One joint state a millisecond, more than the history holds: the oldest are gone.
        for k in 0..(HISTORY + 10) {
            let t = k as f64 * 1e-3;
            h.push(t, &DVector::from_element(1, t));
        }
        let last = (HISTORY + 9) as f64 * 1e-3;
        assert!((h.at(last - 0.0104).unwrap()[0] - (last - 0.010)).abs() < 1e-12);
        assert!((h.at(last + 0.004).unwrap()[0] - last).abs() < 1e-12);
        assert!(h.at(last + 0.006).is_none());
        assert!(h.at(0.001).is_none(), "overwritten");
    }
}
