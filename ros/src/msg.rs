//! The ROS 2 messages the nodes exchange, as serde types whose CDR form is the standard
//! definitions' (`sensor_msgs/msg/JointState`, `tf2_msgs/msg/TFMessage`,
//! `geometry_msgs/msg/PoseStamped`,
//! `std_msgs/msg/Float64MultiArray`, `std_msgs/msg/String`): fields in the `.msg` order,
//! `string` as a UTF-8 string, `T[]` as a sequence. The type names are the runtime's
//! ([`agimus_runtime::exec::output::ros2_cdr`], which also writes them into the MCAP log);
//! [`type_name`] turns one into the DDS form ros2-client announces.
//!
//! Conventions: times `builtin_interfaces/Time` (s and ns since the Unix epoch on the wire);
//! poses `X_WF` with translations in m and quaternions (x, y, z, w).

use agimus_runtime::exec::output::ros2_cdr::{split_time, RosType, JOINT_STATE, TF_MESSAGE};
use agimus_runtime::math::Se3;
use ros2_client::{Message, MessageTypeName};
use serde::{Deserialize, Serialize};

/// `std_msgs/msg/Float64MultiArray`.
pub const FLOAT64_MULTI_ARRAY: &str = "std_msgs/msg/Float64MultiArray";
/// `std_msgs/msg/String`.
pub const STRING: &str = "std_msgs/msg/String";

/// The ros2-client type name of `<package>/msg/<Type>`.
pub fn type_name(full: &str) -> MessageTypeName {
    let mut parts = full.split('/');
    let package = parts.next().unwrap_or_default();
    let name = parts.next_back().unwrap_or_default();
    MessageTypeName::new(package, name)
}

/// The type name of a runtime message definition.
pub fn ros_type_name(t: &RosType) -> MessageTypeName {
    type_name(t.name)
}

/// The type names of the messages this crate sends, for the DDS topics.
pub fn joint_state_type() -> MessageTypeName {
    ros_type_name(&JOINT_STATE)
}

/// `tf2_msgs/msg/TFMessage`.
pub fn tf_message_type() -> MessageTypeName {
    ros_type_name(&TF_MESSAGE)
}

/// `builtin_interfaces/msg/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Time {
    /// `t_s` seconds.
    pub fn from_secs(t_s: f64) -> Time {
        let (sec, nanosec) = split_time(t_s);
        Time { sec, nanosec }
    }

    /// The wall clock now (since the Unix epoch).
    pub fn now() -> Time {
        let d = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        Time {
            sec: d.as_secs().min(i32::MAX as u64) as i32,
            nanosec: d.subsec_nanos(),
        }
    }

    /// As seconds.
    pub fn as_secs(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Stamp.
    pub stamp: Time,
    /// Frame.
    pub frame_id: String,
}

/// `sensor_msgs/msg/JointState`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Stamp (the time of the reading).
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions (rad or m).
    pub position: Vec<f64>,
    /// Velocities (rad/s or m/s).
    pub velocity: Vec<f64>,
    /// Efforts (N·m or N).
    pub effort: Vec<f64>,
}
impl Message for JointState {}

/// `geometry_msgs/msg/Vector3`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// `geometry_msgs/msg/Transform`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation (m).
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}

impl Transform {
    /// The transform of `x`.
    pub fn from_se3(x: &Se3) -> Transform {
        let q = x.quaternion_xyzw();
        Transform {
            translation: Vector3 {
                x: x.translation.x,
                y: x.translation.y,
                z: x.translation.z,
            },
            rotation: Quaternion {
                x: q[0],
                y: q[1],
                z: q[2],
                w: q[3],
            },
        }
    }

    /// The placement it describes (its quaternion normalised), or `None` when the
    /// quaternion is not finite or is zero.
    pub fn to_se3(&self) -> Option<Se3> {
        let r = self.rotation;
        let t = self.translation;
        let n = (r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w).sqrt();
        if !(n.is_finite() && n > 1e-9 && t.x.is_finite() && t.y.is_finite() && t.z.is_finite()) {
            return None;
        }
        Some(Se3::from_quaternion_xyzw(
            [r.x / n, r.y / n, r.z / n, r.w / n],
            nalgebra::Vector3::new(t.x, t.y, t.z),
        ))
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m; a `geometry_msgs/Point`, the same fields as `Vector3`).
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl Pose {
    /// The placement it describes, as [`Transform::to_se3`].
    pub fn to_se3(&self) -> Option<Se3> {
        Transform {
            translation: self.position,
            rotation: self.orientation,
        }
        .to_se3()
    }

    /// The pose of `x`.
    pub fn from_se3(x: &Se3) -> Pose {
        let t = Transform::from_se3(x);
        Pose {
            position: t.translation,
            orientation: t.rotation,
        }
    }
}

/// `geometry_msgs/msg/PoseStamped`.
pub const POSE_STAMPED: &str = "geometry_msgs/msg/PoseStamped";

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and the frame the pose is in.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}
impl Message for PoseStamped {}

