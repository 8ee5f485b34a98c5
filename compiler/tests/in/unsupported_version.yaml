version: 2
robots:
  arm: {urdf: models/arm.urdf}
