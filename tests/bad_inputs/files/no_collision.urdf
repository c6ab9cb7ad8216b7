<?xml version="1.0"?>
<!-- A rigid body with mass and inertia but no collision geometry. -->
<robot name="ghost">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <link name="lidar"/>
  <joint name="lidar_joint" type="fixed">
    <parent link="base_link"/><child link="lidar"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
</robot>
