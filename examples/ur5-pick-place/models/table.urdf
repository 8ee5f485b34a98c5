<?xml version="1.0"?>
<!-- Table slab, 4 cm thick: top surface at z = 0 in the table frame, x in [0.25, 0.85],
     y in [-0.5, 0.5]. -->
<robot name="table">
  <link name="base_link">
    <visual>
      <origin xyz="0.55 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.6 1.0 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.55 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.6 1.0 0.04"/></geometry>
    </collision>
  </link>
</robot>
