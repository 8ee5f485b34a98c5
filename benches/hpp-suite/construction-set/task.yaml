# yaml-language-server: $schema=../../../schemas/task.schema.json
# HPP's benchmark construction-set (hpp_benchmark, 2024/11-28/construction-set/script.py and
# setup.py): two UR3 arms assemble two spheres onto a cylinder with magnets. The magnets are
# grippers carried by the cylinders (the <gripper> elements of cylinder_08.srdf); the
# spheres' `magnet` handles leave their rotation free. One rule per state of the assembly
# sequence (the script's `makeRule`), each naming every gripper ("^$": holds nothing).
# Models: example-robot-data and hpp-environments (PyPI).
# The script places objects with its own transformation constraints (`place_<object>`:
# z = 0.025, roll = pitch = 0; preplacement z = 0.075); here they are contact polygons on the
# ground plane, which give the same names and heights (off the collision geometry: see the
# compile warnings and ../README.md). Not expressed: its security margins
# (SecurityMargins, 0.02 m between the arms and the objects) and its sub-goal planner: the
# goal gives no object pose, so the planner walks the assembly's state sequence itself
# (`planner.sequence_walk`, 0.5 of the budget by default for such a goal).
version: 1
name: construction-set
robots:
  r0:
    urdf: package://example-robot-data/robots/ur_description/urdf/ur3_gripper.urdf
    srdf: package://example-robot-data/robots/ur_description/srdf/ur3_gripper.srdf
    base_pose: {xyz: [-0.25, 0, 0]}
    joint_bounds:
      shoulder_pan_joint: [-3.141592653589793, 4]
      shoulder_lift_joint: [-3.141592653589793, 0]
      elbow_joint: [-2.6, 2.6]
  r1:
    urdf: package://example-robot-data/robots/ur_description/urdf/ur3_gripper.urdf
    srdf: package://example-robot-data/robots/ur_description/srdf/ur3_gripper.srdf
    base_pose: {xyz: [0.25, 0, 0], quat_xyzw: [0, 0, 1, 0]}
    joint_bounds:
      shoulder_pan_joint: [-3.141592653589793, 4]
      shoulder_lift_joint: [-3.141592653589793, 0]
      elbow_joint: [-2.6, 2.6]
grippers: [cylinder0/magnet0, cylinder1/magnet0, cylinder0/magnet1, cylinder1/magnet1, r0/gripper, r1/gripper]
objects:
  sphere0:
    urdf: package://hpp_environments/urdf/construction_set/sphere.urdf
    srdf: package://hpp_environments/srdf/construction_set/sphere.srdf
    translation_bounds: [[-1, 1], [-1, 1], [-0.1, 1]]
    use_handles: [handle, magnet]
    contacts:
      bottom: {link: base_link, polygon: [[-0.005, -0.005, -0.025], [-0.005, 0.005, -0.025],
                                          [0.005, 0.005, -0.025], [0.005, -0.005, -0.025]]}
  sphere1:
    urdf: package://hpp_environments/urdf/construction_set/sphere.urdf
    srdf: package://hpp_environments/srdf/construction_set/sphere.srdf
    translation_bounds: [[-1, 1], [-1, 1], [-0.1, 1]]
    use_handles: [handle, magnet]
    contacts:
      bottom: {link: base_link, polygon: [[-0.005, -0.005, -0.025], [-0.005, 0.005, -0.025],
                                          [0.005, 0.005, -0.025], [0.005, -0.005, -0.025]]}
  cylinder0:
    urdf: package://hpp_environments/urdf/construction_set/cylinder_08.urdf
    srdf: package://hpp_environments/srdf/construction_set/cylinder_08.srdf
    translation_bounds: [[-1, 1], [-1, 1], [-0.1, 1]]
    use_handles: [handle]          # its SRDF's <gripper>s magnet0, magnet1 are grippers of the graph
    contacts:
      bottom: {link: base_link, polygon: [[-0.005, -0.005, -0.025], [-0.005, 0.005, -0.025],
                                          [0.005, 0.005, -0.025], [0.005, -0.005, -0.025]]}
  cylinder1:
    urdf: package://hpp_environments/urdf/construction_set/cylinder_08.urdf
    srdf: package://hpp_environments/srdf/construction_set/cylinder_08.srdf
    translation_bounds: [[-1, 1], [-1, 1], [-0.1, 1]]
    use_handles: [handle]          # its SRDF's <gripper>s magnet0, magnet1 are grippers of the graph
    contacts:
      bottom: {link: base_link, polygon: [[-0.005, -0.005, -0.025], [-0.005, 0.005, -0.025],
                                          [0.005, 0.005, -0.025], [0.005, -0.005, -0.025]]}
