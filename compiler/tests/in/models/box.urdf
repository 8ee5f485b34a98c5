<?xml version="1.0"?>
<robot name="box">
  <link name="base_link">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
