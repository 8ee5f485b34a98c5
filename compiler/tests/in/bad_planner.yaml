# The small valid task of good.yaml with two planner settings out of [0, 1]: a probability
# and a share of the budgets.
version: 1
name: good-task
robots:
  arm:
    urdf: models/arm.urdf
    srdf: models/arm.srdf          # gripper `hand` comes from here
    base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
    grippers:
      pinch: {link: fore_link, pose: {xyz: [0, 0, 0.3], quat_xyzw: [0, 0, 0, 1]}, clearance: 0.01}
    possible_grasps:
      pinch: ["box/.*"]
      hand: ["box/.*"]
objects:
  box:
    urdf: models/box.urdf
    srdf: models/box.srdf          # handle `top` and contact `bottom` come from here
    translation_bounds: [[-1, 1], [-1, 1], [0, 1]]
    handles:
      side: {link: base_link, pose: {xyz: [0.05, 0, 0], rpy: [0, 0, 3.141592653589793]}, clearance: 0.03, mask: [1, 1, 1, 1, 1, 0]}
environment:
  table:
    urdf: models/table.urdf
    contacts:
      top: {link: base_link, polygon: [[0.2, -0.5, 0], [0.8, -0.5, 0], [0.8, 0.5, 0], [0.2, 0.5, 0]]}
rules:
  - {grasps: {arm/hand: box/top, arm/pinch: box/side}, allow: false}
  - {grasps: {"arm/.*": ".*"}, allow: true}
settings:
  preplacement_distance: 0.08
planner:
  state_guidance: 1.5
  sequence_walk: -0.1
problem:
  initial:
    group_states: {arm: home}
    joints: {arm/wrist_joint: 0.25}
    poses:
      box: {xyz: [0.5, 0, 0.0501]}
  goal:
    grasps: {arm/hand: box/top}
    joints: {arm/shoulder_joint: 1.0}
