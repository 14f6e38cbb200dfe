<!-- expect: no revolute, continuous or prismatic joint between the root link 'base' and the tip link 'plate' -->
<robot name="statue"><link name="base"/><link name="plate"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="bolt" type="fixed"><parent link="base"/><child link="plate"/></joint></robot>
