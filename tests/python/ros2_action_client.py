"""A ROS 2 action client that is not ours, on Cyclone DDS's Python binding: it sends goals
to `agimus serve --goals` (tests/ros2_nodes.rs) on the agimus_msgs/action/ExecuteTask
action the way rmw_cyclonedds_cpp frames services (a request header of the client's id and
a sequence number before each request and reply), every type declared here from the ROS 2
definitions (ros/interfaces/agimus_msgs/action/ExecuteTask.action, unique_identifier_msgs,
builtin_interfaces, geometry_msgs, action_msgs; the common ones in ros2_types.py) under
its DDS name.

For each goal of the configuration: send it, wait for the send-goal reply, ask for its
result, collect the feedback until the result arrives; optionally cancel it once a feedback
message names a transition, and send another goal while it executes (which must be
refused). Prints one JSON object on stdout: per goal, whether it was accepted, its final
status, its result and the feedback seen.

Usage: ros2_action_client.py CONFIG.json. Exit status 2 when the cyclonedds module is
missing; 1 when a reply does not come in time.
"""

import json
import os
import random
import sys
import time
from dataclasses import dataclass

try:
    from cyclonedds.core import Qos, Policy
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.idl import IdlStruct
    from cyclonedds.idl.types import array, float64, int8, int64, sequence, uint8, uint32, uint64
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    from ros2_types import Point, Pose, Quaternion, Time
except ImportError as e:  # pragma: no cover - the test reports it
    print(f"the Python module cyclonedds is missing ({e})", file=sys.stderr)
    sys.exit(2)

PKG = "agimus_msgs::action::dds_::ExecuteTask"
STATUS = {0: "unknown", 1: "accepted", 2: "executing", 3: "canceling", 4: "succeeded",
          5: "canceled", 6: "aborted"}


@dataclass
class UUID(IdlStruct, typename="unique_identifier_msgs::msg::dds_::UUID_"):
    uuid: array[uint8, 16]


@dataclass
class Goal(IdlStruct, typename=PKG + "_Goal_"):
    state: str
    joint_names: sequence[str]
    joint_positions: sequence[float64]
    object_names: sequence[str]
    object_poses: sequence[Pose]


@dataclass
class Result(IdlStruct, typename=PKG + "_Result_"):
    success: bool
    message: str
    visited_states: sequence[str]
    transitions: sequence[str]
    replans: uint32


@dataclass
class Feedback(IdlStruct, typename=PKG + "_Feedback_"):
    stage: str
    segment: uint32
    segments: uint32
    transition: str


# rmw_cyclonedds_cpp's request header (client id, sequence number) opens every request and
# reply of a service.
@dataclass
class SendGoalRequest(IdlStruct, typename=PKG + "_SendGoal_Request_"):
    client: uint64
    seq: int64
    goal_id: UUID
    goal: Goal


@dataclass
class SendGoalResponse(IdlStruct, typename=PKG + "_SendGoal_Response_"):
    client: uint64
    seq: int64
    accepted: bool
    stamp: Time


@dataclass
class GetResultRequest(IdlStruct, typename=PKG + "_GetResult_Request_"):
    client: uint64
    seq: int64
    goal_id: UUID


@dataclass
class GetResultResponse(IdlStruct, typename=PKG + "_GetResult_Response_"):
    client: uint64
    seq: int64
    status: int8
    result: Result


@dataclass
class GoalInfo(IdlStruct, typename="action_msgs::msg::dds_::GoalInfo_"):
    goal_id: UUID
    stamp: Time


