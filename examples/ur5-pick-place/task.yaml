# yaml-language-server: $schema=../../schemas/task.schema.json
#
# UR5 pick-and-place: the 4 cm box goes from pose A to pose B on the table, and the arm
# returns to its start configuration. The problem (joint order, start, goal, box bounds,
# table) is the benchmark given to HPP's ManipulationPlanner, which hpp-benchmark.yaml
# states exactly (one handle, the bottom face); here the cube is declared as a user would,
# with its six faces and a handle per face, so that after a slip it can be picked up again
# whichever face it lands on.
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
      # the same grasp from above for each other face turned up (a cube that slipped and
      # tumbled can be picked up whichever face it lands on): x axis = minus that face's normal
      handle_bottom:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, -0.7071067811865476, 0, 0.7071067811865476]}
        clearance: 0.05
      handle_front:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 1, 0]}
        clearance: 0.05
      handle_back:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 0, 1]}
        clearance: 0.05
      handle_left:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, 0, -0.7071067811865476, 0.7071067811865476]}
        clearance: 0.05
      handle_right:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 0.7071067811865476, 0.7071067811865476]}
        clearance: 0.05
    contacts:
      # the six faces, counter-clockwise seen from outside (outward normals -z, +z, +x, -x,
      # +y, -y): the box can rest on any of them, e.g. after it slipped and tumbled
      bottom:
        link: base_link
        polygon: [[-0.02, -0.02, -0.02], [-0.02, 0.02, -0.02], [0.02, 0.02, -0.02], [0.02, -0.02, -0.02]]
      top:
        link: base_link
        polygon: [[-0.02, -0.02, 0.02], [0.02, -0.02, 0.02], [0.02, 0.02, 0.02], [-0.02, 0.02, 0.02]]
      front:
        link: base_link
        polygon: [[0.02, -0.02, -0.02], [0.02, 0.02, -0.02], [0.02, 0.02, 0.02], [0.02, -0.02, 0.02]]
      back:
        link: base_link
        polygon: [[-0.02, -0.02, -0.02], [-0.02, -0.02, 0.02], [-0.02, 0.02, 0.02], [-0.02, 0.02, -0.02]]
      left:
        link: base_link
        polygon: [[-0.02, 0.02, -0.02], [-0.02, 0.02, 0.02], [0.02, 0.02, 0.02], [0.02, 0.02, -0.02]]
      right:
        link: base_link
        polygon: [[-0.02, -0.02, -0.02], [0.02, -0.02, -0.02], [0.02, -0.02, 0.02], [-0.02, -0.02, 0.02]]

environment:
  table:
    urdf: models/table.urdf
    root_joint: fixed
    contacts:
      top:
        link: base_link
        polygon: [[0.25, -0.5, 0], [0.85, -0.5, 0], [0.85, 0.5, 0], [0.25, 0.5, 0]]

settings:
  # the planner tries the grasp from the top face 20 times as often as each of the others
  # (those serve after the box tumbled onto another face)
  transition_weights:
    - {transitions: 'ur5/gripper [<>] box/handle \| .*', weight: 20}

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
