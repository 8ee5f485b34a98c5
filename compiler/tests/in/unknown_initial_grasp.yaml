version: 1
robots:
  arm: {urdf: models/arm.urdf, srdf: models/arm.srdf}
objects:
  box: {urdf: models/box.urdf, srdf: models/box.srdf}
problem:
  initial:
    grasps:
      arm/hnad: box/top
      arm/hand: box/tpo
    poses: {box: {xyz: [0.4, 0, 0.05]}}
