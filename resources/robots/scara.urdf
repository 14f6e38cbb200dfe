<?xml version="1.0"?>
<!--
The 4-DOF SCARA of the thesis (Table 3.2, section 3.3.5), written for ArmLab by scripts/make_robot_urdfs.py.
Kinematics: Table 3.2 (a1 = 1 m, d1 = 0.1 m, a2 = 1 m, alpha3 = pi with the stroke d3 in 0..15 m, d4 = 1 m); the
thesis gives no revolute limits, +/-pi here as in makeScara().
Inertial parameters: the thesis gives none; these are the uniform bodies of ArmLab's 'scara' model
(docs/serial_chains.md): link 1 a 10 kg solid bar 1 x 0.1 x 0.1 m, link 2 the same bar at 6 kg, link 3 massless (the
quill belongs to link 4), link 4 a 2 kg quill (solid cylinder r = 0.02 m, 1 m) plus a 1 kg tool (r = 0.05 m, 0.1 m):
3 kg about (0, 0, -0.3167) m in DH frame 4.
Friction: v = p = 1 per joint (Table 2.2's values; N s/m and N for d3). Gravity (not part of URDF): 9.8 m/s^2 along
-z in ArmLab's model, 9.81 when this file is imported with the default gravity.
Visual geometry: ours.
-->
<robot name="scara">
  <material name="base"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="joint"><color rgba="0.3 0.3 0.33 1"/></material>
  <material name="link"><color rgba="0.2 0.45 0.8 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0.0 0.0 -0.02" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.084" length="0.04"/></geometry><material name="base"/></visual>
    <visual><origin xyz="0.0 0.0 0.05" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry><material name="base"/></visual>
  </link>
  <link name="link1">
    <inertial><origin xyz="0.5 0.0 0.0" rpy="0 0 0"/><mass value="10.0"/><inertia ixx="0.016666666666667" ixy="0.0" ixz="0.0" iyy="0.841666666666667" iyz="0.0" izz="0.841666666666667"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.066" length="0.144"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.5 0.0 0.0" rpy="1.570796326794897 0.0 1.570796326794897"/><geometry><cylinder radius="0.06" length="1.0"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0.0" velocity="0.0"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.5 0.0 0.0" rpy="0 0 0"/><mass value="6.0"/><inertia ixx="0.01" ixy="0.0" ixz="0.0" iyy="0.505" iyz="0.0" izz="0.505"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.5 0.0 0.0" rpy="1.570796326794897 0.0 1.570796326794897"/><geometry><cylinder radius="0.05" length="1.0"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="1.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0.0" velocity="0.0"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><mass value="0.0"/><inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.06 0.06 0.06"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0 0.0 -0.5" rpy="3.141592653589793 0.0 0.0"/><geometry><cylinder radius="0.03" length="1.0"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint3" type="prismatic"><parent link="link2"/><child link="link3"/><origin xyz="1.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="15.0" effort="0.0" velocity="0.0"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0.0 0.0 -0.316666666666667" rpy="0 0 0"/><mass value="3.0"/><inertia ixx="0.369991666666667" ixy="0.0" ixz="0.0" iyy="0.369991666666667" iyz="0.0" izz="0.00165"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0275" length="0.06"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0.0 0.0 -1.0" rpy="3.141592653589793 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0.0" velocity="0.0"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <link name="tool">
  </link>
  <joint name="tool_fixed" type="fixed"><parent link="link4"/><child link="tool"/><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
