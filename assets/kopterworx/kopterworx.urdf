<?xml version="1.0"?>
<!-- Kopterworx quadcopter of Batinovic et al.: 1.2 m x 1.2 m x 0.45 m, 9.5 kg with
     batteries and a Velodyne VLP-16. X configuration, 18" propellers, hubs
     0.52 m from the centre. Body frame FLU (x forward, y left, z up), origin at
     the centre of mass. Rotor constants that URDF cannot express (thrust,
     motor lag, drag torque, spin directions) are in rotors.yaml beside this file. -->
<robot name="kopterworx">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="9.5"/>
      <!-- hull + batteries (6.3 kg) as a 0.42 x 0.42 x 0.2 m box, four 0.8 kg
           motor/arm/prop groups at 0.52 m: Ixx = Iyy ~ 0.19 + 4*0.8*0.37^2 = 0.63,
           Izz ~ 0.19 + 4*0.8*0.52^2 = 1.05 (kg m^2) -->
      <inertia ixx="0.63" ixy="0" ixz="0" iyy="0.63" iyz="0" izz="1.05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/frame.obj" scale="1 1 1"/></geometry>
    </visual>
    <collision name="hull">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.42 0.42 0.22"/></geometry>
    </collision>
    <collision name="skids">
      <origin xyz="0 0 -0.165" rpy="0 0 0"/>
      <geometry><box size="0.75 0.48 0.12"/></geometry>
    </collision>
  </link>

  <link name="rotor_0">  <!-- front left -->
    <collision><geometry><cylinder radius="0.23" length="0.06"/></geometry></collision>
  </link>
  <link name="rotor_1">  <!-- rear left -->
    <collision><geometry><cylinder radius="0.23" length="0.06"/></geometry></collision>
  </link>
  <link name="rotor_2">  <!-- rear right -->
    <collision><geometry><cylinder radius="0.23" length="0.06"/></geometry></collision>
  </link>
  <link name="rotor_3">  <!-- front right -->
    <collision><geometry><cylinder radius="0.23" length="0.06"/></geometry></collision>
  </link>
  <link name="lidar">   <!-- Velodyne VLP-16 optical centre -->
    <collision><geometry><cylinder radius="0.052" length="0.072"/></geometry></collision>
  </link>

  <joint name="rotor_0_joint" type="fixed">
    <parent link="base_link"/><child link="rotor_0"/>
    <origin xyz="0.37 0.37 0.10" rpy="0 0 0"/>
  </joint>
  <joint name="rotor_1_joint" type="fixed">
    <parent link="base_link"/><child link="rotor_1"/>
    <origin xyz="-0.37 0.37 0.10" rpy="0 0 0"/>
  </joint>
  <joint name="rotor_2_joint" type="fixed">
    <parent link="base_link"/><child link="rotor_2"/>
    <origin xyz="-0.37 -0.37 0.10" rpy="0 0 0"/>
  </joint>
  <joint name="rotor_3_joint" type="fixed">
    <parent link="base_link"/><child link="rotor_3"/>
    <origin xyz="0.37 -0.37 0.10" rpy="0 0 0"/>
  </joint>
  <joint name="lidar_joint" type="fixed">
    <parent link="base_link"/><child link="lidar"/>
    <origin xyz="0 0 0.189" rpy="0 0 0"/>
  </joint>
</robot>
