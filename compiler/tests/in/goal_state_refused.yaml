version: 1
robots:
  arm: {urdf: models/arm.urdf, srdf: models/arm.srdf}
objects:
  box: {urdf: models/box.urdf, srdf: models/box.srdf}
rules:
  - {grasps: {arm/hand: box/top}, allow: false}
  - {grasps: {arm/hand: ""}, allow: true}
problem:
  initial:
    poses: {box: {xyz: [0.4, 0, 0.05]}}
  goal:
    grasps: {arm/hand: box/top}
