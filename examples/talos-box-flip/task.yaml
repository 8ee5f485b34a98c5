# yaml-language-server: $schema=../../schemas/task.schema.json
#
# The paper's task: Talos, standing in static balance on both feet, turns a box upside down
# on a table. The box has four handles: two on the top face (h1, h2) and two on the bottom
# face (h3, h4), each pair rotated 180 degrees about the face normal so the box can be
# grasped from the front and from behind. The box rests on any of its six faces. The table
# is a free-flyer body: its pose is estimated, so it is part of the configuration.
version: 1
name: talos-box-flip

robots:
  talos:
    urdf: models/talos.urdf
    srdf: models/talos.srdf        # left_gripper and right_gripper come from this SRDF
    root_joint: freeflyer
    translation_bounds: [[-0.5, 0.5], [-0.5, 0.5], [0.5, 1.2]]
    balance:
      feet: [left_sole_link, right_sole_link]

objects:
  box:
    urdf: models/box.urdf
    root_joint: freeflyer
    translation_bounds: [[0.0, 1.0], [-0.6, 0.6], [0.7, 1.6]]
    handles:
      # virtual bars 3 cm above the top face / below the bottom face; x axis = approach
      # direction, pointing into the box
      h1: {link: base_link, pose: {xyz: [0, 0, 0.105], rpy: [0, 1.5707963267948966, 0]}, clearance: 0.05}
      h2: {link: base_link, pose: {xyz: [0, 0, 0.105], rpy: [0, 1.5707963267948966, 3.141592653589793]}, clearance: 0.05}
      h3: {link: base_link, pose: {xyz: [0, 0, -0.105], rpy: [0, -1.5707963267948966, 0]}, clearance: 0.05}
      h4: {link: base_link, pose: {xyz: [0, 0, -0.105], rpy: [0, -1.5707963267948966, 3.141592653589793]}, clearance: 0.05}
    contacts:
      bottom:   # outward normal -z
        link: base_link
        polygon: [[-0.075, -0.075, -0.075], [-0.075, 0.075, -0.075], [0.075, 0.075, -0.075], [0.075, -0.075, -0.075]]
      top:      # outward normal +z: the box rests on it once flipped
        link: base_link
        polygon: [[-0.075, -0.075, 0.075], [0.075, -0.075, 0.075], [0.075, 0.075, 0.075], [-0.075, 0.075, 0.075]]
      # the four side faces: a box that slipped and landed on its side is estimated resting
      # there and picked up from there (outward normals +x, -x, +y, -y)
      front:
        link: base_link
        polygon: [[0.075, -0.075, -0.075], [0.075, 0.075, -0.075], [0.075, 0.075, 0.075], [0.075, -0.075, 0.075]]
      back:
        link: base_link
        polygon: [[-0.075, -0.075, -0.075], [-0.075, -0.075, 0.075], [-0.075, 0.075, 0.075], [-0.075, 0.075, -0.075]]
      left:
        link: base_link
        polygon: [[-0.075, 0.075, -0.075], [-0.075, 0.075, 0.075], [0.075, 0.075, 0.075], [0.075, 0.075, -0.075]]
      right:
        link: base_link
        polygon: [[-0.075, -0.075, -0.075], [0.075, -0.075, -0.075], [0.075, -0.075, 0.075], [-0.075, -0.075, 0.075]]

environment:
  table:
    urdf: models/table.urdf
    root_joint: freeflyer
    contacts:
      top:
        link: base_link
        polygon: [[0.25, -0.4, 0.8], [0.8, -0.4, 0.8], [0.8, 0.4, 0.8], [0.25, 0.4, 0.8]]

rules:
  # both hands on the same face always collide: refuse them (the paper's operator did this
  # by hand; `agimus compile --prune auto` finds the same four states itself)
  - {grasps: {talos/left_gripper: "box/h[12]", talos/right_gripper: "box/h[12]"}, allow: false}
  - {grasps: {talos/left_gripper: "box/h[34]", talos/right_gripper: "box/h[34]"}, allow: false}
  - {grasps: {"talos/.*": ".*"}, allow: true}

problem:
  initial:
    group_states: {talos: half_sitting}
    poses:
      table: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 0, 1]}
      box: {xyz: [0.38, 0, 0.8751], quat_xyzw: [0, 0, 0, 1]}
  goal:
    group_states: {talos: half_sitting}
    poses:
      box: {xyz: [0.38, 0, 0.8751], quat_xyzw: [1, 0, 0, 0]}   # upside down
