# yaml-language-server: $schema=../../schemas/task.schema.json
#
# UR5 pick-and-place: the 4 cm box goes from pose A to pose B on the table, and the arm
# returns to its start configuration. This is the benchmark problem that was given to HPP's
# ManipulationPlanner (same joint order, start, goal, box bounds, table), so both planners
# can be compared on identical work.
version: 1
name: ur5-pick-place

robots:
  ur5:
    urdf: models/ur5.urdf
    srdf: models/ur5.srdf          # gripper "gripper" on tool0 comes from this SRDF
    root_joint: fixed

objects:
  box:
    urdf: models/box.urdf
    root_joint: freeflyer
    translation_bounds: [[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]
    handles:
      # at the cube centre; x axis (approach direction) = -z of the box: grasped from above
      handle:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, 0.7071067811865476, 0, 0.7071067811865476]}
        clearance: 0.05
    contacts:
      # bottom face, outward normal -z
      bottom:
        link: base_link
        polygon: [[-0.02, -0.02, -0.02], [-0.02, 0.02, -0.02], [0.02, 0.02, -0.02], [0.02, -0.02, -0.02]]

environment:
  table:
    urdf: models/table.urdf
    root_joint: fixed
    contacts:
      top:
        link: base_link
        polygon: [[0.25, -0.5, 0], [0.85, -0.5, 0], [0.85, 0.5, 0], [0.25, 0.5, 0]]

problem:
  initial:
    joints:
      ur5/shoulder_pan_joint: 0.0
      ur5/shoulder_lift_joint: -1.5707963267948966
      ur5/elbow_joint: 1.5707963267948966
      ur5/wrist_1_joint: -1.5707963267948966
      ur5/wrist_2_joint: -1.5707963267948966
      ur5/wrist_3_joint: 0.0
    poses:
      box: {xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}   # pose A
  goal:
    joints:
      ur5/shoulder_pan_joint: 0.0
      ur5/shoulder_lift_joint: -1.5707963267948966
      ur5/elbow_joint: 1.5707963267948966
      ur5/wrist_1_joint: -1.5707963267948966
      ur5/wrist_2_joint: -1.5707963267948966
      ur5/wrist_3_joint: 0.0
    poses:
      box: {xyz: [0.5, 0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}    # pose B
