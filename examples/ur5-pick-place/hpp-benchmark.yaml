# yaml-language-server: $schema=../../schemas/task.schema.json
#
# UR5 pick-and-place exactly as the benchmark problem given to HPP's ManipulationPlanner
# (same joint order, start, goal, box bounds, table; one handle, the bottom face): both
# planners compared on identical work, and `agimus diff-graph
# ../shared/hpp-golden/ur5_1g_1o_1h.json examples/ur5-pick-place/hpp-benchmark.yaml` finds
# HPP's graph. task.yaml is the same problem with the cube a user would declare (six faces,
# a handle per face), which can be picked up again whichever face it lands on.
version: 1
name: ur5-pick-place-hpp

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
