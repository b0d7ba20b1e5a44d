<robot name="chain"><link name="base"/><link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="b"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="t"/>
<joint name="ja" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1" rpy="0 1.57 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
<joint name="jb" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/><dynamics damping="0.1" friction="0.2"/><limit lower="-1" upper="1" effort="5" velocity="2"/><mimic joint="ja"/></joint>
<joint name="jt" type="fixed"><parent link="b"/><child link="t"/></joint></robot>
