version: 1
robots:
  arm: {urdf: models/arm.urdf}
objects:
  arm: {urdf: models/box.urdf}
