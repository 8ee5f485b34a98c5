version: 1
robots:
  arm:
    urdf: package://no_such_description/urdf/arm.urdf
