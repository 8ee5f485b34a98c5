version: 1
robots:
  arm: {urdf: models/arm.urdf, srdf: models/arm.srdf}
objects:
  box: {urdf: models/box.urdf, srdf: models/box.srdf}
rules:
  - {grasps: {arm/hnd: box/top}, allow: true}
  - {grasps: {"arm/.*": "box/tpo"}, allow: true}
