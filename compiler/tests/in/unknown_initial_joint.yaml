version: 1
robots:
  arm: {urdf: models/arm.urdf}
problem:
  initial:
    joints:
      arm/shoulder_joint: 0.1
      arm/elbow: 0.2
      elbow_joint: 0.3
