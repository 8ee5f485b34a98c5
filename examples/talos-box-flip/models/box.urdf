<?xml version="1.0"?>
<!-- A 15 cm cube, 0.4 kg, frame at its centre. Its handles (virtual bars 3 cm above the top
     face and below the bottom face) and contact faces are declared in the task file. -->
<robot name="box">
  <link name="base_link">
    <inertial>
      <mass value="0.4"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.0015" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.0015"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.15 0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.15 0.15"/></geometry>
    </collision>
  </link>
</robot>
