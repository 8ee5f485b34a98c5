"""A ROS 2 peer that is not ours, on Cyclone DDS's Python binding: it plays a velocity-
controlled robot for `agimus serve` (tests/ros2_nodes.rs).

It publishes sensor_msgs/msg/JointState on rt/<joint_states> (positions integrated from
the commands it receives over the wall time elapsed), tf2_msgs/msg/TFMessage on rt/<tf> (fixed poses of the frames it
is given), and reads std_msgs/msg/Float64MultiArray commands on rt/<command> and
std_msgs/msg/String events on rt/<events>, every type declared here (and in ros2_types.py) from the standard ROS 2
definitions under its DDS name (`<pkg>::msg::dds_::<Type>_`). After `seconds` it stops and
prints one JSON object on stdout: what it received.

Usage: ros2_peer.py CONFIG.json. Exit status 2 when the cyclonedds module is missing.
"""

import json
import math
import sys
import time
from dataclasses import dataclass

try:
    from cyclonedds.core import Qos, Policy
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.idl import IdlStruct
    from cyclonedds.idl.types import float64, sequence, uint32
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    from ros2_types import Header, Quaternion, Time, Vector3
except ImportError as e:  # pragma: no cover - the test reports it
    print(f"the Python module cyclonedds is missing ({e})", file=sys.stderr)
    sys.exit(2)


@dataclass
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


@dataclass
class Transform(IdlStruct, typename="geometry_msgs::msg::dds_::Transform_"):
    translation: Vector3
    rotation: Quaternion


@dataclass
class TransformStamped(IdlStruct, typename="geometry_msgs::msg::dds_::TransformStamped_"):
    header: Header
    child_frame_id: str
    transform: Transform


@dataclass
class TFMessage(IdlStruct, typename="tf2_msgs::msg::dds_::TFMessage_"):
    transforms: sequence[TransformStamped]


@dataclass
class MultiArrayDimension(IdlStruct, typename="std_msgs::msg::dds_::MultiArrayDimension_"):
    label: str
    size: uint32
    stride: uint32


@dataclass
class MultiArrayLayout(IdlStruct, typename="std_msgs::msg::dds_::MultiArrayLayout_"):
    dim: sequence[MultiArrayDimension]
    data_offset: uint32


@dataclass
class Float64MultiArray(IdlStruct, typename="std_msgs::msg::dds_::Float64MultiArray_"):
    layout: MultiArrayLayout
    data: sequence[float64]


@dataclass
class String(IdlStruct, typename="std_msgs::msg::dds_::String_"):
    data: str


def dds_name(topic):
    return "rt" + (topic if topic.startswith("/") else "/" + topic)


def now():
    t = time.time()
    return Time(sec=int(t), nanosec=int((t - int(t)) * 1e9))


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        config = json.load(f)
    names = config["joints"]  # [name, position] in the state's order
    command_joints = config["command_joints"]
    position = {n: float(p) for n, p in names}
    participant = DomainParticipant(int(config["domain_id"]))
    reliable = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                   Policy.History.KeepLast(10))
    best_effort = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(5))
    js_writer = DataWriter(participant,
                           Topic(participant, dds_name(config["joint_states"]), JointState),
                           qos=best_effort)
    tf_writer = DataWriter(participant,
                           Topic(participant, dds_name(config["tf"]), TFMessage),
                           qos=best_effort)
    command_reader = DataReader(participant,
                                Topic(participant, dds_name(config["command"]), Float64MultiArray),
                                qos=reliable)
    events_reader = DataReader(participant,
                               Topic(participant, dds_name(config["events"]), String),
                               qos=reliable)
    dt = float(config["period_s"])
    end = time.monotonic() + float(config["seconds"])
    received = {"commands": 0, "lengths": [], "labels": [], "finite": True,
                "max_abs": 0.0, "events": [], "joint_states_sent": 0}
    velocity = {n: 0.0 for n in command_joints}
    next_tf = 0.0
    last = time.monotonic()
    while time.monotonic() < end:
        for msg in command_reader.take(N=100):
            if not isinstance(msg, Float64MultiArray):
                continue
            received["commands"] += 1
            if len(msg.data) not in received["lengths"]:
                received["lengths"].append(len(msg.data))
            for d in msg.layout.dim:
                if d.label not in received["labels"]:
                    received["labels"].append(d.label)
            for n, v in zip(command_joints, msg.data):
                if not math.isfinite(v):
                    received["finite"] = False
                    v = 0.0
                received["max_abs"] = max(received["max_abs"], abs(v))
                velocity[n] = v
        for msg in events_reader.take(N=100):
            if isinstance(msg, String):
                event = json.loads(msg.data).get("event")
                if event not in received["events"]:
                    received["events"].append(event)
        t = time.monotonic()
        for n in command_joints:
            position[n] += velocity[n] * (t - last)
        last = t
        stamp = now()
        js_writer.write(JointState(
            header=Header(stamp=stamp, frame_id=""),
            name=[n for n, _ in names],
            position=[position[n] for n, _ in names],
            velocity=[velocity.get(n, 0.0) for n, _ in names],
            effort=[]))
        received["joint_states_sent"] += 1
        if time.monotonic() >= next_tf:
            next_tf = time.monotonic() + 1.0 / 30.0
            tf_writer.write(TFMessage(transforms=[
                TransformStamped(
                    header=Header(stamp=stamp, frame_id=config["world_frame"]),
                    child_frame_id=child,
                    transform=Transform(translation=Vector3(*x[:3]),
                                        rotation=Quaternion(*x[3:])))
                for child, x in config["frames"].items()]))
        time.sleep(dt)
    print(json.dumps(received))


if __name__ == "__main__":
    main()
