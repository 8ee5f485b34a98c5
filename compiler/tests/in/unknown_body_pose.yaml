version: 1
robots:
  arm: {urdf: models/arm.urdf}
objects:
  box: {urdf: models/box.urdf}
problem:
  initial:
    poses:
      bxo: {xyz: [0.5, 0, 0.05]}
