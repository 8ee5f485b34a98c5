//! [`joint_trajectories`]: a plan as ROS 2 `trajectory_msgs/msg/JointTrajectory` messages in
//! JSON, one per robot (`agimus plan --export joint-trajectory`).
//!
//! A robot is a body of the model that is not an object and has joints with one coordinate
//! (revolute, continuous, prismatic; not mimic joints). Its message names those joints
//! (`<robot>/<joint>`, model order) and has one point per plan sample: positions (rad, m),
//! velocities (rad/s, m/s) and `time_from_start` from the start of the plan; a sample at the
//! time of the previous one (segments share their junction) is left out, so times increase
//! strictly. The header is empty (stamp 0, no frame): the trajectory starts when executed.

use serde::Serialize;

use super::ros2_cdr::split_time;
use crate::model::Model;
use crate::planner::Plan;

/// `builtin_interfaces/msg/Time` and `Duration` (same fields).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RosTime {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds (< 10⁹).
    pub nanosec: u32,
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RosHeader {
    /// Stamp.
    pub stamp: RosTime,
    /// Frame.
    pub frame_id: String,
}

/// `trajectory_msgs/msg/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointTrajectoryPoint {
    /// One per joint name (rad, m).
    pub positions: Vec<f64>,
    /// One per joint name (rad/s, m/s).
    pub velocities: Vec<f64>,
    /// Empty: the plan does not give them.
    pub accelerations: Vec<f64>,
    /// Empty.
    pub effort: Vec<f64>,
    /// Time from the start of the plan.
    pub time_from_start: RosTime,
}

/// `trajectory_msgs/msg/JointTrajectory`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointTrajectory {
    /// Empty header.
    pub header: RosHeader,
    /// The robot's joints.
    pub joint_names: Vec<String>,
    /// The points.
    pub points: Vec<JointTrajectoryPoint>,
}

/// One trajectory per robot of `model` (bodies named in `objects` are not robots), in
/// body order, with the robot's name.
///
/// # Panics
/// If the plan's configurations or velocities do not have the model's sizes.
pub fn joint_trajectories(
    plan: &Plan,
    model: &Model,
    objects: &[&str],
) -> Vec<(String, JointTrajectory)> {
    let mut out = Vec::new();
    for (b, body) in model.bodies().iter().enumerate() {
        if objects.contains(&body.name.as_str()) {
            continue;
        }
        let joints: Vec<_> = (model.joints().iter())
            .filter(|j| j.body.index() == b && j.nq == 1)
            .collect();
        if joints.is_empty() {
            continue;
        }
        let mut points: Vec<JointTrajectoryPoint> = Vec::new();
        let mut last_t = f64::NEG_INFINITY;
        for s in plan.segments.iter().flat_map(|s| &s.samples) {
            assert!(s.q.len() == model.nq() && s.v.len() == model.nv());
            if s.t <= last_t {
                continue;
            }
            last_t = s.t;
            let (sec, nanosec) = split_time(s.t);
            points.push(JointTrajectoryPoint {
                positions: joints.iter().map(|j| s.q[j.idx_q]).collect(),
                velocities: joints.iter().map(|j| s.v[j.idx_v]).collect(),
                accelerations: Vec::new(),
                effort: Vec::new(),
                time_from_start: RosTime { sec, nanosec },
            });
        }
        let trajectory = JointTrajectory {
            header: RosHeader {
                stamp: RosTime { sec: 0, nanosec: 0 },
                frame_id: String::new(),
            },
            joint_names: joints.iter().map(|j| j.name.clone()).collect(),
            points,
        };
        out.push((body.name.clone(), trajectory));
    }
    out
}
