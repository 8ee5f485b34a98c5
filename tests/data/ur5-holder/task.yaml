# The UR5 example's pick-and-place with the box starting in a U-shaped holder (a concave
# mesh): as its convex hull the holder would contain the box, so the start is in
# collision; as the exact mesh (what `auto` chooses for a closed, strongly concave mesh)
# the box stands free in its opening.
version: 1
name: ur5-holder

robots:
  ur5:
    urdf: ../../../examples/ur5-pick-place/models/ur5.urdf
    srdf: ../../../examples/ur5-pick-place/models/ur5.srdf
    root_joint: fixed

objects:
  box:
    urdf: ../../../examples/ur5-pick-place/models/box.urdf
    root_joint: freeflyer
    translation_bounds: [[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]
    handles:
      handle:
        link: base_link
        pose: {xyz: [0, 0, 0], quat_xyzw: [0, 0.7071067811865476, 0, 0.7071067811865476]}
        clearance: 0.05
    contacts:
      bottom:
        link: base_link
        polygon: [[-0.02, -0.02, -0.02], [-0.02, 0.02, -0.02], [0.02, 0.02, -0.02], [0.02, -0.02, -0.02]]

environment:
  table:
    urdf: ../../../examples/ur5-pick-place/models/table.urdf
    root_joint: fixed
    contacts:
      top:
        link: base_link
        polygon: [[0.25, -0.5, 0], [0.85, -0.5, 0], [0.85, 0.5, 0], [0.25, 0.5, 0]]
  holder:
    urdf: holder.urdf
    root_joint: fixed
    # the opening's centre on the box's start
    base_pose: {xyz: [0.40, -0.31, 0], quat_xyzw: [0, 0, 0, 1]}
    collision: {model: auto}

problem:
  initial:
    joints: &home
      ur5/shoulder_pan_joint: 0.0
      ur5/shoulder_lift_joint: -1.5707963267948966
      ur5/elbow_joint: 1.5707963267948966
      ur5/wrist_1_joint: -1.5707963267948966
      ur5/wrist_2_joint: -1.5707963267948966
      ur5/wrist_3_joint: 0.0
    poses:
      box: {xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}
  goal:
    joints: *home
    poses:
      box: {xyz: [0.5, 0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}