/// `geometry_msgs/msg/TransformStamped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Stamp and parent frame.
    pub header: Header,
    /// Child frame.
    pub child_frame_id: String,
    /// `X_parent,child`.
    pub transform: Transform,
}

/// `tf2_msgs/msg/TFMessage`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}
impl Message for TfMessage {}

/// `std_msgs/msg/MultiArrayDimension`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// Label.
    pub label: String,
    /// Size.
    pub size: u32,
    /// Stride.
    pub stride: u32,
}

/// `std_msgs/msg/MultiArrayLayout`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// Dimensions.
    pub dim: Vec<MultiArrayDimension>,
    /// Offset of the first element.
    pub data_offset: u32,
}

/// `std_msgs/msg/Float64MultiArray`: what ros2_control's forward command controllers take.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64MultiArray {
    /// Layout (empty for a flat command).
    pub layout: MultiArrayLayout,
    /// Values.
    pub data: Vec<f64>,
}
impl Message for Float64MultiArray {}

impl Float64MultiArray {
    /// A flat array of `n` zeros, its one dimension labelled `label`.
    pub fn labelled(label: &str, n: usize) -> Float64MultiArray {
        Float64MultiArray {
            layout: MultiArrayLayout {
                dim: vec![MultiArrayDimension {
                    label: label.to_string(),
                    size: n as u32,
                    stride: n as u32,
                }],
                data_offset: 0,
            },
            data: vec![0.0; n],
        }
    }
}

/// `std_msgs/msg/String`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}
impl Message for StringMsg {}

#[cfg(test)]
mod tests {
    //! The MCAP log writes these messages with the runtime's own CDR encoder; the nodes send
    //! them as these serde types through ros2-client's CDR serializer. The bytes must agree.

    use super::*;
    use agimus_runtime::exec::output::ros2_cdr::{encode_joint_state, encode_tf_message};
    use nalgebra::{UnitQuaternion, Vector3 as V3};

    /// The serde form of `message` as a ROS 2 node sends it: the CDR little-endian
    /// encapsulation header, then the message.
    fn wire<T: Serialize>(message: &T) -> Vec<u8> {
        let mut bytes = vec![0x00, 0x01, 0x00, 0x00];
        bytes.extend(cdr_encoding::to_vec::<_, byteorder::LittleEndian>(message).unwrap());
        bytes
    }

    #[test]
    fn the_log_writes_a_joint_state_as_the_node_sends_it() {
        let names = ["ur5/shoulder_pan_joint", "ur5/elbow_joint", "j"];
        let positions = [0.25, -1.5, 3.0];
        for t_s in [0.0, 1.25, 17.000_000_3] {
            let mut logged = Vec::new();
            encode_joint_state(&mut logged, t_s, names.into_iter(), positions.into_iter());
            let sent = JointState {
                header: Header {
                    stamp: Time::from_secs(t_s),
                    frame_id: String::new(),
                },
                name: names.iter().map(|n| n.to_string()).collect(),
                position: positions.to_vec(),
                velocity: Vec::new(),
                effort: Vec::new(),
            };
            assert_eq!(logged, wire(&sent), "t = {t_s}");
        }
    }

    #[test]
    fn the_log_writes_a_tf_message_as_the_node_sends_it() {
        let r = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
        let x = Se3::new(*r.to_rotation_matrix().matrix(), V3::new(0.1, -2.0, 0.75));
        let frames = [
            ("world", "box", x),
            ("box", "handle_frame", Se3::identity()),
        ];
        let t_s = 2.5;
        let mut logged = Vec::new();
        encode_tf_message(&mut logged, t_s, frames.into_iter());
        let sent = TfMessage {
            transforms: frames
                .iter()
                .map(|(parent, child, x)| TransformStamped {
                    header: Header {
                        stamp: Time::from_secs(t_s),
                        frame_id: parent.to_string(),
                    },
                    child_frame_id: child.to_string(),
                    transform: Transform::from_se3(x),
                })
                .collect(),
        };
        assert_eq!(logged, wire(&sent));
    }
}
