<?xml version="1.0"?>
<!-- A 20 cm bar, 3 cm square section, 0.15 kg; frame at its centre, long axis x. -->
<robot name="bar">
  <link name="base_link">
    <inertial>
      <mass value="0.15"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="2.3e-5" ixy="0" ixz="0" iyy="5.1e-4" iyz="0" izz="5.1e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.03 0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.03 0.03"/></geometry>
    </collision>
  </link>
</robot>
