<?xml version="1.0"?>
<!-- A three-joint arm with primitive collision geometry, for the self-collision tests.
     At q = 0: a 0.4 x 0.4 x 0.2 base box centred on the origin (top at z = 0.1); a vertical
     column (cylinder r 0.05, z in [0.1, 0.8]) turning about z; a horizontal arm link2 (box
     0.4 x 0.06 x 0.06 on x in [0, 0.4] at z = 0.6) pitching about y at (0, 0, 0.6); link3 pitching
     about y at (0.4, 0, 0.6) with a sphere r 0.05 at 0.2 along x, and a tool fixed to it
     (sphere r 0.04 at 0.35 along x). Hand-computed distances are in the tests. -->
<robot name="collision_arm">
  <link name="base_link">
    <inertial><mass value="2.0"/><inertia ixx="0.02" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="base_box">
      <geometry><box size="0.4 0.4 0.2"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0 0 0.35"/><mass value="1.0"/><inertia ixx="0.04" iyy="0.04" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision>
      <origin xyz="0 0 0.35"/>
      <geometry><cylinder radius="0.05" length="0.7"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.2 0 0"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.007" izz="0.007" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision>
      <origin xyz="0.2 0 0"/>
      <geometry><box size="0.4 0.06 0.06"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.2" upper="3.2" effort="10" velocity="2"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.2 0 0"/><mass value="0.3"/><inertia ixx="0.001" iyy="0.004" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="ball">
      <origin xyz="0.2 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/><child link="tool"/>
    <origin xyz="0.35 0 0" rpy="0 0 0.3"/>
  </joint>
  <link name="tool">
    <inertial><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0.2 0.1 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
</robot>
