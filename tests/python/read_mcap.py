"""Reads a run.mcap with readers that are not agimus's own and prints what it found as JSON.

- the `mcap` package reads every record with its CRCs checked and lists the schemas;
- `rosbags` deserialises every ROS 2 message (CDR) with the standard ROS 2 Humble message
  definitions of its typestore, and `mcap-ros2-support` with the definition text the file
  carries: the two must agree;
- `mcap-protobuf-support` decodes the Foxglove messages with the descriptors in the file.

Exit status 0 when the file reads and its content is consistent (joint names in every joint
state, header stamps equal to log times, the scene's frames all published); 2 when a module
is missing (the caller decides whether that is a failure); 1 otherwise, with the reason.

Usage: python3 read_mcap.py RUN.mcap
"""

import json
import sys

try:
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory
    from mcap_ros2.decoder import DecoderFactory as Ros2DecoderFactory
    from rosbags.typesys import Stores, get_typestore
except ImportError as e:  # the caller reports which module is missing
    print(f"missing module: {e.name}", file=sys.stderr)
    sys.exit(2)

ROS2_SCHEMAS = {"sensor_msgs/msg/JointState", "tf2_msgs/msg/TFMessage"}
REQUIRED_SCHEMAS = ROS2_SCHEMAS | {
    "foxglove.FrameTransforms",
    "foxglove.SceneUpdate",
    "foxglove.Log",
}


def fail(why):
    print(why, file=sys.stderr)
    sys.exit(1)


def stamp_ns(header):
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def main(path):
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    ros2 = Ros2DecoderFactory()
    protobuf = ProtobufDecoderFactory()
    decoders = {}
    counts = {}
    joint_names = None
    tf_first = {}
    tf_moved = set()
    tf_children = set()
    static_children = set()
    scene_frames = set()
    entities = 0
    primitives = 0
    logs = []
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        if summary is None:
            fail("no summary section")
        schemas = sorted({s.name for s in summary.schemas.values()})
        missing = REQUIRED_SCHEMAS - set(schemas)
        if missing:
            fail(f"schemas missing: {sorted(missing)} (found {schemas})")
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            key = channel.id
            if key not in decoders:
                factory = ros2 if channel.message_encoding == "cdr" else protobuf
                decoders[key] = factory.decoder_for(channel.message_encoding, schema)
                if decoders[key] is None:
                    fail(f"no decoder for {channel.topic} ({channel.message_encoding})")
            decoded = decoders[key](message.data)
            if schema.name in ROS2_SCHEMAS:
                if channel.message_encoding != "cdr" or schema.encoding != "ros2msg":
                    fail(f"{channel.topic}: {channel.message_encoding}/{schema.encoding}")
                standard = typestore.deserialize_cdr(message.data, schema.name)
            if schema.name == "sensor_msgs/msg/JointState":
                names = list(standard.name)
                if not names or len(names) != len(standard.position):
                    fail(f"joint state with {len(names)} names, {len(standard.position)} positions")
                if list(decoded.name) != names or list(decoded.position) != list(standard.position):
                    fail("mcap-ros2-support and rosbags disagree on a joint state")
                if stamp_ns(standard.header) != message.log_time:
                    fail(f"stamp {stamp_ns(standard.header)} != log time {message.log_time}")
                if joint_names is None:
                    joint_names = names
                elif names != joint_names:
                    fail("joint names changed between messages")
            elif schema.name == "tf2_msgs/msg/TFMessage":
                if len(decoded.transforms) != len(standard.transforms):
                    fail("mcap-ros2-support and rosbags disagree on a TF message")
                for t in standard.transforms:
                    if stamp_ns(t.header) != message.log_time:
                        fail("a transform's stamp differs from its log time")
                    q = t.transform.rotation
                    if abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) > 1e-6:
                        fail(f"{t.child_frame_id}: rotation is not a unit quaternion")
                    v = t.transform.translation
                    pose = (v.x, v.y, v.z, q.x, q.y, q.z, q.w)
                    child = t.child_frame_id
                    tf_children.add(child)
                    first = tf_first.setdefault(child, pose)
                    if max(abs(a - b) for a, b in zip(first, pose)) > 1e-3:
                        tf_moved.add(child)
            elif schema.name == "foxglove.FrameTransforms":
                for t in decoded.transforms:
                    static_children.add(t.child_frame_id)
            elif schema.name == "foxglove.SceneUpdate":
                for e in decoded.entities:
                    entities += 1
                    scene_frames.add(e.frame_id)
                    primitives += (
                        len(e.cubes) + len(e.spheres) + len(e.cylinders) + len(e.triangles)
                    )
            elif schema.name == "foxglove.Log":
                logs.append({"topic": channel.topic, "level": decoded.level, "message": decoded.message})
    unplaced = scene_frames - tf_children - static_children
    if unplaced:
        fail(f"scene entities in frames no transform places: {sorted(unplaced)}")
    print(
        json.dumps(
            {
                "schemas": schemas,
                "counts": counts,
                "joint_names": joint_names or [],
                "tf_frames": sorted(tf_children),
                "moving_frames": sorted(tf_moved),
                "static_frames": sorted(static_children),
                "scene_entities": entities,
                "scene_primitives": primitives,
                "logs": logs,
            }
        )
    )


if __name__ == "__main__":
    if len(sys.argv) != 2:
        fail(__doc__)
    main(sys.argv[1])
