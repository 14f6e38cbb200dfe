<?xml version="1.0"?>
<!--
A UR5e-like 6-joint arm, written for ArmLab by scripts/make_robot_urdfs.py from Universal Robots' published numbers.
Kinematics, masses and centres of mass: Universal Robots, "DH parameters for calculations of kinematics and dynamics"
(UR5e): d = 0.1625, 0, 0, 0.1333, 0.0997, 0.0996 m; a = 0, -0.425, -0.3922, 0, 0, 0 m; alpha = pi/2, 0, 0, pi/2,
-pi/2, 0; masses 3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg; centres of mass in the DH link frames (0, -0.02561,
0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265), (0, -0.0018, 0.01634), (0, 0.0018, 0.01634), (0, 0, -0.001159) m.
Limits: UR5e data sheet (joint ranges +/-360 deg, 180 deg/s, rated torques 150, 150, 150, 28, 28, 28 N m).
Inertia tensors: not in UR's table; ours: uniform solid cylinders about each centre of mass (radius, length in m:
shoulder 0.06, 0.15 along z; upper arm 0.054, 0.425 and forearm 0.045, 0.392 along x; wrists 0.045, 0.12 and
0.038, 0.04 along z). No friction (UR publishes none). Visual geometry: ours. Not a UR product file.
-->
<robot name="ur5e">
  <material name="base"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="joint"><color rgba="0.2 0.5 0.75 1"/></material>
  <material name="link"><color rgba="0.82 0.83 0.85 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0.0 0.0 -0.02" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.084" length="0.04"/></geometry><material name="base"/></visual>
    <visual><origin xyz="0.0 0.0 0.08125" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.06" length="0.1625"/></geometry><material name="base"/></visual>
  </link>
  <link name="link1">
    <inertial><origin xyz="0.0 -0.00193 -0.02561" rpy="0 0 0"/><mass value="3.761"/><inertia ixx="0.010436775" ixy="0.0" ixz="0.0" iyy="0.0067698" iyz="0.0" izz="0.010436775"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.066" length="0.144"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0.0 0.0 0.1625" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="-0.2125 0.0 0.11336" rpy="0 0 0"/><mass value="8.058"/><inertia ixx="0.011748564" ixy="0.0" ixz="0.0" iyy="0.1271639695" iyz="0.0" izz="0.1271639695"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0594" length="0.1296"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.2125 0.0 0.0" rpy="1.570796326794897 0.0 -1.570796326794897"/><geometry><cylinder radius="0.054" length="0.425"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.0 0.0 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="-0.2422 0.0 0.0265" rpy="0 0 0"/><mass value="2.846"/><inertia ixx="0.002881575" ixy="0.0" ixz="0.0" iyy="0.037884766166667" iyz="0.0" izz="0.037884766166667"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0495" length="0.108"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.1961 0.0 0.06665" rpy="1.243167528782831 0.0 -1.570796326794897"/><geometry><cylinder radius="0.045" length="0.414233907351873"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="-0.425 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0.0 -0.01634 -0.0018" rpy="0 0 0"/><mass value="1.37"/><inertia ixx="0.0023375625" ixy="0.0" ixz="0.0" iyy="0.001387125" iyz="0.0" izz="0.0023375625"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0495" length="0.108"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0 -0.04985 0.0" rpy="1.570796326794897 0.0 0.0"/><geometry><cylinder radius="0.045" length="0.0997"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="-0.3922 0.0 0.1333" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="0.0 0.01634 -0.0018" rpy="0 0 0"/><mass value="1.3"/><inertia ixx="0.002218125" ixy="0.0" ixz="0.0" iyy="0.00131625" iyz="0.0" izz="0.002218125"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0495" length="0.108"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0 0.0498 0.0" rpy="1.570796326794897 0.0 3.141592653589793"/><geometry><cylinder radius="0.045" length="0.0996"/></geometry><material name="link"/></visual>
  </link>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="0.0 -0.0997 0.0" rpy="1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="link6">
    <inertial><origin xyz="0.0 0.0 -0.001159" rpy="0 0 0"/><mass value="0.365"/><inertia ixx="0.000180431666667" ixy="0.0" ixz="0.0" iyy="0.000180431666667" iyz="0.0" izz="0.00026353"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0418" length="0.0912"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.0 0.0996 0.0" rpy="-1.570796326794897 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="flange">
  </link>
  <joint name="flange_fixed" type="fixed"><parent link="link6"/><child link="flange"/><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
