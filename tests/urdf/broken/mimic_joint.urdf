<!-- expect: joint 'finger2' mimics joint 'finger1': mimic joints are not supported -->
<robot name="gripper"><link name="base"/><link name="f1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link><link name="f2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="finger1" type="prismatic"><parent link="base"/><child link="f1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
<joint name="finger2" type="prismatic"><parent link="f1"/><child link="f2"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/><mimic joint="finger1"/></joint></robot>
