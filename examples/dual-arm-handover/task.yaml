# yaml-language-server: $schema=../../schemas/task.schema.json
#
# Two UR5 arms side by side; a bar lies near the left arm and must end near the right arm,
# which neither can do alone: the left arm picks it up, hands it over to the right arm in
# the air, and the right arm puts it down.
version: 1
name: dual-arm-handover

robots:
  left_arm:
    urdf: models/ur5.urdf
    srdf: models/ur5.srdf
    base_pose: {xyz: [0, 0.45, 0], quat_xyzw: [0, 0, 0, 1]}
  right_arm:
    urdf: models/ur5.urdf
    srdf: models/ur5.srdf
    base_pose: {xyz: [0, -0.45, 0], quat_xyzw: [0, 0, 0, 1]}

objects:
  bar:
    urdf: models/bar.urdf
    root_joint: freeflyer
    translation_bounds: [[0.2, 0.9], [-0.8, 0.8], [-0.1, 0.8]]
    handles:
      # one grasp near each end, from above (x axis = -z of the bar)
      left_end: {link: base_link, pose: {xyz: [-0.06, 0, 0], rpy: [0, 1.5707963267948966, 0]}, clearance: 0.05}
      right_end: {link: base_link, pose: {xyz: [0.06, 0, 0], rpy: [0, 1.5707963267948966, 0]}, clearance: 0.05}
    contacts:
      bottom:
        link: base_link
        polygon: [[-0.1, -0.015, -0.015], [-0.1, 0.015, -0.015], [0.1, 0.015, -0.015], [0.1, -0.015, -0.015]]

environment:
  table:
    urdf: models/table.urdf
    contacts:
      top:
        link: base_link
        polygon: [[0.25, -0.8, 0], [0.85, -0.8, 0], [0.85, 0.8, 0], [0.25, 0.8, 0]]

problem:
  initial:
    joints: &home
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
    poses:
      bar: {xyz: [0.5, 0.55, 0.0151], quat_xyzw: [0, 0, 0, 1]}
  goal:
    joints: *home
    poses:
      bar: {xyz: [0.5, -0.55, 0.0151], quat_xyzw: [0, 0, 0, 1]}
