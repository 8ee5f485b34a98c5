version: 1
robots:
  arm:
    urdf: models/arm.urdf
objects:
  box:
    urdf: models/box.urdf
    handles:
      side:
        pose: {xyz: [0.05, 0, 0]}
        clearance: 0.02
