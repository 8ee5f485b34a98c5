<?xml version="1.0"?>
<!-- Table for the Talos example: a 4 cm slab whose top is at z = 0.8 in the table frame,
     x in [0.25, 0.8], y in [-0.4, 0.4], on one central pillar. The table frame is on the
     floor; its pose is estimated (free-flyer root in the task). -->
<robot name="table">
  <link name="base_link">
    <inertial>
      <mass value="20"/>
      <origin xyz="0.525 0 0.5" rpy="0 0 0"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0.525 0 0.78" rpy="0 0 0"/>
      <geometry><box size="0.55 0.8 0.04"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.6 0 0.38" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.76"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.525 0 0.78" rpy="0 0 0"/>
      <geometry><box size="0.55 0.8 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.6 0 0.38" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.76"/></geometry>
    </collision>
  </link>
</robot>
