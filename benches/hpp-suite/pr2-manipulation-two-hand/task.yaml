# yaml-language-server: $schema=../../../schemas/task.schema.json
# HPP's benchmark pr2-manipulation-two-hand (hpp_benchmark, 2024/11-28/
# pr2-manipulation-two-hand/script.py): the PR2 turns a box over on the kitchen table,
# possibly passing it from hand to hand.
# Models: example-robot-data (PyPI), the box and kitchen of hpp_tutorial
# (../shared/hpp-suite). The script's planar root is locked at (-3.2, -4, 0) in the whole
# graph (`lockPlanarJoint`): here the root is fixed at that pose.
version: 1
name: pr2-manipulation-two-hand
robots:
  pr2:
    urdf: package://example-robot-data/robots/pr2_description/urdf/pr2.urdf
    srdf: package://example-robot-data/robots/pr2_description/srdf/pr2_manipulation.srdf
    base_pose: {xyz: [-3.2, -4, 0]}
    locked_joints:                   # lockAll = lockhands + lockHeadAndTorso (+ lockPlanar)
      l_gripper_l_finger_joint: 0.5
      l_gripper_r_finger_joint: 0.5
      r_gripper_l_finger_joint: 0.5
      r_gripper_r_finger_joint: 0.5
      head_pan_joint: 0
      head_tilt_joint: 0
      torso_lift_joint: 0.2
      laser_tilt_mount_joint: 0
grippers: [pr2/l_gripper, pr2/r_gripper]
objects:
  box:
    urdf: package://hpp_tutorial/urdf/box.urdf
    srdf: package://hpp_tutorial/srdf/box.srdf
    translation_bounds: [[-5.1, -2], [-5.2, -2.7], [0, 1.5]]
    use_handles: [handle, handle2]
    use_contacts: [box_surface]
environment:
  kitchen_area:
    urdf: package://hpp_tutorial/urdf/kitchen_area.urdf
    srdf: package://hpp_tutorial/srdf/kitchen_area.srdf
    use_contacts: [pancake_table_table_top]
rules:                               # Rule([""], [""], True): selects no gripper, allows all
  - {grasps: {"": ""}, allow: true}
settings:
  mimic_joints: independent          # HPP (Pinocchio) ignores <mimic>
planner:
  error_threshold: 1.0e-3
  max_projection_iterations: 40
  max_iterations: 5000
  path_projection_step: 0.2          # ps.selectPathProjector('Progressive', 0.2)
problem:
  initial:
    poses:
      box: {xyz: [-2.5, -3.6, 0.76], quat_xyzw: [0, 0.7071067811865476, 0, 0.7071067811865476]}
  goal:
    poses:
      box: {xyz: [-2.5, -4.4, 0.76], quat_xyzw: [0, -0.7071067811865476, 0, 0.7071067811865476]}
