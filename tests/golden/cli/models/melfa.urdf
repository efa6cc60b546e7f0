<?xml version="1.0"?>
<!-- Simplified Mitsubishi MELFA RV-3SB with a PG-70-like parallel gripper (Weiss WRT-102) and
     tactile jaw pads. Kinematics: standard DH from ARTE robots/MITSUBISHI/rv-3sb/parameters.m
     (see /work/shared/hardware.md); each joint origin below is Rz(theta_offset) Tz(d) Tx(a) Rx(alpha)
     of the previous DH row. Geometry (boxes, cylinders), masses and inertias are assumptions.
     Gripper: palm 0.08 x 0.10 x 0.093 m, fingers 0.03 x 0.01 x 0.06 m, stroke 0 .. 0.034 m per jaw
     (PG-70). Finger joint q is the distance of each pad face from the grasp centre. -->
<robot name="melfa_rv3sb">
  <material name="melfa_white"><color rgba="0.92 0.92 0.9 1"/></material>
  <material name="melfa_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="pad_black"><color rgba="0.1 0.1 0.1 1"/></material>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.075"/><mass value="10"/>
      <inertia ixx="0.046" ixy="0" ixz="0" iyy="0.046" iyz="0" izz="0.054"/></inertial>
    <visual><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.09" length="0.15"/></geometry>
      <material name="melfa_grey"/></visual>
    <collision><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.09" length="0.15"/></geometry></collision>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="200" velocity="4.3633"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.02 0 0.26"/><mass value="3"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.0098"/></inertial>
    <visual><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.07" length="0.2"/></geometry>
      <material name="melfa_white"/></visual>
    <visual><origin xyz="0.05 0 0.35" rpy="1.5708 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.095 0 0.35" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="2.3562" effort="200" velocity="3.2638"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0 -0.1225 0"/><mass value="3"/>
      <inertia ixx="0.0237" ixy="0" ixz="0" iyy="0.00245" iyz="0" izz="0.0237"/></inertial>
    <visual><origin xyz="0 -0.1225 0.03"/><geometry><box size="0.07 0.30 0.07"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0 -0.1225 0.03"/><geometry><box size="0.07 0.30 0.07"/></geometry></collision>
  </link>

  <!-- theta offset of J2 (-90 deg) is the Rz(-pi/2) of this origin -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 -0.245 0" rpy="0 0 -1.5707963"/><axis xyz="0 0 1"/>
    <limit lower="-0.3491" upper="2.9845" effort="120" velocity="4.3633"/>
    <dynamics damping="0.3" friction="0.0"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.0675 0 0"/><mass value="1.5"/>
      <inertia ixx="0.00123" ixy="0" ixz="0" iyy="0.00513" iyz="0" izz="0.00513"/></inertial>
    <visual><origin xyz="0.0675 0 -0.045"/><geometry><box size="0.19 0.07 0.07"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0.0675 0 -0.045"/><geometry><box size="0.19 0.07 0.07"/></geometry></collision>
  </link>

  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.135 0 0" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.7925" upper="2.7925" effort="40" velocity="7.1908"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0 0 0.12"/><mass value="1.5"/>
      <inertia ixx="0.00765" ixy="0" ixz="0" iyy="0.00765" iyz="0" izz="0.0009"/></inertial>
    <visual><origin xyz="0 0 0.13"/><geometry><box size="0.06 0.06 0.22"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0 0 0.13"/><geometry><box size="0.06 0.06 0.22"/></geometry></collision>
  </link>

  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.27" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" effort="40" velocity="7.1908"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
    <visual><geometry><cylinder radius="0.035" length="0.07"/></geometry>
      <material name="melfa_grey"/></visual>
    <collision><geometry><cylinder radius="0.035" length="0.07"/></geometry></collision>
  </link>

  <joint name="joint6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="20" velocity="11.5192"/>
    <dynamics damping="0.05" friction="0.0"/>
  </joint>
  <link name="link6">
    <inertial><origin xyz="0 0 0.06"/><mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00012"/></inertial>
    <visual><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.03" length="0.05"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.03" length="0.05"/></geometry></collision>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="link6"/><child link="flange"/><origin xyz="0 0 0.085" rpy="0 0 0"/>
  </joint>
  <link name="flange">
    <inertial><mass value="0.01"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>

  <!-- WRT-102 / PG-70 palm; the Melfa has no wrist force-torque sensor -->
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="flange"/><child link="gripper_palm"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_palm">
    <inertial><origin xyz="0 0 0.0465"/><mass value="0.8"/>
      <inertia ixx="0.00124" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.00109"/></inertial>
    <visual><origin xyz="0 0 0.0465"/><geometry><box size="0.08 0.10 0.093"/></geometry>
      <material name="melfa_grey"/></visual>
    <collision><origin xyz="0 0 0.0465"/><geometry><box size="0.08 0.10 0.093"/></geometry></collision>
  </link>

  <joint name="finger_left_joint" type="prismatic">
    <parent link="gripper_palm"/><child link="finger_left"/>
    <origin xyz="0 0 0.093" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.034" effort="150" velocity="0.083"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="finger_left">
    <inertial><origin xyz="0 0.009 0.03"/><mass value="0.05"/>
      <inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial>
    <visual><origin xyz="0 0.009 0.03"/><geometry><box size="0.03 0.01 0.06"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0 0.009 0.03"/><geometry><box size="0.03 0.01 0.06"/></geometry></collision>
  </link>
  <joint name="pad_left_joint" type="fixed">
    <parent link="finger_left"/><child link="pad_left"/><origin xyz="0 0.002 0.035" rpy="0 0 0"/>
  </joint>
  <link name="pad_left">
    <contact><lateral_friction value="1.0"/><spinning_friction value="0.1"/>
      <stiffness value="30000.0"/><damping value="1000.0"/></contact>
    <inertial><mass value="0.005"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <visual><geometry><box size="0.024 0.004 0.04"/></geometry><material name="pad_black"/></visual>
    <collision><geometry><box size="0.024 0.004 0.04"/></geometry></collision>
  </link>

  <joint name="finger_right_joint" type="prismatic">
    <parent link="gripper_palm"/><child link="finger_right"/>
    <origin xyz="0 0 0.093" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.034" effort="150" velocity="0.083"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="finger_right">
    <inertial><origin xyz="0 -0.009 0.03"/><mass value="0.05"/>
      <inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial>
    <visual><origin xyz="0 -0.009 0.03"/><geometry><box size="0.03 0.01 0.06"/></geometry>
      <material name="melfa_white"/></visual>
    <collision><origin xyz="0 -0.009 0.03"/><geometry><box size="0.03 0.01 0.06"/></geometry></collision>
  </link>
  <joint name="pad_right_joint" type="fixed">
    <parent link="finger_right"/><child link="pad_right"/><origin xyz="0 -0.002 0.035" rpy="0 0 0"/>
  </joint>
  <link name="pad_right">
    <contact><lateral_friction value="1.0"/><spinning_friction value="0.1"/>
      <stiffness value="30000.0"/><damping value="1000.0"/></contact>
    <inertial><mass value="0.005"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <visual><geometry><box size="0.024 0.004 0.04"/></geometry><material name="pad_black"/></visual>
    <collision><geometry><box size="0.024 0.004 0.04"/></geometry></collision>
  </link>

  <!-- grasp centre between the pad centres; tool z points out of the palm -->
  <joint name="tool_joint" type="fixed">
    <parent link="gripper_palm"/><child link="tool"/><origin xyz="0 0 0.128" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial><mass value="0.001"/><inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/></inertial>
  </link>
</robot>
