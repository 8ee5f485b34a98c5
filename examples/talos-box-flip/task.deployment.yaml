# Deployment of the Talos box flip on ROS 2, read by `agimus serve` and `agimus sim-robot`
# (found next to task.yaml by its name). It wires the task to a ros2_control Talos: a joint
# group velocity controller over the 30 arm, leg, torso and head joints, a gripper
# controller taking one closure rate per gripper, a state estimator publishing the base
# (`base_link`) on /tf, and a fiducial tracker publishing the box and the table on /tf.
version: 1
namespace: ""
loopback_only: false
joints:                         # the model's joint names -> the robot's
  talos/leg_left_1_joint: leg_left_1_joint
  talos/leg_left_2_joint: leg_left_2_joint
  talos/leg_left_3_joint: leg_left_3_joint
  talos/leg_left_4_joint: leg_left_4_joint
  talos/leg_left_5_joint: leg_left_5_joint
  talos/leg_left_6_joint: leg_left_6_joint
  talos/leg_right_1_joint: leg_right_1_joint
  talos/leg_right_2_joint: leg_right_2_joint
  talos/leg_right_3_joint: leg_right_3_joint
  talos/leg_right_4_joint: leg_right_4_joint
  talos/leg_right_5_joint: leg_right_5_joint
  talos/leg_right_6_joint: leg_right_6_joint
  talos/torso_1_joint: torso_1_joint
  talos/torso_2_joint: torso_2_joint
  talos/arm_left_1_joint: arm_left_1_joint
  talos/arm_left_2_joint: arm_left_2_joint
  talos/arm_left_3_joint: arm_left_3_joint
  talos/arm_left_4_joint: arm_left_4_joint
  talos/arm_left_5_joint: arm_left_5_joint
  talos/arm_left_6_joint: arm_left_6_joint
  talos/arm_left_7_joint: arm_left_7_joint
  talos/arm_right_1_joint: arm_right_1_joint
  talos/arm_right_2_joint: arm_right_2_joint
  talos/arm_right_3_joint: arm_right_3_joint
  talos/arm_right_4_joint: arm_right_4_joint
  talos/arm_right_5_joint: arm_right_5_joint
  talos/arm_right_6_joint: arm_right_6_joint
  talos/arm_right_7_joint: arm_right_7_joint
  talos/gripper_left_joint: gripper_left_joint
  talos/gripper_right_joint: gripper_right_joint
  talos/head_1_joint: head_1_joint
  talos/head_2_joint: head_2_joint
# the order of the velocity controller's `joints` parameter (the grippers are not in it)
command_joints:
  - leg_left_1_joint
  - leg_left_2_joint
  - leg_left_3_joint
  - leg_left_4_joint
  - leg_left_5_joint
  - leg_left_6_joint
  - leg_right_1_joint
  - leg_right_2_joint
  - leg_right_3_joint
  - leg_right_4_joint
  - leg_right_5_joint
  - leg_right_6_joint
  - torso_1_joint
  - torso_2_joint
  - arm_left_1_joint
  - arm_left_2_joint
  - arm_left_3_joint
  - arm_left_4_joint
  - arm_left_5_joint
  - arm_left_6_joint
  - arm_left_7_joint
  - arm_right_1_joint
  - arm_right_2_joint
  - arm_right_3_joint
  - arm_right_4_joint
  - arm_right_5_joint
  - arm_right_6_joint
  - arm_right_7_joint
  - head_1_joint
  - head_2_joint
topics:
  joint_states: /joint_states
  tracked_poses: /tf
  velocity_command: /joint_group_velocity_controller/commands
  gripper_command: /gripper_controller/commands
  gripper_state: /gripper_controller/state
qos:
  sensors: {reliability: best_effort, depth: 5}
  commands: {reliability: reliable, depth: 1}
world_frame: world              # the parent frame of the base, the box and the table on tf
frames:                         # the task's bodies -> tf child frames
  talos: base_link              # the floating base, from the robot's state estimator
  box: box
  table: table
watchdog_ms: 100                # no joint states for this long: zero velocity, run stopped
connect_timeout_ms: 20000
