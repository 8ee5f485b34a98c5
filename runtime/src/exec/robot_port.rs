//! [`RobotPort`]: the robot and its sensors as the supervisor sees them — the encoders, the
//! grip forces, the camera's marker readings, and a command per control period.
//!
//! Two implementations: [`SimRobot`], the simulated world read through the simulated sensors
//! (what `agimus run` executes in), and a robot reached over a middleware (the ROS 2 node of
//! `agimus serve`, outside this crate). The supervisor and the controllers are the same for
//! both: only this port differs.
//!
//! Contract: [`RobotPort::step`] sends one command (a velocity for every tangent coordinate,
//! the objects' and fixtures' entries ignored, and one command per scene gripper) and returns
//! after one control period, the encoders and forces then read at its end; [`RobotPort::time`]
//! is the robot's clock (s since the start of the run: simulated time, or wall time for a
//! real robot). A robot that stops answering reports a `WorldEventKind::RobotLost` event,
//! after which every command it is sent is a zero velocity. [`RobotPort::hold`] keeps the
//! robot still while the supervisor estimates or plans (a velocity-controlled robot keeps its
//! last command otherwise). Conventions: SI units, poses `X_WF`, scene orders.

use nalgebra::DVector;

use super::{CameraFrame, MarkerSensor, Measurements, Scene, SimWorld, TickTimes, WorldEvent};
use crate::math::Se3;

/// The robot, its sensors and its world as the supervisor reads and commands them.
pub trait RobotPort {
    /// The scene (objects, fixtures, grippers, handles) the robot works in.
    fn scene(&self) -> &Scene;
    /// The robot's clock (s since the start of the run).
    fn time(&self) -> f64;
    /// The encoders: the whole configuration vector; only the robots' coordinates are
    /// meaningful.
    fn q(&self) -> &DVector<f64>;
    /// Gripper `g`'s grip force (N).
    fn gripper_force(&self, g: usize) -> f64;
    /// The rate of the camera frames (Hz).
    fn camera_rate_hz(&self) -> f64;
    /// Writes the latest camera frame into `frame` (resized to the scene).
    fn camera_frame(&mut self, frame: &mut CameraFrame);
    /// One snapshot of every sensor, averaged as an estimate needs.
    fn measure(&mut self) -> Measurements;
    /// Executed segment `index` starts now and lasts about `duration_s`.
    fn begin_segment(&mut self, index: usize, duration_s: f64);
    /// Sends one command and returns one control period later (see the module contract).
    fn step(&mut self, v: &[f64], grippers: &[super::GripperCommand]);
    /// Keeps the robot still (zero velocity, grippers as they are) while nothing is executed.
    fn hold(&mut self);
    /// The best known pose of object `oi` (the truth in simulation, the tracker's latest
    /// reading on a real robot): what the logs and the final errors show.
    fn object_pose(&self, oi: usize) -> Se3;
    /// Whether every object is held or at rest.
    fn objects_at_rest(&self) -> bool;
    /// What happened in the world so far, in time order.
    fn events(&self) -> &[WorldEvent];
    /// What the robot is, for the report: `physical`, `kinematic`, or the middleware's name.
    fn kind(&self) -> &str;
    /// Wall time of the dynamics steps (a physical simulation only).
    fn physics_step_times(&self) -> Option<TickTimes> {
        None
    }
    /// The injected faults that had no effect (a simulation only).
    fn faults_without_effect(&self) -> Vec<String> {
        Vec::new()
    }
}

/// The simulated world read through the simulated sensors.
pub struct SimRobot {
    /// The world.
    pub world: SimWorld,
    /// Its sensors.
    pub sensor: MarkerSensor,
}

impl RobotPort for SimRobot {
    fn scene(&self) -> &Scene {
        self.world.scene()
    }
    fn time(&self) -> f64 {
        self.world.time()
    }
    fn q(&self) -> &DVector<f64> {
        self.world.q()
    }
    fn gripper_force(&self, g: usize) -> f64 {
        self.world.gripper_force(g)
    }
    fn camera_rate_hz(&self) -> f64 {
        self.sensor.settings().camera_rate_hz
    }
    fn camera_frame(&mut self, frame: &mut CameraFrame) {
        self.sensor.camera_frame(&mut self.world, frame);
    }
    fn measure(&mut self) -> Measurements {
        self.sensor.measure(&mut self.world)
    }
    fn begin_segment(&mut self, index: usize, duration_s: f64) {
        self.world.begin_segment(index, duration_s);
    }
    fn step(&mut self, v: &[f64], grippers: &[super::GripperCommand]) {
        self.world.step(v, grippers);
    }
    fn hold(&mut self) {
        // The simulated robot moves only when stepped.
    }
    fn object_pose(&self, oi: usize) -> Se3 {
        self.world.object_pose(oi)
    }
    fn objects_at_rest(&self) -> bool {
        self.world.objects_at_rest()
    }
    fn events(&self) -> &[WorldEvent] {
        self.world.events()
    }
    fn kind(&self) -> &str {
        if self.world.is_physical() {
            "physical"
        } else {
            "kinematic"
        }
    }
    fn physics_step_times(&self) -> Option<TickTimes> {
        self.world.physics_step_times()
    }
    fn faults_without_effect(&self) -> Vec<String> {
        self.world.faults_without_effect()
    }
}
