//! ROS 2 messages in CDR, as `ros2 bag record` stores them in MCAP: [`CdrWriter`] (plain CDR,
//! little endian), the message definitions ([`JOINT_STATE`], [`TF_MESSAGE`]) and the two
//! encoders the run log needs.
//!
//! Contract: a message starts with the 4-byte encapsulation header `00 01 00 00` (CDR, little
//! endian); every primitive is aligned to its own size counted from the end of that header;
//! a string is a `u32` length that counts the terminating NUL, its bytes and the NUL; a
//! sequence is a `u32` count and its elements (an empty sequence has no padding after the
//! count). A definition is the message's own `.msg` fields followed by every type it uses,
//! each after a line of 80 `=` and `MSG: <package>/msg/<Type>` (schema encoding `ros2msg`).
//! Times are `builtin_interfaces/msg/Time` (`sec`, `nanosec`) of the simulated clock.
//! The ROS 2 nodes send the same messages as serde types (`agimus-ros`); a test there checks
//! that both give the same bytes.

use crate::math::Se3;

/// The definitions of `std_msgs/msg/Header` and `builtin_interfaces/msg/Time`, as the
/// dependencies of a message that has a header (a literal, for `concat!`).
macro_rules! header_definitions {
    () => {
        concat!(
            "================================================================================\n",
            "MSG: std_msgs/msg/Header\n",
            "builtin_interfaces/Time stamp\n",
            "string frame_id\n",
            "================================================================================\n",
            "MSG: builtin_interfaces/msg/Time\n",
            "int32 sec\n",
            "uint32 nanosec\n",
        )
    };
}

/// Schema of `sensor_msgs/msg/JointState`, with its dependencies.
pub const JOINT_STATE: RosType = RosType {
    name: "sensor_msgs/msg/JointState",
    definition: concat!(
        "std_msgs/Header header\n",
        "string[] name\n",
        "float64[] position\n",
        "float64[] velocity\n",
        "float64[] effort\n",
        header_definitions!(),
    ),
};

/// Schema of `tf2_msgs/msg/TFMessage`, with its dependencies.
pub const TF_MESSAGE: RosType = RosType {
    name: "tf2_msgs/msg/TFMessage",
    definition: concat!(
        "geometry_msgs/TransformStamped[] transforms\n",
        "================================================================================\n",
        "MSG: geometry_msgs/msg/TransformStamped\n",
        "std_msgs/Header header\n",
        "string child_frame_id\n",
        "Transform transform\n",
        header_definitions!(),
        "================================================================================\n",
        "MSG: geometry_msgs/msg/Transform\n",
        "Vector3 translation\n",
        "Quaternion rotation\n",
        "================================================================================\n",
        "MSG: geometry_msgs/msg/Vector3\n",
        "float64 x\n",
        "float64 y\n",
        "float64 z\n",
        "================================================================================\n",
        "MSG: geometry_msgs/msg/Quaternion\n",
        "float64 x 0\n",
        "float64 y 0\n",
        "float64 z 0\n",
        "float64 w 1\n",
    ),
};

/// A ROS 2 message type: its name and concatenated definition (schema encoding `ros2msg`).
#[derive(Clone, Copy, Debug)]
pub struct RosType {
    /// `<package>/msg/<Type>`.
    pub name: &'static str,
    /// The `.msg` text with its dependencies.
    pub definition: &'static str,
}

/// Appends CDR (little endian) to a buffer it owns for the time of one message.
pub struct CdrWriter<'a> {
    buf: &'a mut Vec<u8>,
}

impl<'a> CdrWriter<'a> {
    /// Clears `buf` and writes the encapsulation header.
    pub fn new(buf: &'a mut Vec<u8>) -> Self {
        buf.clear();
        buf.extend_from_slice(&[0x00, 0x01, 0x00, 0x00]);
        CdrWriter { buf }
    }

    fn align(&mut self, size: usize) {
        let offset = self.buf.len() - 4;
        let padding = (size - offset % size) % size;
        self.buf.resize(self.buf.len() + padding, 0);
    }

    /// A `uint32`.
    pub fn u32(&mut self, x: u32) {
        self.align(4);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, x: i32) {
        self.align(4);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, x: f64) {
        self.align(8);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }

    /// A `string` (a NUL inside `s` would end it early for a reader: names never hold one).
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// The element count of a sequence; its elements follow.
    pub fn sequence(&mut self, len: usize) {
        self.u32(len as u32);
    }

    /// A `builtin_interfaces/msg/Time` of `t_s` seconds (negative times are written as 0).
    pub fn time(&mut self, t_s: f64) {
        let (sec, nanosec) = split_time(t_s);
        self.i32(sec);
        self.u32(nanosec);
    }

