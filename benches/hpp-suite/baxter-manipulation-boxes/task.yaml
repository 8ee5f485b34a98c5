# yaml-language-server: $schema=../../../schemas/task.schema.json
# HPP's benchmark baxter-manipulation-boxes (hpp_benchmark, 2024/11-28/
# baxter-manipulation-boxes/script.py): Baxter swaps two boxes on a table with either hand.
# Models: example-robot-data and hpp-environments (PyPI; the box the script took from
# hpp-baxter is hpp-environments' baxter_benchmark/box, as in hpp_benchmark's later
# scripts), the table of hpp_tutorial (../shared/hpp-suite).
version: 1
name: baxter-manipulation-boxes
robots:
  baxter:
    urdf: package://example-robot-data/robots/baxter_description/urdf/baxter.urdf
    srdf: package://example-robot-data/robots/baxter_description/srdf/baxter_manipulation.srdf
    base_pose: {xyz: [0, 0, 0.926]}   # robot.setRootJointPosition("baxter", [0, 0, 0.926, ...])
    locked_joints:                    # lockAll = lockFingers + lockHead, added to the graph
      r_gripper_l_finger_joint: 0.02
      r_gripper_r_finger_joint: -0.02
      l_gripper_l_finger_joint: 0.02
      l_gripper_r_finger_joint: -0.02
      head_pan: 0
grippers: [baxter/r_gripper, baxter/l_gripper]
objects:
  box0:
    urdf: package://hpp_environments/urdf/baxter_benchmark/box.urdf
    srdf: package://hpp_environments/srdf/baxter_benchmark/box.srdf
    # The script bounds x to [-1, 0.5] with the boxes at x = 0.7 and 0.8: it removes HPP's
    # joint-bound validation, so its bounds limit sampling only. Bounds hold for every
    # configuration here, so x goes to 1.2 (the start lies within; HPP solves it as well,
    # see ../shared/hpp-suite/README.md).
    translation_bounds: [[-1, 1.2], [-1, 2], [0.6, 1.9]]
    use_handles: [handle2]
    use_contacts: [box_surface]
  box1:
    urdf: package://hpp_environments/urdf/baxter_benchmark/box.urdf
    srdf: package://hpp_environments/srdf/baxter_benchmark/box.srdf
    # The script bounds x to [-1, 0.5] with the boxes at x = 0.7 and 0.8: it removes HPP's
    # joint-bound validation, so its bounds limit sampling only. Bounds hold for every
    # configuration here, so x goes to 1.2 (the start lies within; HPP solves it as well,
    # see ../shared/hpp-suite/README.md).
    translation_bounds: [[-1, 1.2], [-1, 2], [0.6, 1.9]]
    use_handles: [handle2]
    use_contacts: [box_surface]
environment:
  table:
    urdf: package://hpp_tutorial/urdf/table.urdf
    srdf: package://hpp_tutorial/srdf/table.srdf
    use_contacts: [pancake_table_table_top]
rules:
  - {grasps: {".*": ".*"}, allow: true}
settings:
  mimic_joints: independent          # HPP (Pinocchio) ignores <mimic>: the fingers are locked one by one
planner:
  error_threshold: 1.0e-3
  max_projection_iterations: 40
problem:
  initial:
    poses:
      box0: {xyz: [0.7, 0, 0.746], quat_xyzw: [0, -0.7071067811865476, 0, 0.7071067811865476]}
      box1: {xyz: [0.8, 0, 0.746], quat_xyzw: [0, -0.7071067811865476, 0, 0.7071067811865476]}
  goal:
    poses:
      box0: {xyz: [0.8, 0, 0.746], quat_xyzw: [0, -0.7071067811865476, 0, 0.7071067811865476]}
      box1: {xyz: [0.7, 0, 0.746], quat_xyzw: [0, -0.7071067811865476, 0, 0.7071067811865476]}
