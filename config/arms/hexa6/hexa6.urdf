<?xml version="1.0"?>
<!-- hexa6: an original six-joint arm model written for purkinje, not a vendor's robot. Its
     proportions are those of a light collaborative arm (0.35 m upper arm, 0.30 m forearm, a
     three-joint wrist); every number is our own. Links are solid cylinders: the inertia about a
     link's own axis is m r^2 / 2, about its centre across it m (3 r^2 + L^2) / 12, so each tensor
     is positive definite and meets the triangle inequality.
     Copyright the purkinje authors. Licensed under the Apache License, Version 2.0 (LICENSE). -->
<robot name="hexa6">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0111" ixy="0" ixz="0" iyy="0.0111" iyz="0" izz="0.0144"/>
    </inertial>
  </link>

  <!-- Shoulder pan: about the base's vertical axis, 0.15 m above the mounting plate. -->
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2.0"/>
  </joint>
  <!-- r 0.06 m, L 0.10 m, 2.0 kg. -->
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.00347" ixy="0" ixz="0" iyy="0.00347" iyz="0" izz="0.0036"/>
    </inertial>
  </link>

  <!-- Shoulder lift: about y, the upper arm upright at 0 and leaning forward (+x) for q > 0. -->
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="2.0"/>
  </joint>
  <!-- r 0.045 m, L 0.35 m, 2.2 kg. -->
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.02357" ixy="0" ixz="0" iyy="0.02357" iyz="0" izz="0.00223"/>
    </inertial>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="20" velocity="2.5"/>
  </joint>
  <!-- r 0.035 m, L 0.30 m, 1.3 kg. -->
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.01015" ixy="0" ixz="0" iyy="0.01015" iyz="0" izz="0.000796"/>
    </inertial>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 0.30" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="8" velocity="3.0"/>
  </joint>
  <!-- r 0.04 m, L 0.08 m, 0.6 kg. -->
  <link name="wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00056" ixy="0" ixz="0" iyy="0.00056" iyz="0" izz="0.00048"/>
    </inertial>
  </link>

  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="8" velocity="3.0"/>
  </joint>
  <!-- r 0.035 m, L 0.08 m, 0.5 kg. -->
  <link name="wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00042" ixy="0" ixz="0" iyy="0.00042" iyz="0" izz="0.000306"/>
    </inertial>
  </link>

  <joint name="wrist_flex" type="revolute">
    <parent link="wrist_roll_link"/>
    <child link="flange_link"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="8" velocity="3.0"/>
  </joint>
  <!-- r 0.035 m, L 0.04 m, 0.25 kg. -->
  <link name="flange_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00011" ixy="0" ixz="0" iyy="0.00011" iyz="0" izz="0.000153"/>
    </inertial>
  </link>

  <!-- The hand point: 0.06 m past the flange. -->
  <joint name="tool_joint" type="fixed">
    <parent link="flange_link"/>
    <child link="tool"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
