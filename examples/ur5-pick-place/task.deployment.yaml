# Deployment of the UR5 pick-and-place on ROS 2, read by `agimus serve` and `agimus
# sim-robot` (found next to task.yaml by its name). It wires the task to a UR5 driven by
# ur_robot_driver with its forward velocity controller active, a gripper controller taking
# one closure rate per gripper, and a fiducial tracker publishing the box on /tf.
version: 1
namespace: ""                   # the nodes' namespace; relative topic names are under it
# domain_id: 0                  # default: ROS_DOMAIN_ID, else 0
loopback_only: false            # true: one machine only (discovery and data on 127.0.0.1)
joints:                         # the model's joint names -> the driver's
  ur5/shoulder_pan_joint: shoulder_pan_joint
  ur5/shoulder_lift_joint: shoulder_lift_joint
  ur5/elbow_joint: elbow_joint
  ur5/wrist_1_joint: wrist_1_joint
  ur5/wrist_2_joint: wrist_2_joint
  ur5/wrist_3_joint: wrist_3_joint
# the order of forward_velocity_controller's `joints` parameter
command_joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint,
                 wrist_2_joint, wrist_3_joint]
topics:
  joint_states: /joint_states
  tracked_poses: /tf
  velocity_command: /forward_velocity_controller/commands
  gripper_command: /gripper_controller/commands
  gripper_state: /gripper_controller/state
qos:
  sensors: {reliability: best_effort, depth: 5}
  commands: {reliability: reliable, depth: 1}
world_frame: world              # the tracker's fixed frame (the robot's base_link here)
frames:                         # the task's bodies -> the tracker's frame names
  box: box
watchdog_ms: 100                # no joint states for this long: zero velocity, run stopped
# command_interface: velocity   # or position (a forward position controller, topics.position_command)
# rmw_implementation: rmw_fastrtps_cpp   # the peers' middleware (services and actions); default RMW_IMPLEMENTATION
connect_timeout_ms: 20000
