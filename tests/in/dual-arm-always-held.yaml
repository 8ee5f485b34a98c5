# yaml-language-server: $schema=../../schemas/task.schema.json
#
# The two UR5 arms and the bar of examples/dual-arm-handover, with rules that refuse the
# state where both grippers are empty: the robot always holds the bar, by one hand or both
# (a graph without `free`, as HPP's factory builds it). The left arm starts holding the
# bar; the goal is the right arm holding it alone: a hand-over in the air, the bar never
# put down.
version: 1
name: dual-arm-always-held

robots:
  left_arm:
    urdf: ../../examples/dual-arm-handover/models/ur5.urdf
    srdf: ../../examples/dual-arm-handover/models/ur5.srdf
    base_pose: {xyz: [0, 0.45, 0], quat_xyzw: [0, 0, 0, 1]}
  right_arm:
    urdf: ../../examples/dual-arm-handover/models/ur5.urdf
    srdf: ../../examples/dual-arm-handover/models/ur5.srdf
    base_pose: {xyz: [0, -0.45, 0], quat_xyzw: [0, 0, 0, 1]}

objects:
  bar:
    urdf: ../../examples/dual-arm-handover/models/bar.urdf
    root_joint: freeflyer
    translation_bounds: [[0.2, 0.9], [-0.8, 0.8], [-0.1, 0.8]]
    handles:
      left_end: {link: base_link, pose: {xyz: [-0.06, 0, 0], rpy: [0, 1.5707963267948966, 0]}, clearance: 0.05}
      right_end: {link: base_link, pose: {xyz: [0.06, 0, 0], rpy: [0, 1.5707963267948966, 0]}, clearance: 0.05}
    contacts:
      bottom:
        link: base_link
        polygon: [[-0.1, -0.015, -0.015], [-0.1, 0.015, -0.015], [0.1, 0.015, -0.015], [0.1, -0.015, -0.015]]

environment:
  table:
    urdf: ../../examples/dual-arm-handover/models/table.urdf
    contacts:
      top:
        link: base_link
        polygon: [[0.25, -0.8, 0], [0.85, -0.8, 0], [0.85, 0.8, 0], [0.25, 0.8, 0]]

rules:
  # both grippers empty (`free`): refused
  - {grasps: {left_arm/gripper: "", right_arm/gripper: ""}, allow: false}
  - {grasps: {".*": ".*"}, allow: true}

problem:
  initial:
    grasps: {left_arm/gripper: bar/left_end}
    joints:
      left_arm/shoulder_pan_joint: 0.0
      left_arm/shoulder_lift_joint: -1.5707963267948966
      left_arm/elbow_joint: 1.5707963267948966
      left_arm/wrist_1_joint: -1.5707963267948966
      left_arm/wrist_2_joint: -1.5707963267948966
      left_arm/wrist_3_joint: 0.0
      right_arm/shoulder_pan_joint: 0.0
      right_arm/shoulder_lift_joint: -1.5707963267948966
      right_arm/elbow_joint: 1.5707963267948966
      right_arm/wrist_1_joint: -1.5707963267948966
      right_arm/wrist_2_joint: -1.5707963267948966
      right_arm/wrist_3_joint: 0.0
    # near the left gripper; the start is projected onto the initial state (the bar put
    # in the left gripper)
    poses:
      bar: {xyz: [0.5, 0.55, 0.3], quat_xyzw: [0, 0, 0, 1]}
  goal:
    grasps: {right_arm/gripper: bar/right_end}
