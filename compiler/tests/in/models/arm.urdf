<?xml version="1.0"?>
<!-- A two-joint arm with a one-finger gripper, for the task-file tests. -->
<robot name="arm">
  <link name="base_link"/>
  <link name="upper_link"/>
  <link name="fore_link"/>
  <link name="tool0"/>
  <link name="finger_link"/>
  <joint name="shoulder_joint" type="revolute">
    <parent link="base_link"/><child link="upper_link"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_link"/><child link="fore_link"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="2"/>
  </joint>
  <joint name="wrist_joint" type="continuous">
    <parent link="fore_link"/><child link="tool0"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="finger_joint" type="prismatic">
    <parent link="tool0"/><child link="finger_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="5" velocity="0.1"/>
  </joint>
</robot>
