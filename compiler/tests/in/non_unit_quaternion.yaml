version: 1
robots:
  arm:
    urdf: models/arm.urdf
    base_pose: {xyz: [0, 0, 0.5], quat_xyzw: [0, 0, 0, 2]}
