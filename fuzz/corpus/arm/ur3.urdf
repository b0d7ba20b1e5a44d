<?xml version="1.0"?>
<!--
  Universal Robots UR3 as a URDF: the same arm as configs/arms/ur3.toml, written for armtune from
  the same published data (not converted from ur_description, whose inertias differ).
  Sources:
  - Kinematics (standard DH d, a, alpha), masses and centres of mass: Universal Robots, "DH
    parameters for calculations of kinematics and dynamics" (UR3 column), as also shipped in ROS
    ur_description config/ur3/physical_parameters.yaml.
  - Effort limits 56/56/28/12/12/12 N m, velocity limits pi (joints 1-3) / 2 pi (joints 4-6) rad/s,
    working range +-360 deg on joints 1-5 and infinite rotation on joint 6 (continuous here): UR3
    technical specifications (limits also in ur_description joint_limits.yaml).
  - Inertias: UR publishes none; each link is the same solid cylinder as in ur3.toml (radius,
    length and axis noted per link; I_axis = m r^2 / 2, I_across = m (3 r^2 + l^2) / 12): our
    documented approximation, not UR data.
  - <dynamics damping friction>: the viscous and Coulomb friction of ur3.toml (our defaults);
    armtune's friction smoothing, Stribeck terms and gravity come from the [urdf] side table
    (configs/ur3-urdf.toml, configs/arms/urdf-defaults.toml).
  Frames: joint i's origin is the fixed part of DH row i-1, Trans(a, 0, d) Rot_x(alpha), so each
  link frame is DH frame i-1 turned by q_i about z. A link's <inertial> origin is DH frame i
  expressed in that link frame (xyz = (a_i, 0, d_i) + Rot_x(alpha_i) times the DH centre of mass,
  rpy = (alpha_i, 0, 0)), so the inertia tensors are the DH-frame cylinders of ur3.toml unchanged.
  The flange link is DH frame 6. No visual or collision geometry (no meshes to resolve).
-->
<robot name="ur3">
  <link name="base_link"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
    <dynamics damping="0.3" friction="0.8"/>
  </joint>
  <link name="shoulder_link">  <!-- link 1: solid cylinder r = 0.06 m, l = 0.15 m, axis y (DH frame 1) -->
    <inertial>
      <origin xyz="0 0 0.1319" rpy="1.5707963267948966 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00555" iyy="0.0036" izz="0.00555" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1519" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
    <dynamics damping="0.3" friction="0.8"/>
  </joint>
  <link name="upper_arm_link">  <!-- link 2: solid cylinder r = 0.054 m, l = 0.24365 m, axis x (DH frame 2) -->
    <inertial>
      <origin xyz="-0.11365 0 0.1157" rpy="0 0 0"/>
      <mass value="3.42"/>
      <inertia ixx="0.00498636" iyy="0.01941229691" izz="0.01941229691" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.24365 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="forearm_link">  <!-- link 3: solid cylinder r = 0.04 m, l = 0.21325 m, axis x (DH frame 3) -->
    <inertial>
      <origin xyz="-0.16325 0 0.0238" rpy="0 0 0"/>
      <mass value="1.26"/>
      <inertia ixx="0.001008" iyy="0.005278934062" izz="0.005278934062" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.21325 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
    <dynamics damping="0.02" friction="0.05"/>
  </joint>
  <link name="wrist_1_link">  <!-- link 4: solid cylinder r = 0.03 m, l = 0.09 m, axis z (DH frame 4) -->
    <inertial>
      <origin xyz="0 -0.01 0.11235" rpy="1.5707963267948966 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00072" iyy="0.00072" izz="0.00036" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.11235" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
    <dynamics damping="0.02" friction="0.05"/>
  </joint>
  <link name="wrist_2_link">  <!-- link 5: solid cylinder r = 0.03 m, l = 0.09 m, axis z (DH frame 5) -->
    <inertial>
      <origin xyz="0 0.01 0.08535" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00072" iyy="0.00072" izz="0.00036" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="continuous">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.08535" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12" velocity="6.283185307179586"/>
    <dynamics damping="0.005" friction="0.01"/>
  </joint>
  <link name="wrist_3_link">  <!-- link 6: solid cylinder r = 0.03 m, l = 0.03 m, axis z (DH frame 6) -->
    <inertial>
      <origin xyz="0 0 0.0619" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000105" iyy="0.000105" izz="0.0001575" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">  <!-- DH frame 6: d6 along z of the wrist 3 link -->
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
