<?xml version="1.0"?>
<!-- Table slab shared by the two arms: top at z = 0, x in [0.25, 0.85], y in [-0.8, 0.8]. -->
<robot name="table">
  <link name="base_link">
    <visual>
      <origin xyz="0.55 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.6 1.6 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.55 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.6 1.6 0.04"/></geometry>
    </collision>
  </link>
</robot>
