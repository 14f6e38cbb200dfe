<?xml version="1.0"?>
<!--
A Franka-Panda-like 7-joint arm, written for ArmLab by scripts/make_robot_urdfs.py.
Kinematics and limits: Franka Emika's published modified (Craig) DH parameters (a = 0, 0, 0, 0.0825, -0.0825, 0,
0.088 m; d = 0.333, 0, 0.316, 0, 0.384, 0, 0 m; alpha = 0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2; flange 0.107 m along
z7), joint ranges (rad) -2.8973..2.8973, -1.7628..1.7628, -2.8973..2.8973, -3.0718..-0.0698, -2.8973..2.8973,
-0.0175..3.7525, -2.8973..2.8973, torques 87 (joints 1-4) and 12 N m, speeds 2.175 and 2.61 rad/s.
Masses and centres of mass (link frames): C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic
identification of the Franka Emika Panda robot with retrieval of feasible parameters using penalty-based
optimization", IEEE RA-L 4(4):4147-4154, 2019: 4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555,
0.735522 kg.
Inertia tensors: ours, uniform solid cylinders about each centre of mass with their axis along the link frame's z
(radius, length in m: 0.06 0.28, 0.06 0.12, 0.055 0.2, 0.055 0.12, 0.05 0.25, 0.045 0.1, 0.04 0.08). The tensors that
circulate with these masses in URDF descriptions are not positive semi-definite about the centre of mass for links
3, 4 and 6 (ArmLab's importer rejects such a file), so they are not used. No friction (the paper's friction model is
a sigmoid, not ArmLab's (C2)). Visual geometry: ours. Not a Franka product file.
-->
<robot name="panda_like">
  <material name="base"><color rgba="0.9 0.9 0.92 1"/></material>
  <material name="joint"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="link"><color rgba="0.93 0.93 0.95 1"/></material>
  <link name="link0">
    <visual><origin xyz="0.0 0.0 0.07" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.08" length="0.14"/></geometry><material name="base"/></visual>
    <visual><origin xyz="0.0 0.0 0.1665" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.06" length="0.333"/></geometry><material name="base"/></visual>
  </link>
  <link name="link1">
    <inertial><origin xyz="0.003875 0.002081 -0.175" rpy="0 0 0"/><mass value="4.970684"/><inertia ixx="0.036948751066667" ixy="0.0" ixz="0.0" iyy="0.036948751066667" iyz="0.0" izz="0.0089472312"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.066" length="0.144"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint1" type="revolute"><parent link="link0"/><child link="link1"/><origin xyz="0.0 0.0 0.333" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/><mass value="0.646926"/><inertia ixx="0.0013585446" ixy="0.0" ixz="0.0" iyy="0.0013585446" iyz="0.0" izz="0.0011644668"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.066" length="0.144"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0 -0.158 0.0" rpy="1.570796326794897 0.0 0.0"/><geometry><cylinder radius="0.06" length="0.316"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.0 0.0 0.0" rpy="-1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/><mass value="3.228604"/><inertia ixx="0.013203645108333" ixy="0.0" ixz="0.0" iyy="0.013203645108333" iyz="0.0" izz="0.00488326355"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0605" length="0.132"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.04125 0.0 0.0" rpy="1.570796326794897 0.0 1.570796326794897"/><geometry><cylinder radius="0.055" length="0.0825"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0.0 -0.316 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/><mass value="3.587895"/><inertia ixx="0.00701881959375" ixy="0.0" ixz="0.0" iyy="0.00701881959375" iyz="0.0" izz="0.0054266911875"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0605" length="0.132"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.04125 0.192 0.0" rpy="1.570796326794897 0.0 -2.929965844824163"/><geometry><cylinder radius="0.055" length="0.392762332715346"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0.0825 0.0 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/><mass value="1.225946"/><inertia ixx="0.007151351666667" ixy="0.0" ixz="0.0" iyy="0.007151351666667" iyz="0.0" izz="0.0015324325"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="-0.0825 0.384 0.0" rpy="-1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12.0" velocity="2.61"/>
  </joint>
  <link name="link6">
    <inertial><origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/><mass value="1.666555"/><inertia ixx="0.002232489302083" ixy="0.0" ixz="0.0" iyy="0.002232489302083" iyz="0.0" izz="0.0016873869375"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0495" length="0.108"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.044 0.0 0.0" rpy="1.570796326794897 0.0 1.570796326794897"/><geometry><cylinder radius="0.045" length="0.088"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.0 0.0 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12.0" velocity="2.61"/>
  </joint>
  <link name="link7">
    <inertial><origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/><mass value="0.735522"/><inertia ixx="0.0006864872" ixy="0.0" ixz="0.0" iyy="0.0006864872" iyz="0.0" izz="0.0005884176"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.044" length="0.096"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0 0.0 0.0535" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.04" length="0.107"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint7" type="revolute"><parent link="link6"/><child link="link7"/><origin xyz="0.088 0.0 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12.0" velocity="2.61"/>
  </joint>
  <link name="flange">
  </link>
  <joint name="flange_fixed" type="fixed"><parent link="link7"/><child link="flange"/><origin xyz="0.0 0.0 0.107" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
