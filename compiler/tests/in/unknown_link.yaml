version: 1
robots:
  arm: {urdf: models/arm.urdf}
objects:
  box:
    urdf: models/box.urdf
    handles:
      side: {link: base_lnik, clearance: 0.02}