@dataclass
class CancelGoalRequest(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Request_"):
    client: uint64
    seq: int64
    goal_info: GoalInfo


@dataclass
class CancelGoalResponse(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Response_"):
    client: uint64
    seq: int64
    return_code: int8
    goals_canceling: sequence[GoalInfo]


@dataclass
class FeedbackMessage(IdlStruct, typename=PKG + "_FeedbackMessage_"):
    goal_id: UUID
    feedback: Feedback


class Service:
    """One service of the action: a request writer and a reply reader."""

    def __init__(self, participant, base, name, request, response, client):
        qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                  Policy.Durability.Volatile, Policy.History.KeepLast(10))
        self.writer = DataWriter(participant,
                                 Topic(participant, f"rq{base}/{name}Request", request), qos=qos)
        self.reader = DataReader(participant,
                                 Topic(participant, f"rr{base}/{name}Reply", response), qos=qos)
        self.client = client
        self.seq = 0

    def ready(self):
        return (len(self.writer.get_matched_subscriptions()) > 0
                and len(self.reader.get_matched_publications()) > 0)

    def send(self, make):
        self.seq += 1
        self.writer.write(make(self.client, self.seq))
        return self.seq

    def replies(self, seq):
        return [r for r in self.reader.take(N=100)
                if getattr(r, "client", None) == self.client and r.seq == seq]


def goal_of(spec):
    return Goal(
        state=spec.get("state", ""),
        joint_names=[n for n, _ in spec.get("joints", [])],
        joint_positions=[float(v) for _, v in spec.get("joints", [])],
        object_names=[n for n, _ in spec.get("poses", [])],
        object_poses=[Pose(Point(*p[:3]), Quaternion(*p[3:])) for _, p in spec.get("poses", [])],
    )


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        config = json.load(f)
    participant = DomainParticipant(int(config["domain_id"]))
    action = config["action"]
    base = action if action.startswith("/") else "/" + action
    base += "/_action"
    client = random.Random(os.getpid()).getrandbits(63)
    send_goal = Service(participant, base, "send_goal", SendGoalRequest, SendGoalResponse, client)
    get_result = Service(participant, base, "get_result", GetResultRequest, GetResultResponse,
                         client)
    cancel = Service(participant, base, "cancel_goal", CancelGoalRequest, CancelGoalResponse,
                     client)
    feedback = DataReader(participant, Topic(participant, f"rt{base}/feedback", FeedbackMessage),
                          qos=Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                                  Policy.History.KeepLast(100)))
    deadline = time.monotonic() + float(config["discovery_s"])
    while not (send_goal.ready() and get_result.ready() and cancel.ready()):
        if time.monotonic() > deadline:
            print("the action server was not discovered in time", file=sys.stderr)
            sys.exit(1)
        time.sleep(0.05)
    rng = random.Random(7)
    outcomes = []

    def wait(service, seq, until):
        while time.monotonic() < until:
            replies = service.replies(seq)
            if replies:
                return replies[0]
            time.sleep(0.002)
        return None

    def submit(spec):
        goal_id = UUID(uuid=[rng.randrange(256) for _ in range(16)])
        seq = send_goal.send(lambda c, s: SendGoalRequest(c, s, goal_id, goal_of(spec)))
        reply = wait(send_goal, seq, time.monotonic() + 10.0)
        if reply is None:
            print("no reply to a goal within 10 s", file=sys.stderr)
            sys.exit(1)
        return goal_id, reply.accepted

    for spec in config["goals"]:
        goal_id, accepted = submit(spec)
        outcome = {"accepted": accepted, "feedback": [], "status": None, "result": None}
        outcomes.append(outcome)
        if not accepted:
            continue
        seq = get_result.send(lambda c, s: GetResultRequest(c, s, goal_id))
        until = time.monotonic() + float(config["goal_timeout_s"])
        canceled = False
        while time.monotonic() < until:
            for m in feedback.take(N=100):
                if isinstance(m, FeedbackMessage) and list(m.goal_id.uuid) == list(goal_id.uuid):
                    fb = m.feedback
                    outcome["feedback"].append([fb.stage, fb.segment, fb.segments, fb.transition])
                    if spec.get("cancel_at_transition") and fb.transition and not canceled:
                        canceled = True
                        _, busy_accepted = submit({})
                        outcome["second_goal_accepted"] = busy_accepted
                        cseq = cancel.send(lambda c, s: CancelGoalRequest(
                            c, s, GoalInfo(goal_id, Time(0, 0))))
                        creply = wait(cancel, cseq, time.monotonic() + 10.0)
                        outcome["cancel_return_code"] = (None if creply is None
                                                         else creply.return_code)
            replies = get_result.replies(seq)
            if replies:
                r = replies[0]
                outcome["status"] = STATUS.get(r.status, str(r.status))
                outcome["result"] = {
                    "success": r.result.success,
                    "message": r.result.message,
                    "visited_states": list(r.result.visited_states),
                    "transitions": list(r.result.transitions),
                    "replans": r.result.replans,
                }
                break
            time.sleep(0.002)
        if outcome["status"] is None:
            print("no result within the goal's timeout", file=sys.stderr)
            print(json.dumps({"goals": outcomes}))
            sys.exit(1)
    print(json.dumps({"goals": outcomes}))


if __name__ == "__main__":
    main()
