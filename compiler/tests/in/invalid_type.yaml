version: 1
robots:
  arm:
    urdf: models/arm.urdf
    grippers:
      pinch: {link: tool0, clearance: far}