environment:
  ground:
    urdf: package://hpp_environments/urdf/construction_set/ground.urdf
    srdf: package://hpp_environments/srdf/construction_set/ground.srdf
    contacts:
      top: {link: ground_base, polygon: [[-1, -0.5, 0], [1, -0.5, 0], [1, 0.5, 0], [-1, 0.5, 0]]}
rules:
  - {grasps: {cylinder0/magnet0: "^$", cylinder1/magnet0: "^$", cylinder0/magnet1: "^$", cylinder1/magnet1: "^$", r0/gripper: "^$", r1/gripper: "^$"}, allow: true}
  - {grasps: {cylinder0/magnet0: "^$", cylinder1/magnet0: "^$", cylinder0/magnet1: "^$", cylinder1/magnet1: "^$", r0/gripper: "sphere0/handle", r1/gripper: "^$"}, allow: true}
  - {grasps: {cylinder0/magnet0: "^$", cylinder1/magnet0: "^$", cylinder0/magnet1: "^$", cylinder1/magnet1: "^$", r0/gripper: "sphere0/handle", r1/gripper: "cylinder0/handle"}, allow: true}
  - {grasps: {cylinder0/magnet0: "sphere0/magnet", cylinder1/magnet0: "^$", cylinder0/magnet1: "^$", cylinder1/magnet1: "^$", r0/gripper: "sphere0/handle", r1/gripper: "cylinder0/handle"}, allow: true}
  - {grasps: {cylinder0/magnet0: "sphere0/magnet", cylinder1/magnet0: "^$", cylinder0/magnet1: "^$", cylinder1/magnet1: "^$", r0/gripper: "^$", r1/gripper: "cylinder0/handle"}, allow: true}
  - {grasps: {cylinder0/magnet0: "sphere0/magnet", cylinder1/magnet0: "^$", cylinder0/magnet1: "^$", cylinder1/magnet1: "^$", r0/gripper: "sphere1/handle", r1/gripper: "cylinder0/handle"}, allow: true}
  - {grasps: {cylinder0/magnet0: "sphere0/magnet", cylinder1/magnet0: "^$", cylinder0/magnet1: "sphere1/magnet", cylinder1/magnet1: "^$", r0/gripper: "sphere1/handle", r1/gripper: "cylinder0/handle"}, allow: true}
  - {grasps: {cylinder0/magnet0: "sphere0/magnet", cylinder1/magnet0: "^$", cylinder0/magnet1: "sphere1/magnet", cylinder1/magnet1: "^$", r0/gripper: "^$", r1/gripper: "cylinder0/handle"}, allow: true}
  - {grasps: {cylinder0/magnet0: "sphere0/magnet", cylinder1/magnet0: "^$", cylinder0/magnet1: "sphere1/magnet", cylinder1/magnet1: "^$", r0/gripper: "^$", r1/gripper: "^$"}, allow: true}
settings:
  placement_margin: 0
  preplacement_distance: 0.05
planner:
  error_threshold: 1.0e-4
  max_projection_iterations: 40
  path_projection_step: 0.05
problem:
  initial:
    joints: {r0/shoulder_pan_joint: 0.5235987755982988, r0/shoulder_lift_joint: -1.5707963267948966, r0/elbow_joint: 1.5707963267948966, r1/shoulder_pan_joint: 0.5235987755982988, r1/shoulder_lift_joint: -1.5707963267948966, r1/elbow_joint: 1.5707963267948966}
    poses:
      sphere0: {xyz: [0.0, -0.08, 0.025]}
      sphere1: {xyz: [-0.05, -0.16, 0.025]}
      cylinder0: {xyz: [0.45, -0.16, 0.025]}
      cylinder1: {xyz: [0.5, -0.08, 0.025]}
  goal:
    grasps: {cylinder0/magnet0: sphere0/magnet, cylinder0/magnet1: sphere1/magnet}
    joints: {r0/shoulder_pan_joint: 0.5235987755982988, r0/shoulder_lift_joint: -1.5707963267948966, r0/elbow_joint: 1.5707963267948966, r1/shoulder_pan_joint: 0.5235987755982988, r1/shoulder_lift_joint: -1.5707963267948966, r1/elbow_joint: 1.5707963267948966}
