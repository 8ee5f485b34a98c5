version: 1
robots:
  arm:
    urdf: models/arm.urdf.xacro
  other:
    urdf: models/xacro_arm.urdf
