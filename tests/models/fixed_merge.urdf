<?xml version="1.0"?>
<!-- Fixed-joint merging with numbers small enough to check by hand (tests/dynamics/test_urdf_model.cpp):
     link P (2 kg, com (0.1, 0, 0), diag(0.01, 0.02, 0.03)) carries, through the fixed joint "mount"
     (0, 0, 0.5) rotated 90 degrees about z, link C (1 kg, com (0.2, 0, 0) in C, diag(0.004, 0.005,
     0.006)). After merging, the body of joint "hinge" is 3 kg with com (1/15, 1/15, 1/6). The joint
     "after" below C keeps moving and its placement includes the fixed joint's. -->
<robot name="fixed_merge">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="P"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="P">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="mount" type="fixed">
    <parent link="P"/>
    <child link="C"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="C">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="after" type="revolute">
    <parent link="C"/>
    <child link="D"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="D">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
