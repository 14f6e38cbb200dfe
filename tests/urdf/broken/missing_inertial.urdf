<!-- expect: link 'l2', 'l2_flange' (moved by joint 'j2') has no <inertial> -->
<robot name="missing"><link name="base"/><link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link><link name="l2"/><link name="l2_flange"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
<joint name="flange" type="fixed"><parent link="l2"/><child link="l2_flange"/><origin xyz="0.3 0 0"/></joint></robot>
