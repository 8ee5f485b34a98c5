version: 1
robots:
  arm:
    urdf: models/arm.urdf
    srdf: models/arm_missing.srdf
