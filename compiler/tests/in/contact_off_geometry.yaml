# Contacts that are not on their link's collision geometry (a 0.1 m box, a table whose top
# is at z = 0): warnings, the task still compiles.
version: 1
robots:
  arm: {urdf: models/arm.urdf}
objects:
  box:
    urdf: models/box.urdf
    contacts:
      bottom:
        link: base_link
        polygon: [[-0.05, -0.05, -0.06], [-0.05, 0.05, -0.06], [0.05, 0.05, -0.06], [0.05, -0.05, -0.06]]
environment:
  table:
    urdf: models/table.urdf
    contacts:
      top:
        link: base_link
        polygon: [[0.2, -0.5, -0.004], [0.8, -0.5, -0.004], [0.8, 0.5, -0.004], [0.2, 0.5, -0.004]]
problem:
  initial:
    poses:
      box: {xyz: [0.5, 0, 0.056]}
