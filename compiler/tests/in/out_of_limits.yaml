version: 1
robots:
  arm: {urdf: models/arm.urdf}
problem:
  goal:
    joints:
      arm/elbow_joint: 3.5
