<?xml version="1.0"?>
<!-- A U-shaped holder for the UR5 example's box (mesh holder.obj, metres). The opening's
     centre is at (0.10, 0.11, 0) in the link frame. -->
<robot name="holder">
  <link name="base_link">
    <visual><geometry><mesh filename="holder.obj"/></geometry></visual>
    <collision><geometry><mesh filename="holder.obj"/></geometry></collision>
  </link>
</robot>
