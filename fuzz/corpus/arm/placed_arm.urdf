<?xml version="1.0"?>
<!-- A 4-joint test arm that no DH table describes (tests/test_plants_urdf.cpp, test_plants_mujoco.cpp):
     rpy-rotated joint origins, an unaligned axis, a -y axis, a continuous joint, rotated inertial
     origins with products of inertia, a fixed joint carrying an inertial in the middle of the
     chain, a fixed side branch with an inertial, a fixed mount with an inertial before the first
     joint (the base: not used) and a massless tool frame at the end. Numbers are arbitrary. -->
<robot name="placed_arm">
  <link name="world"/>
  <joint name="mount_joint" type="fixed">
    <parent link="world"/>
    <child link="mount"/>
    <origin xyz="0.05 0 0.1" rpy="0 0.2 0.1"/>
  </joint>
  <link name="mount">
    <inertial><origin xyz="0 0 0.02"/><mass value="3"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="mount"/>
    <child link="l1"/>
    <origin xyz="0 0 0.12" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="40" velocity="2"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.02 0.01 0.05" rpy="0.2 0.1 -0.3"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" iyy="0.005" izz="0.003" ixy="0.0002" ixz="-0.0001" iyz="0.0003"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="l1_cover_joint" type="fixed">
    <parent link="l1"/>
    <child link="l1_cover"/>
    <origin xyz="-0.03 0.04 0.06" rpy="0.5 0 0"/>
  </joint>
  <link name="l1_cover">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.3"/><inertia ixx="0.0002" iyy="0.0003" izz="0.0004" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.05 0.02 0.2" rpy="1.2 0 0.4"/>
    <axis xyz="0.3 -0.5 0.81"/>
    <limit lower="-2" upper="2.5" effort="30" velocity="2.5"/>
    <dynamics damping="0.1" friction="0.3"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.12 -0.01 0.02" rpy="0 0.3 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.002" iyy="0.009" izz="0.0085" ixy="-0.0001" ixz="0.0002" iyz="0"/>
    </inertial>
    <collision><geometry><cylinder radius="0.03" length="0.25"/></geometry></collision>
  </link>
  <joint name="sensor_joint" type="fixed">
    <parent link="l2"/>
    <child link="sensor"/>
    <origin xyz="0.2 0 0.03" rpy="0 0.5 0"/>
  </joint>
  <link name="sensor">
    <inertial><origin xyz="0 0.01 0" rpy="0.3 0 0.2"/><mass value="0.4"/><inertia ixx="0.0003" iyy="0.0002" izz="0.00025" ixy="0" ixz="0" iyz="0.00001"/></inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="sensor"/>
    <child link="l3"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.5" upper="2.5" effort="15" velocity="3"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.01 0.08 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0015" iyy="0.0006" izz="0.0014" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="j4" type="continuous">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0 0.1 0.05" rpy="-0.7 0.2 1.1"/>
    <axis xyz="0 -1 0"/>
    <limit effort="8" velocity="4"/>
    <dynamics damping="0.02" friction="0.05"/>
  </joint>
  <link name="l4">
    <inertial>
      <origin xyz="0 0.03 0.01" rpy="0.1 0.2 0.3"/>
      <mass value="0.35"/>
      <inertia ixx="0.0002" iyy="0.00015" izz="0.00022" ixy="0.00001" ixz="0" iyz="-0.00002"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="l4"/>
    <child link="tool"/>
    <origin xyz="0 0.06 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool"/>
</robot>
