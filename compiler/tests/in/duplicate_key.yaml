version: 1
robots:
  arm:
    urdf: models/arm.urdf
    srdf: models/arm.srdf
    urdf: models/other.urdf
