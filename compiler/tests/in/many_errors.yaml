version: 1
name: many
robots:
  arm:
    urdf: models/arm.urdf
    root_joint: floating
    grippers:
      g1: {link: tool, clearance: 0.01}
      g2: {link: tool0, clearance: -0.01}
objects:
  box:
    urdf: models/box.urdf
    handles:
      h1: {link: base_link, clearance: 0.02, mask: [1, 1, 1, 2, 1, 1]}
      h2: {link: base_link, clearance: 0.02, pose: {rpy: [0, 0, 1], quat_xyzw: [0, 0, 0, 1]}}
rules:
  - {grasps: {arm/g2: "box/h[12"}, allow: true}
  - {grasps: {arm/g2: box/h2}, allow: maybe}
