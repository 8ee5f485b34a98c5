version: 1
robts: {}
robots:
  arm:
    urdf: models/arm.urdf
    grippers:
      pinch: {link: tool0, clearence: 0.01}
