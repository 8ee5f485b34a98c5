version: 1
robots:
  arm: {urdf: models/arm.urdf}
objects:
  box:
    urdf: models/box.urdf
    handles:
      bottom: {link: base_link, clearance: 0.02}
    contacts:
      bottom: {link: base_link, polygon: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0]]}
