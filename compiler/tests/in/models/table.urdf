<?xml version="1.0"?>
<robot name="table">
  <link name="base_link">
    <collision><origin xyz="0.5 0 -0.01"/><geometry><box size="0.6 1.0 0.02"/></geometry></collision>
  </link>
</robot>