    /// A `geometry_msgs/msg/Transform` of `X_PC` (child in parent).
    pub fn transform(&mut self, x: &Se3) {
        let p = x.to_pose();
        for v in p.xyz.iter().chain(&p.quat_xyzw) {
            self.f64(*v);
        }
    }
}

/// Seconds and nanoseconds of a time (s), rounded to the nanosecond, clamped at 0.
pub fn split_time(t_s: f64) -> (i32, u32) {
    let ns = (t_s.max(0.0) * 1e9).round() as u64;
    ((ns / 1_000_000_000) as i32, (ns % 1_000_000_000) as u32)
}

/// Encodes a `sensor_msgs/msg/JointState` at `t_s` (empty `frame_id`, no velocities or
/// efforts) into `buf`: `names[k]` has position `positions[k]`.
pub fn encode_joint_state<'n>(
    buf: &mut Vec<u8>,
    t_s: f64,
    names: impl ExactSizeIterator<Item = &'n str>,
    positions: impl ExactSizeIterator<Item = f64>,
) {
    let mut w = CdrWriter::new(buf);
    w.time(t_s);
    w.string("");
    w.sequence(names.len());
    for n in names {
        w.string(n);
    }
    w.sequence(positions.len());
    for x in positions {
        w.f64(x);
    }
    w.sequence(0);
    w.sequence(0);
}

/// Encodes a `tf2_msgs/msg/TFMessage` at `t_s` into `buf`: one transform per
/// `(parent, child, X_PC)`.
pub fn encode_tf_message<'n>(
    buf: &mut Vec<u8>,
    t_s: f64,
    transforms: impl ExactSizeIterator<Item = (&'n str, &'n str, Se3)>,
) {
    let mut w = CdrWriter::new(buf);
    w.sequence(transforms.len());
    for (parent, child, x) in transforms {
        w.time(t_s);
        w.string(parent);
        w.string(child);
        w.transform(&x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_are_aligned_after_the_header() {
        let mut buf = Vec::new();
        let mut w = CdrWriter::new(&mut buf);
        w.u32(7);
        w.f64(1.5);
        w.string("ab");
        w.f64(-2.0);
        let mut expected = vec![0, 1, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0];
        expected.extend_from_slice(&1.5f64.to_le_bytes());
        expected.extend_from_slice(&[3, 0, 0, 0, b'a', b'b', 0, 0]); // to offset 24
        expected.extend_from_slice(&(-2.0f64).to_le_bytes());
        assert_eq!(buf, expected);
    }

    #[test]
    fn a_joint_state_has_the_documented_layout() {
        let mut buf = Vec::new();
        encode_joint_state(&mut buf, 1.25, ["j"].into_iter(), [0.5].into_iter());
        let mut expected = vec![0, 1, 0, 0];
        expected.extend_from_slice(&1i32.to_le_bytes());
        expected.extend_from_slice(&250_000_000u32.to_le_bytes());
        expected.extend_from_slice(&[1, 0, 0, 0, 0, 0, 0, 0]); // frame_id "" + padding
        expected.extend_from_slice(&[1, 0, 0, 0, 2, 0, 0, 0, b'j', 0, 0, 0]); // name ["j"]
        expected.extend_from_slice(&[1, 0, 0, 0]); // position: 1 element, at offset 28
        expected.extend_from_slice(&0.5f64.to_le_bytes());
        expected.extend_from_slice(&[0; 8]); // velocity [], effort []
        assert_eq!(buf, expected);
    }

    #[test]
    fn an_empty_sequence_of_doubles_has_no_padding() {
        let mut buf = Vec::new();
        encode_joint_state(&mut buf, 0.0, std::iter::empty(), std::iter::empty());
        // stamp 8, frame_id 5 + 3 padding, then four counts.
        assert_eq!(buf.len(), 4 + 8 + 8 + 16);
    }

    #[test]
    fn times_split_into_seconds_and_nanoseconds() {
        assert_eq!(split_time(0.0), (0, 0));
        assert_eq!(split_time(-1.0), (0, 0));
        assert_eq!(split_time(2.999_999_999_9), (3, 0));
        assert_eq!(split_time(12.000_001), (12, 1000));
    }

    #[test]
    fn a_transform_is_translation_then_quaternion() {
        let mut buf = Vec::new();
        encode_tf_message(
            &mut buf,
            0.0,
            [("world", "a", Se3::from_translation([1.0, 2.0, 3.0].into()))].into_iter(),
        );
        let tail: Vec<f64> = buf[buf.len() - 56..]
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(tail, [1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0]);
        // count 4, stamp 8, "world" 4 + 6, padding 2, "a" 4 + 2, padding 2 to offset 32.
        assert_eq!(buf.len(), 4 + 32 + 56);
    }
}
