<?xml version="1.0"?>
<!-- Talos humanoid for the agimus examples (written by make_talos.py).
     Kinematics and inertias: the published Talos figures (32 revolute joints);
     geometry: primitive shapes chosen for agimus. Units: m, rad, kg. -->
<robot name="talos">
  <link name="torso_2_link">
    <inertial>
      <origin xyz="-0.04551 -0.00053 0.16386" rpy="0.00000 0.00000 0.00000"/>
      <mass value="17.55011"/>
      <inertia ixx="0.37376900000" ixy="0.00063900000" ixz="0.01219600000" iyy="0.24790200000" iyz="0.00000700000" izz="0.28140400000"/>
    </inertial>
    <visual>
      <origin xyz="-0.05 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.22 0.26 0.28"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.05 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.22 0.26 0.28"/></geometry>
    </collision>
  </link>
  <link name="torso_1_link">
    <inertial>
      <origin xyz="0.00013 -0.00001 -0.01306" rpy="0.00000 0.00000 0.00000"/>
      <mass value="3.02433"/>
      <inertia ixx="0.00759400000" ixy="0.00000100000" ixz="-0.00004800000" iyy="0.00429200000" iyz="-0.00000100000" izz="0.00749700000"/>
    </inertial>
  </link>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.08222 0.00838 -0.07261" rpy="0.00000 0.00000 0.00000"/>
      <mass value="13.53810"/>
      <inertia ixx="0.06989000000" ixy="-0.00011700000" ixz="0.00023000000" iyy="0.03998200000" iyz="-0.00132500000" izz="0.08234500000"/>
    </inertial>
    <visual>
      <origin xyz="-0.03 0 -0.10" rpy="0 0 0"/>
      <geometry><box size="0.20 0.26 0.20"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.03 0 -0.10" rpy="0 0 0"/>
      <geometry><box size="0.20 0.26 0.20"/></geometry>
    </collision>
  </link>
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/>
    </inertial>
  </link>
  <link name="head_1_link">
    <inertial>
      <origin xyz="0.00120 0.00145 0.02165" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.65988"/>
      <inertia ixx="0.00122100000" ixy="-0.00000400000" ixz="0.00007000000" iyy="0.00092400000" iyz="-0.00004100000" izz="0.00103300000"/>
    </inertial>
  </link>
  <link name="head_2_link">
    <inertial>
      <origin xyz="-0.01036 -0.00037 0.13778" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.40353"/>
      <inertia ixx="0.00722500000" ixy="-0.00002500000" ixz="0.00032900000" iyy="0.00687300000" iyz="0.00004400000" izz="0.00437300000"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.01 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
    </collision>
  </link>
  <link name="rgbd_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.000030" ixy="0.0" ixz="0.0" iyy="0.000030" iyz="0.0" izz="0.000002"/>
    </inertial>
  </link>
  <link name="arm_left_1_link">
    <inertial>
      <origin xyz="-0.01346 0.0913 0.04812" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.42896"/>
      <inertia ixx="0.00555100000" ixy="-0.00073100000" ixz="0.00000800000" iyy="0.00167300000" iyz="-0.00006000000" izz="0.00582200000"/>
    </inertial>
    <visual>
      <origin xyz="0 0.06 0.04" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.06 0.04" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="arm_left_2_link">
    <inertial>
      <origin xyz="0.02607 0.00049 -0.05209" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.67729"/>
      <inertia ixx="0.00708700000" ixy="-0.00001400000" ixz="0.00214200000" iyy="0.00793600000" iyz="0.00003000000" izz="0.00378800000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="arm_left_3_link">
    <inertial>
      <origin xyz="0.00841 0.01428 -0.22291" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.47029"/>
      <inertia ixx="0.00433200000" ixy="0.00015300000" ixz="-0.00049600000" iyy="0.00434000000" iyz="-0.00060900000" izz="0.00254300000"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.17"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.01 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.17"/></geometry>
    </collision>
  </link>
  <link name="arm_left_4_link">
    <inertial>
      <origin xyz="-0.00655 -0.02107 -0.02612" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.10216"/>
      <inertia ixx="0.00221700000" ixy="-0.00010100000" ixz="0.00028800000" iyy="0.00241800000" iyz="-0.00039300000" izz="0.00111500000"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.17"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.01 0 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.17"/></geometry>
    </collision>
  </link>
  <link name="arm_left_5_link">
    <inertial>
      <origin xyz="-0.00006 0.00326 0.07963" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.77792"/>
      <inertia ixx="0.00349500000" ixy="-0.00001300000" ixz="-0.00001000000" iyy="0.00436800000" iyz="0.00009700000" izz="0.00228300000"/>
    </inertial>
  </link>
  <link name="arm_left_6_link">
    <inertial>
      <origin xyz="0.00002 -0.00197 -0.00059" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.30931"/>
      <inertia ixx="0.00010700000" ixy="0.00000000000" ixz="0.00000000000" iyy="0.00014100000" iyz="-0.00000000000" izz="0.00015400000"/>
    </inertial>
  </link>
  <link name="arm_left_7_link">
    <inertial>
      <origin xyz="0.007525 0.001378 -0.024630" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.308441"/>
      <inertia ixx="0.000309" ixy="0.000002" ixz="-0.000002" iyy="0.000219" iyz="0.000012" izz="0.000176"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>
  <link name="arm_right_1_link">
    <inertial>
      <origin xyz="-0.01346 -0.0913 0.04812" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.42896"/>
      <inertia ixx="0.00555100000" ixy="-0.00073100000" ixz="0.00000800000" iyy="0.00167300000" iyz="-0.00006000000" izz="0.00582200000"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.06 0.04" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.06 0.04" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="arm_right_2_link">
    <inertial>
      <origin xyz="0.02607 0.00049 -0.05209" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.67729"/>
      <inertia ixx="0.00708700000" ixy="-0.00001400000" ixz="0.00214200000" iyy="0.00793600000" iyz="0.00003000000" izz="0.00378800000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="arm_right_3_link">
    <inertial>
      <origin xyz="0.00841 0.01428 -0.22291" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.47029"/>
      <inertia ixx="0.00433200000" ixy="0.00015300000" ixz="-0.00049600000" iyy="0.00434000000" iyz="-0.00060900000" izz="0.00254300000"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.17"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.01 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.17"/></geometry>
    </collision>
  </link>
  <link name="arm_right_4_link">
    <inertial>
      <origin xyz="-0.00655 -0.02107 -0.02612" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.10216"/>
      <inertia ixx="0.00221700000" ixy="-0.00010100000" ixz="0.00028800000" iyy="0.00241800000" iyz="-0.00039300000" izz="0.00111500000"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.17"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.01 0 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.17"/></geometry>
    </collision>
  </link>
  <link name="arm_right_5_link">
    <inertial>
      <origin xyz="-0.00006 0.00326 0.07963" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.77792"/>
      <inertia ixx="0.00349500000" ixy="-0.00001300000" ixz="-0.00001000000" iyy="0.00436800000" iyz="0.00009700000" izz="0.00228300000"/>
    </inertial>
  </link>
  <link name="arm_right_6_link">
    <inertial>
      <origin xyz="0.00002 -0.00197 -0.00059" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.30931"/>
      <inertia ixx="0.00010700000" ixy="0.00000000000" ixz="0.00000000000" iyy="0.00014100000" iyz="-0.00000000000" izz="0.00015400000"/>
    </inertial>
  </link>
  <link name="arm_right_7_link">
    <inertial>
      <origin xyz="0.007525 0.001378 -0.024630" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.308441"/>
      <inertia ixx="0.000309" ixy="0.000002" ixz="-0.000002" iyy="0.000219" iyz="0.000012" izz="0.000176"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>
  <link name="wrist_right_ft_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="wrist_right_ft_tool_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="wrist_left_ft_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="wrist_left_ft_tool_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="gripper_left_base_link">
    <inertial>
      <origin xyz="-0.00534 0.00362 -0.02357" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.61585"/>
      <inertia ixx="0.00047200000" ixy="-0.00000800000" ixz="0.00003500000" iyy="0.00052100000" iyz="0.00000000000" izz="0.00069000000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.07 0.09 0.07"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.07 0.09 0.07"/></geometry>
    </collision>
  </link>
  <link name="gripper_left_motor_double_link">
    <inertial>
      <origin xyz="0.02270 0.01781 -0.00977" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.16889"/>
      <inertia ixx="0.001159" ixy="-0.00007000000" ixz="0.00003800000" iyy="0.001221" iyz="-0.00005300000" izz="0.001268"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.05 0.02 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.01 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.05 0.02 0.05"/></geometry>
    </collision>
  </link>
  <link name="gripper_right_base_link">
    <inertial>
      <origin xyz="-0.00534 0.00362 -0.02357" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.61585"/>
      <inertia ixx="0.00047200000" ixy="-0.00000800000" ixz="0.00003500000" iyy="0.00052100000" iyz="0.00000000000" izz="0.00069000000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.07 0.09 0.07"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.07 0.09 0.07"/></geometry>
    </collision>
  </link>
  <link name="gripper_right_motor_double_link">
    <inertial>
      <origin xyz="0.02270 0.01781 -0.00977" rpy="0.00000 0.00000 0.00000"/>
      <mass value="0.16889"/>
      <inertia ixx="0.001159" ixy="-0.00007000000" ixz="0.00003800000" iyy="0.001221" iyz="-0.00005300000" izz="0.001268"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.05 0.02 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.01 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.05 0.02 0.05"/></geometry>
    </collision>
  </link>
  <link name="leg_left_1_link">
    <inertial>
      <origin xyz="0.02320 -0.00009 0.04949" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.88569"/>
      <inertia ixx="0.00384800000" ixy="0.00003200000" ixz="-0.00082600000" iyy="0.00599400000" iyz="0.00007800000" izz="0.00322200000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="leg_left_2_link">
    <inertial>
      <origin xyz="0.01583 -0.00021 0.00619" rpy="0.00000 0.00000 0.00000"/>
      <mass value="2.37607"/>
      <inertia ixx="0.00342100000" ixy="-0.00011300000" ixz="-0.00022500000" iyy="0.00402400000" iyz="-0.00003100000" izz="0.00416400000"/>
    </inertial>
  </link>
  <link name="leg_left_3_link">
    <inertial>
      <origin xyz="0.00658 0.06563 -0.17278" rpy="0.00000 0.00000 0.00000"/>
      <mass value="6.82734"/>
      <inertia ixx="0.12390600000" ixy="-0.000412" ixz="-0.00205900000" iyy="0.10844700000" iyz="0.016725" izz="0.02781200000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.26"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.26"/></geometry>
    </collision>
  </link>
  <link name="leg_left_4_link">
    <inertial>
      <origin xyz="0.01520 0.02331 -0.12063" rpy="0.00000 0.00000 0.00000"/>
      <mass value="3.63668"/>
      <inertia ixx="0.03531500000" ixy="2.9e-05" ixz="-0.00016600000" iyy="0.02933600000" iyz="-0.001305" izz="0.01174000000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
  </link>
  <link name="leg_left_5_link">
    <inertial>
      <origin xyz="-0.01106 0.04708 0.05271" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.24433"/>
      <inertia ixx="0.01148700000" ixy="-0.000686" ixz="-0.00052600000" iyy="0.00952600000" iyz="0.002633" izz="0.00390800000"/>
    </inertial>
  </link>
  <link name="leg_left_6_link">
    <inertial>
      <origin xyz="-0.02087 -0.00019 -0.06059" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.59457"/>
      <inertia ixx="0.00383800000" ixy="0.00001600000" ixz="-0.00104100000" iyy="0.00657200000" iyz="-0.00001700000" izz="0.00504400000"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.21 0.13 0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.21 0.13 0.03"/></geometry>
    </collision>
  </link>
  <link name="left_sole_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.0001" ixy="0.0" ixz="0.0" iyy="0.0001" iyz="0.0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="leg_right_1_link">
    <inertial>
      <origin xyz="0.02320 -0.00009 0.04949" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.88569"/>
      <inertia ixx="0.00384800000" ixy="0.00003200000" ixz="-0.00082600000" iyy="0.00599400000" iyz="0.00007800000" izz="0.00322200000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="leg_right_2_link">
    <inertial>
      <origin xyz="0.01583 -0.00021 0.00619" rpy="0.00000 0.00000 0.00000"/>
      <mass value="2.37607"/>
      <inertia ixx="0.00342100000" ixy="-0.00011300000" ixz="-0.00022500000" iyy="0.00402400000" iyz="-0.00003100000" izz="0.00416400000"/>
    </inertial>
  </link>
  <link name="leg_right_3_link">
    <inertial>
      <origin xyz="0.00658 -0.06563 -0.17278" rpy="0.00000 0.00000 0.00000"/>
      <mass value="6.82734"/>
      <inertia ixx="0.12390600000" ixy="0.000412" ixz="-0.00205900000" iyy="0.10844700000" iyz="-0.016725" izz="0.02781200000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.26"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.26"/></geometry>
    </collision>
  </link>
  <link name="leg_right_4_link">
    <inertial>
      <origin xyz="0.01520 -0.02331 -0.12063" rpy="0.00000 0.00000 0.00000"/>
      <mass value="3.63668"/>
      <inertia ixx="0.03531500000" ixy="-2.9e-05" ixz="-0.00016600000" iyy="0.02933600000" iyz="0.001305" izz="0.01174000000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
  </link>
  <link name="leg_right_5_link">
    <inertial>
      <origin xyz="-0.01106 -0.04708 0.05271" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.24433"/>
      <inertia ixx="0.01148700000" ixy="0.000686" ixz="-0.00052600000" iyy="0.00952600000" iyz="-0.002633" izz="0.00390800000"/>
    </inertial>
  </link>
  <link name="leg_right_6_link">
    <inertial>
      <origin xyz="-0.02087 -0.00019 -0.06059" rpy="0.00000 0.00000 0.00000"/>
      <mass value="1.59457"/>
      <inertia ixx="0.00383800000" ixy="0.00001600000" ixz="-0.00104100000" iyy="0.00657200000" iyz="-0.00001700000" izz="0.00504400000"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.21 0.13 0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.21 0.13 0.03"/></geometry>
    </collision>
  </link>
  <link name="right_sole_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.0001" ixy="0.0" ixz="0.0" iyy="0.0001" iyz="0.0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="torso_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="torso_1_link"/>
    <origin xyz="0.0 0.0 0.0722" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="78.0" lower="-1.308996939" upper="1.308996939" velocity="5.4"/>
  </joint>
  <joint name="torso_2_joint" type="revolute">
    <parent link="torso_1_link"/>
    <child link="torso_2_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="78.0" lower="-0.261799387799" upper="0.785398163397" velocity="5.4"/>
  </joint>
  <joint name="imu_joint" type="fixed">
    <parent link="torso_2_link"/>
    <child link="imu_link"/>
    <origin xyz="0.04925 0 0.078" rpy="3.14159265359 0 1.57079632679"/>
  </joint>
  <joint name="head_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="head_1_link"/>
    <origin xyz="0.00000 0.00000 0.31600" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="8.0" lower="-0.261799387799" upper="0.785398163397" velocity="1.0"/>
  </joint>
  <joint name="head_2_joint" type="revolute">
    <parent link="head_1_link"/>
    <child link="head_2_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="4.0" lower="-1.308996939" upper="1.308996939" velocity="1.0"/>
  </joint>
  <joint name="rgbd_joint" type="fixed">
    <parent link="head_2_link"/>
    <child link="rgbd_link"/>
    <origin xyz="0.066 0.0 0.1982" rpy="0 0 0"/>
  </joint>
  <joint name="arm_left_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_left_1_link"/>
    <origin xyz="0.00000 0.1575 0.23200" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="44.64" lower="-1.57079632679" upper="0.523598775598" velocity="2.7"/>
  </joint>
  <joint name="arm_left_2_joint" type="revolute">
    <parent link="arm_left_1_link"/>
    <child link="arm_left_2_link"/>
    <origin xyz="0.00493 0.1365 0.04673" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="22.32" lower="0.0" upper="2.87979326579" velocity="3.66"/>
  </joint>
  <joint name="arm_left_3_joint" type="revolute">
    <parent link="arm_left_2_link"/>
    <child link="arm_left_3_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="17.86" lower="-2.44346095279" upper="2.44346095279" velocity="4.58"/>
  </joint>
  <joint name="arm_left_4_joint" type="revolute">
    <parent link="arm_left_3_link"/>
    <child link="arm_left_4_link"/>
    <origin xyz="0.02000 0.00000 -0.27300" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="17.86" lower="-2.35619449019" upper="0.0" velocity="4.58"/>
  </joint>
  <joint name="arm_left_5_joint" type="revolute">
    <parent link="arm_left_4_link"/>
    <child link="arm_left_5_link"/>
    <origin xyz="-0.02000 0.00000 -0.26430" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="3" lower="-2.53072741539" upper="2.53072741539" velocity="1.95"/>
  </joint>
  <joint name="arm_left_6_joint" type="revolute">
    <parent link="arm_left_5_link"/>
    <child link="arm_left_6_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="6.6" lower="-1.3962634016" upper="1.3962634016" velocity="1.76"/>
  </joint>
  <joint name="arm_left_7_joint" type="revolute">
    <parent link="arm_left_6_link"/>
    <child link="arm_left_7_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="6.6" lower="-0.698131700798" upper="0.698131700798" velocity="1.76"/>
  </joint>
  <joint name="arm_right_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_right_1_link"/>
    <origin xyz="0.00000 -0.1575 0.23200" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="44.64" lower="-0.523598775598" upper="1.57079632679" velocity="2.7"/>
  </joint>
  <joint name="arm_right_2_joint" type="revolute">
    <parent link="arm_right_1_link"/>
    <child link="arm_right_2_link"/>
    <origin xyz="0.00493 -0.1365 0.04673" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="22.32" lower="-2.87979326579" upper="0.0" velocity="3.66"/>
  </joint>
  <joint name="arm_right_3_joint" type="revolute">
    <parent link="arm_right_2_link"/>
    <child link="arm_right_3_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="17.86" lower="-2.44346095279" upper="2.44346095279" velocity="4.58"/>
  </joint>
  <joint name="arm_right_4_joint" type="revolute">
    <parent link="arm_right_3_link"/>
    <child link="arm_right_4_link"/>
    <origin xyz="0.02000 0.00000 -0.27300" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="17.86" lower="-2.35619449019" upper="0.0" velocity="4.58"/>
  </joint>
  <joint name="arm_right_5_joint" type="revolute">
    <parent link="arm_right_4_link"/>
    <child link="arm_right_5_link"/>
    <origin xyz="-0.02000 0.00000 -0.26430" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="3" lower="-2.53072741539" upper="2.53072741539" velocity="1.95"/>
  </joint>
  <joint name="arm_right_6_joint" type="revolute">
    <parent link="arm_right_5_link"/>
    <child link="arm_right_6_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="6.6" lower="-1.3962634016" upper="1.3962634016" velocity="1.76"/>
  </joint>
  <joint name="arm_right_7_joint" type="revolute">
    <parent link="arm_right_6_link"/>
    <child link="arm_right_7_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="6.6" lower="-0.698131700798" upper="0.698131700798" velocity="1.76"/>
  </joint>
  <joint name="wrist_right_ft_joint" type="fixed">
    <parent link="arm_right_7_link"/>
    <child link="wrist_right_ft_link"/>
    <origin xyz="0 0 -0.051" rpy="0.0 0 -1.57079632679"/>
  </joint>
  <joint name="wrist_right_tool_joint" type="fixed">
    <parent link="wrist_right_ft_link"/>
    <child link="wrist_right_ft_tool_link"/>
    <origin xyz="0 0 -0.012725" rpy="0 0 -1.57079632679"/>
  </joint>
  <joint name="wrist_left_ft_joint" type="fixed">
    <parent link="arm_left_7_link"/>
    <child link="wrist_left_ft_link"/>
    <origin xyz="0 0 -0.051" rpy="0.0 0 -4.71238898038"/>
  </joint>
  <joint name="wrist_left_tool_joint" type="fixed">
    <parent link="wrist_left_ft_link"/>
    <child link="wrist_left_ft_tool_link"/>
    <origin xyz="0 0 -0.012725" rpy="0 0 4.71238898038"/>
  </joint>
  <joint name="gripper_left_base_link_joint" type="fixed">
    <parent link="wrist_left_ft_tool_link"/>
    <child link="gripper_left_base_link"/>
    <origin xyz="0.00000 0.00000 -0.02875" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_left_joint" type="revolute">
    <parent link="gripper_left_base_link"/>
    <child link="gripper_left_motor_double_link"/>
    <origin xyz="0.0 0.02025 -0.03" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1.0" lower="-1.0471975512" upper="0.0" velocity="1.0"/>
  </joint>
  <joint name="gripper_right_base_link_joint" type="fixed">
    <parent link="wrist_right_ft_tool_link"/>
    <child link="gripper_right_base_link"/>
    <origin xyz="0.00000 0.00000 -0.02875" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_joint" type="revolute">
    <parent link="gripper_right_base_link"/>
    <child link="gripper_right_motor_double_link"/>
    <origin xyz="0.0 0.02025 -0.03" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1.0" lower="-1.0471975512" upper="0.0" velocity="1.0"/>
  </joint>
  <joint name="leg_left_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="leg_left_1_link"/>
    <origin xyz="-0.02 0.085 -0.27105" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-0.349065850399" upper="1.57079632679" velocity="3.87"/>
  </joint>
  <joint name="leg_left_2_joint" type="revolute">
    <parent link="leg_left_1_link"/>
    <child link="leg_left_2_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="160" lower="-0.5236" upper="0.5236" velocity="5.8"/>
  </joint>
  <joint name="leg_left_3_joint" type="revolute">
    <parent link="leg_left_2_link"/>
    <child link="leg_left_3_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="160" lower="-2.095" upper="0.7" velocity="5.8"/>
  </joint>
  <joint name="leg_left_4_joint" type="revolute">
    <parent link="leg_left_3_link"/>
    <child link="leg_left_4_link"/>
    <origin xyz="0.00000 0.00000 -0.38000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="300" lower="0" upper="2.618" velocity="7"/>
  </joint>
  <joint name="leg_left_5_joint" type="revolute">
    <parent link="leg_left_4_link"/>
    <child link="leg_left_5_link"/>
    <origin xyz="0.00000 0.00000 -0.32500" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="160" lower="-1.309" upper="0.768" velocity="5.8"/>
  </joint>
  <joint name="leg_left_6_joint" type="revolute">
    <parent link="leg_left_5_link"/>
    <child link="leg_left_6_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="100" lower="-0.5236" upper="0.5236" velocity="4.8"/>
  </joint>
  <joint name="leg_left_sole_fix_joint" type="fixed">
    <parent link="leg_left_6_link"/>
    <child link="left_sole_link"/>
    <origin xyz="0.00 0.00 -0.107" rpy="0 0 0"/>
  </joint>
  <joint name="leg_right_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="leg_right_1_link"/>
    <origin xyz="-0.02 -0.085 -0.27105" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-1.57079632679" upper="0.349065850399" velocity="3.87"/>
  </joint>
  <joint name="leg_right_2_joint" type="revolute">
    <parent link="leg_right_1_link"/>
    <child link="leg_right_2_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="160" lower="-0.5236" upper="0.5236" velocity="5.8"/>
  </joint>
  <joint name="leg_right_3_joint" type="revolute">
    <parent link="leg_right_2_link"/>
    <child link="leg_right_3_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="160" lower="-2.095" upper="0.7" velocity="5.8"/>
  </joint>
  <joint name="leg_right_4_joint" type="revolute">
    <parent link="leg_right_3_link"/>
    <child link="leg_right_4_link"/>
    <origin xyz="0.00000 0.00000 -0.38000" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="300" lower="0" upper="2.618" velocity="7"/>
  </joint>
  <joint name="leg_right_5_joint" type="revolute">
    <parent link="leg_right_4_link"/>
    <child link="leg_right_5_link"/>
    <origin xyz="0.00000 0.00000 -0.32500" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="160" lower="-1.309" upper="0.768" velocity="5.8"/>
  </joint>
  <joint name="leg_right_6_joint" type="revolute">
    <parent link="leg_right_5_link"/>
    <child link="leg_right_6_link"/>
    <origin xyz="0.00000 0.00000 0.00000" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="100" lower="-0.5236" upper="0.5236" velocity="4.8"/>
  </joint>
  <joint name="leg_right_sole_fix_joint" type="fixed">
    <parent link="leg_right_6_link"/>
    <child link="right_sole_link"/>
    <origin xyz="0.00 0.00 -0.107" rpy="0 0 0"/>
  </joint>
</robot>
