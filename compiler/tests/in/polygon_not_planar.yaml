version: 1
robots:
  arm: {urdf: models/arm.urdf}
environment:
  table:
    urdf: models/table.urdf
    contacts:
      top:
        link: base_link
        polygon:
          - [0.2, -0.5, 0]
          - [0.8, -0.5, 0]
          - [0.8, 0.5, 0.1]
          - [0.2, 0.5, 0]
