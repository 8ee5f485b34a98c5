<?xml version="1.0"?>
<!-- UR5 arm for the agimus examples.
     Kinematics (joint origins, axes, limits) and inertias take the published UR5 figures;
     collision and visual geometry are primitive cylinders, spheres and boxes written for
     agimus. Frames: base_link at the robot base, z up; tool0 is the flange, z out of it.
     Units: m, rad, kg. -->
<robot name="ur5">
  <link name="base_link">
    <inertial>
      <mass value="4.0"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00443333156" ixy="0" ixz="0" iyy="0.00443333156" iyz="0" izz="0.0072"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <mass value="3.7"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.010267495893" ixy="0" ixz="0" iyy="0.010267495893" iyz="0" izz="0.00666"/>
    </inertial>
    <visual>
      <origin xyz="0 0.07 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.07 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.570796325 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <mass value="8.393"/>
      <origin xyz="0 0 0.28" rpy="0 0 0"/>
      <inertia ixx="0.22689067591" ixy="0" ixz="0" iyy="0.22689067591" iyz="0" izz="0.0151074"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.054" length="0.30"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.054" length="0.30"/></geometry>
    </collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <mass value="2.275"/>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <inertia ixx="0.049443313556" ixy="0" ixz="0" iyy="0.049443313556" iyz="0" izz="0.004095"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.196" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.28"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.196" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.28"/></geometry>
    </collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.570796325 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28.0" lower="-3.14159265" upper="3.14159265" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <mass value="1.219"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.111172755531" ixy="0" ixz="0" iyy="0.111172755531" iyz="0" izz="0.21942"/>
    </inertial>
    <visual>
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="28.0" lower="-3.14159265" upper="3.14159265" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <mass value="1.219"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.111172755531" ixy="0" ixz="0" iyy="0.111172755531" iyz="0" izz="0.21942"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28.0" lower="-3.14159265" upper="3.14159265" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <mass value="0.1879"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.0171364731454" ixy="0" ixz="0" iyy="0.0171364731454" iyz="0" izz="0.033822"/>
    </inertial>
    <visual>
      <origin xyz="0 0.06 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.06 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.570796325 0 0"/>
  </joint>
  <!-- Flange with a two-finger gripper: palm plate and two fingers, 6 cm apart. -->
  <link name="tool0">
    <inertial>
      <mass value="0.2"/>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.005 0.02 0.05"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.03 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.005 0.02 0.05"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.065 0.02 0.005"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.005 0.02 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.03 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.005 0.02 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.065 0.02 0.005"/></geometry>
    </collision>
  </link>
</robot>
