<?xml version="1.0"?>
<!-- Project-owned model for the MuJoCo oracle (tests/oracle): a branching tree with revolute joints
     about non-unit arbitrary axes, a continuous and a prismatic joint, fixed joints carrying mass
     (one with a moving joint below it), inertial frames rotated by rpy, and a massless fixed leaf.
     Masses in kg, lengths in m, inertias in kg m^2 (all satisfy the triangle inequality). -->
<robot name="oracle_mixed_tree">
  <link name="base_link">
    <inertial>
      <origin xyz="0.02 -0.01 0.05" rpy="0.1 -0.2 0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.031" ixy="0.002" ixz="-0.001" iyy="0.027" iyz="0.0015" izz="0.040"/>
    </inertial>
  </link>

  <!-- Branch A: revolute (non-unit axis) - continuous - prismatic, with a massive fixed child. -->
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <origin xyz="0.1 0.05 0.2" rpy="0.3 0.1 -0.4"/>
    <axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-2.0" upper="1.5" effort="50" velocity="3"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.0 0.01 0.15" rpy="-0.5 0.25 1.1"/>
      <mass value="1.2"/>
      <inertia ixx="0.012" ixy="-0.0008" ixz="0.0005" iyy="0.011" iyz="0.0003" izz="0.004"/>
    </inertial>
  </link>
  <joint name="upper_arm_camera_mount" type="fixed">
    <parent link="upper_arm"/>
    <child link="upper_arm_camera"/>
    <origin xyz="0.03 -0.04 0.1" rpy="1.2 -0.7 0.4"/>
  </joint>
  <link name="upper_arm_camera">
    <inertial>
      <origin xyz="0.01 0.0 -0.02" rpy="0.4 0.9 -0.3"/>
      <mass value="0.35"/>
      <inertia ixx="0.0006" ixy="0.00005" ixz="0.0" iyy="0.0005" iyz="-0.00004" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.0 0.02 0.3" rpy="0 0.2 0"/>
    <axis xyz="1 2 -0.5"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.01 0.0 0.12" rpy="0.7 -1.0 0.2"/>
      <mass value="0.8"/>
      <inertia ixx="0.006" ixy="0.0004" ixz="-0.0002" iyy="0.0055" iyz="0.0001" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="slider" type="prismatic">
    <parent link="forearm"/>
    <child link="slide_block"/>
    <origin xyz="0.0 0.0 0.25" rpy="-0.3 0.0 0.6"/>
    <axis xyz="0 1.02 1.36"/>
    <limit lower="-0.2" upper="0.3" effort="100" velocity="1"/>
  </joint>
  <link name="slide_block">
    <inertial>
      <origin xyz="0.02 0.02 0.0" rpy="0 0 0.8"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="tool_tip_joint" type="fixed">
    <parent link="slide_block"/>
    <child link="tool_tip"/>
    <origin xyz="0.0 0.0 0.08" rpy="0.5 0.5 0.5"/>
  </joint>
  <link name="tool_tip"/>

  <!-- Branch B: revolute - fixed (carrying mass) - revolute, and a second revolute off the first. -->
  <joint name="hip" type="revolute">
    <parent link="base_link"/>
    <child link="thigh"/>
    <origin xyz="-0.1 -0.08 -0.05" rpy="0 -0.6 0.2"/>
    <axis xyz="-1 0.2 0.1"/>
    <limit lower="-1.0" upper="1.0" effort="40" velocity="4"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="0.0 0.0 -0.12" rpy="0.2 0.3 -0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.015" ixy="0.001" ixz="0.0" iyy="0.014" iyz="-0.0006" izz="0.003"/>
    </inertial>
  </link>
  <joint name="thigh_sensor_mount" type="fixed">
    <parent link="thigh"/>
    <child link="thigh_sensor"/>
    <origin xyz="0.02 0.0 -0.25" rpy="-0.9 0.1 0.3"/>
  </joint>
  <link name="thigh_sensor">
    <inertial>
      <origin xyz="0.0 0.01 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="knee" type="revolute">
    <parent link="thigh_sensor"/>
    <child link="shank"/>
    <origin xyz="0.0 0.0 -0.05" rpy="0.1 0 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-2.5" upper="0.1" effort="40" velocity="4"/>
  </joint>
  <link name="shank">
    <inertial>
      <origin xyz="0.0 0.0 -0.1" rpy="0.6 -0.4 0.9"/>
      <mass value="0.6"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0.0001" iyy="0.0038" iyz="0.0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="hip_side" type="revolute">
    <parent link="thigh"/>
    <child link="side_flap"/>
    <origin xyz="0.05 0.03 -0.02" rpy="0 0 1.3"/>
    <axis xyz="0.4 0.4 -0.2"/>
    <limit lower="-0.5" upper="0.9" effort="10" velocity="2"/>
  </joint>
  <link name="side_flap">
    <inertial>
      <origin xyz="0.03 0.0 0.0" rpy="0 0.5 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
</robot>
