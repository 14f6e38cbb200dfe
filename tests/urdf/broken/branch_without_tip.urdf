<!-- expect: link 'torso' branches into 'left1', 'right1': choose a tip link -->
<robot name="two_arms"><link name="torso"/><link name="left1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link><link name="right1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<link name="camera"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="camera_mount" type="fixed"><parent link="torso"/><child link="camera"/></joint>
<joint name="left_shoulder" type="revolute"><parent link="torso"/><child link="left1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
<joint name="right_shoulder" type="revolute"><parent link="torso"/><child link="right1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint></robot>
