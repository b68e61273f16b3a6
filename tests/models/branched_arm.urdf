<?xml version="1.0"?>
<!-- A small project-owned robot for derivative and parsing tests, so that they mean something on
     a clone without ../shared/robots. It has every joint kind marmot supports: revolute,
     continuous, prismatic and fixed (merged), non-unit and oblique axes, joint and inertial origins
     with rpy, a moving joint after a fixed one, and a branch whose joint name sorts before its
     sibling's ("aux_yaw" < "elbow") although it comes later in the document. All inertias are
     physical (positive definite, triangle inequality). Used with and without floating_base. -->
<robot name="branched_arm">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>

  <joint name="shoulder_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <origin xyz="0.1 0.02 0.3" rpy="0.2 -0.3 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="50" velocity="3"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.05 0.01 0.15" rpy="0.1 0.2 -0.3"/>
      <mass value="2.0"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.025" iyz="0.0015" izz="0.012"/>
    </inertial>
  </link>

  <joint name="elbow" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0.05 0.3" rpy="-0.4 0.1 0.7"/>
    <axis xyz="1 1 0.5"/>
    <limit effort="30" velocity="4"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.12 -0.02 0.03" rpy="0.3 0 0.2"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.012" iyz="-0.0003" izz="0.011"/>
    </inertial>
  </link>

  <joint name="slider" type="prismatic">
    <parent link="forearm"/>
    <child link="carriage"/>
    <origin xyz="0.25 0 0.02" rpy="0 0.4 0"/>
    <axis xyz="0 2 1"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.01 0.02 -0.01" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0009"/>
    </inertial>
  </link>

  <joint name="tool_mount" type="fixed">
    <parent link="carriage"/>
    <child link="tool"/>
    <origin xyz="0.02 -0.03 0.1" rpy="0.3 0.2 0.1"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0.01 0.04" rpy="0.5 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0002"/>
    </inertial>
  </link>

  <joint name="wrist" type="revolute">
    <parent link="tool"/>
    <child link="finger"/>
    <origin xyz="0 0 0.08" rpy="0 0 -0.6"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.2" upper="1.4" effort="5" velocity="6"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.00005"/>
    </inertial>
  </link>

  <joint name="aux_yaw" type="revolute">
    <parent link="upper_arm"/>
    <child link="side_arm"/>
    <origin xyz="0.04 -0.06 0.2" rpy="0.8 0 -0.2"/>
    <axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="2"/>
  </joint>
  <link name="side_arm">
    <inertial>
      <origin xyz="0 0.1 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.003"/>
    </inertial>
  </link>
</robot>
