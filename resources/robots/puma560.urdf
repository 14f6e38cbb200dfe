<?xml version="1.0"?>
<!--
PUMA 560, written for ArmLab by scripts/make_robot_urdfs.py.
Kinematics: the standard DH table of P. Corke's Robotics Toolbox (mdl_puma560), with its joint limits (degrees:
q1 +/-160, q2 -45..225, q3 -225..45, q4 -110..170, q5 +/-100, q6 +/-266).
Inertial parameters: P. Corke and B. Armstrong-Helouvry, "A search for consensus among model parameters reported
for the PUMA 560 robot", ICRA 1994, as in mdl_puma560 (masses 0, 17.4, 4.8, 0.82, 0.34, 0.09 kg; centres of mass and
principal inertias in the DH link frames). Link 1 has no mass and only I_yy = 0.35 kg m^2 (Armstrong's inertia about
the joint axis); link 3's principal moments violate the triangle inequality (0.066 + 0.0125 < 0.086): kept as
published, the importer lists it as a warning.
Friction (<dynamics>): joint-side values of the same source, viscous B G^2 and Coulomb |G| (|Tc+| + |Tc-|)/2 (the
toolbox's Coulomb friction is asymmetric; ArmLab's (thesis C2) is symmetric, so this is the mean).
Motors (<transmission>, Drake's URDF extension, read by ArmLab's importer): rotor inertia J_m = 200e-6 (joints 1-3)
and 33e-6 kg m^2 (4-6) with gear ratios G = -62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686, so each joint
sees J_m G^2 = 0.784, 2.325, 0.577, 0.191, 0.171, 0.194 kg m^2 more inertia, as the DH-coded robot 'puma560'.
Tools that ignore transmissions (KDL's parser, DART, MuJoCo) read the rigid links only: without the rotors the wrist
moves 4e-5 kg m^2 against a motor friction referred to the joint of 0.22 N m s, stiffer than RK4 at 1 ms.
Effort and velocity limits: not published there (0). Visual geometry: cylinders along the DH segments, sizes ours.
-->
<robot name="puma560" xmlns:drake="http://drake.mit.edu">
  <material name="base"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="joint"><color rgba="0.3 0.3 0.33 1"/></material>
  <material name="link"><color rgba="0.78 0.78 0.8 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0.0 0.0 -0.02" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.126" length="0.04"/></geometry><material name="base"/></visual>
  </link>
  <link name="link1">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><mass value="0.0"/><inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.35"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.099" length="0.216"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="0.0" velocity="0.0"/>
    <dynamics damping="5.8018217679508" friction="25.983606500000004"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/><mass value="17.4"/><inertia ixx="0.13" ixy="0.0" ixz="0.0" iyy="0.524" iyz="0.0" izz="0.539"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.077" length="0.168"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.2159 0.0 0.075025" rpy="1.236351445847012 0.0 1.570796326794897"/><geometry><cylinder radius="0.07" length="0.457128256072626"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.0 0.0 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398163397448" upper="3.926990816987241" effort="0.0" velocity="0.0"/>
    <dynamics damping="9.496868641825001" friction="10.6197775"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.0 0.07 0.0141" rpy="0 0 0"/><mass value="4.8"/><inertia ixx="0.066" ixy="0.0" ixz="0.0" iyy="0.0125" iyz="0.0" izz="0.086"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0605" length="0.132"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.01015 0.2159 0.0" rpy="1.570796326794897 0.0 3.09461473724171"/><geometry><cylinder radius="0.055" length="0.432276913563517"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0.4318 0.0 0.15005" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.926990816987241" upper="0.785398163397448" effort="0.0" velocity="0.0"/>
    <dynamics damping="3.9804259903722" friction="6.36419655"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0.0 0.0 0.019" rpy="0 0 0"/><mass value="0.82"/><inertia ixx="0.0018" ixy="0.0" ixz="0.0" iyy="0.0018" iyz="0.0" izz="0.0013"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.044" length="0.096"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0.0203 0.4318 0.0" rpy="-1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862177193763" upper="2.96705972839036" effort="0.0" velocity="0.0"/>
    <dynamics damping="0.411645229697152" friction="1.06831142"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><mass value="0.34"/><inertia ixx="0.0003" ixy="0.0" ixz="0.0" iyy="0.0003" iyz="0.0" izz="0.0004"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0385" length="0.084"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="0.0 0.0 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.74532925199433" upper="1.74532925199433" effort="0.0" velocity="0.0"/>
    <dynamics damping="0.4272830209354" friction="0.85444524"/>
  </joint>
  <link name="link6">
    <inertial><origin xyz="0.0 0.0 0.032" rpy="0 0 0"/><mass value="0.09"/><inertia ixx="0.00015" ixy="0.0" ixz="0.0" iyy="0.00015" iyz="0.0" izz="4e-05"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.033" length="0.072"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.0 0.0 0.0" rpy="-1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" effort="0.0" velocity="0.0"/>
    <dynamics damping="0.2158232532732" friction="0.55443978"/>
  </joint>
  <link name="tool">
  </link>
  <joint name="tool_fixed" type="fixed"><parent link="link6"/><child link="tool"/><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <transmission name="joint1_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="joint1"/>
    <actuator name="joint1_motor"><mechanicalReduction>-62.6111</mechanicalReduction><drake:rotor_inertia value="0.0002"/><drake:gear_ratio value="-62.6111"/></actuator></transmission>
  <transmission name="joint2_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="joint2"/>
    <actuator name="joint2_motor"><mechanicalReduction>107.815</mechanicalReduction><drake:rotor_inertia value="0.0002"/><drake:gear_ratio value="107.815"/></actuator></transmission>
  <transmission name="joint3_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="joint3"/>
    <actuator name="joint3_motor"><mechanicalReduction>-53.7063</mechanicalReduction><drake:rotor_inertia value="0.0002"/><drake:gear_ratio value="-53.7063"/></actuator></transmission>
  <transmission name="joint4_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="joint4"/>
    <actuator name="joint4_motor"><mechanicalReduction>76.0364</mechanicalReduction><drake:rotor_inertia value="3.3e-05"/><drake:gear_ratio value="76.0364"/></actuator></transmission>
  <transmission name="joint5_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="joint5"/>
    <actuator name="joint5_motor"><mechanicalReduction>71.923</mechanicalReduction><drake:rotor_inertia value="3.3e-05"/><drake:gear_ratio value="71.923"/></actuator></transmission>
  <transmission name="joint6_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="joint6"/>
    <actuator name="joint6_motor"><mechanicalReduction>76.686</mechanicalReduction><drake:rotor_inertia value="3.3e-05"/><drake:gear_ratio value="76.686"/></actuator></transmission>
</robot>
