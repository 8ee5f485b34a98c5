# yaml-language-server: $schema=../../../schemas/task.schema.json
# HPP's benchmark ur3-spheres (hpp_benchmark, 2024/11-28/ur3-spheres/script.py), written as a
# task file: a UR3 swaps two spheres that it holds with their rotation about x free.
# Models: example-robot-data and hpp-environments (PyPI), as the script loads them.
# The script places the spheres with its own transformation constraints (`place_sphere<i>`:
# z = 0.02, roll = pitch = 0 in the world; preplacement z = 0.1); here they are contact
# polygons (a small face under each sphere on the ground plane z = 0), which give the same
# constraint names, the same height and the same graph.
version: 1
name: ur3-spheres
robots:
  ur3:
    urdf: package://example-robot-data/robots/ur_description/urdf/ur3_gripper.urdf
    srdf: package://example-robot-data/robots/ur_description/srdf/ur3_gripper.srdf
    joint_bounds:                  # robot.setJointBounds
      shoulder_pan_joint: [-3.141592653589793, 4]
      shoulder_lift_joint: [-3.141592653589793, 0]
      elbow_joint: [-2.6, 2.6]
objects:
  sphere0:
    urdf: package://hpp_environments/urdf/construction_set/sphere.urdf
    srdf: package://hpp_environments/srdf/construction_set/sphere.srdf
    translation_bounds: [[-1, 1], [-1, 1], [-0.1, 1]]
    use_handles: [handle]          # handlesPerObject = [['sphere<i>/handle']]
    handle_masks:                  # h.setMask([True, True, True, False, True, True])
      handle: [true, true, true, false, true, true]
    contacts:
      bottom: {link: base_link, polygon: [[-0.005, -0.005, -0.02], [-0.005, 0.005, -0.02],
                                          [0.005, 0.005, -0.02], [0.005, -0.005, -0.02]]}
  sphere1:
    urdf: package://hpp_environments/urdf/construction_set/sphere.urdf
    srdf: package://hpp_environments/srdf/construction_set/sphere.srdf
    translation_bounds: [[-1, 1], [-1, 1], [-0.1, 1]]
    use_handles: [handle]          # handlesPerObject = [['sphere<i>/handle']]
    handle_masks:                  # h.setMask([True, True, True, False, True, True])
      handle: [true, true, true, false, true, true]
    contacts:
      bottom: {link: base_link, polygon: [[-0.005, -0.005, -0.02], [-0.005, 0.005, -0.02],
                                          [0.005, 0.005, -0.02], [0.005, -0.005, -0.02]]}
environment:
  ground:
    urdf: package://hpp_environments/urdf/construction_set/ground.urdf
    srdf: package://hpp_environments/srdf/construction_set/ground.srdf
    contacts:
      top: {link: ground_base, polygon: [[-1, -0.5, 0], [1, -0.5, 0], [1, 0.5, 0], [-1, 0.5, 0]]}
settings:
  placement_margin: 0              # the script's placement is exact
  preplacement_distance: 0.08      # preplace_sphere<i> at z = 0.1
  preplace_guide: true             # cg.addConstraints(edge='... | f_23' and '... _32', place_sphere<i>/complement)
planner:
  error_threshold: 1.0e-4          # ps.setErrorThreshold
  max_projection_iterations: 40    # ps.setMaxIterProjection
  max_iterations: 5000             # ps.setMaxIterPathPlanning
  path_projection_step: 0.01       # ps.selectPathProjector("Progressive", 0.01)
problem:
  initial:
    joints: {ur3/shoulder_pan_joint: 0.5235987755982988, ur3/shoulder_lift_joint: -1.5707963267948966,
             ur3/elbow_joint: 1.5707963267948966}
    poses:
      sphere0: {xyz: [0.2, 0, 0.02]}
      sphere1: {xyz: [0.3, 0, 0.02]}
  goal:
    joints: {ur3/shoulder_pan_joint: 0.5235987755982988, ur3/shoulder_lift_joint: -1.5707963267948966,
             ur3/elbow_joint: 1.5707963267948966}
    poses:
      sphere0: {xyz: [0.3, 0, 0.02]}
      sphere1: {xyz: [0.2, 0, 0.02]}
