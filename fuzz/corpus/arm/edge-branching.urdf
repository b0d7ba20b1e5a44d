<robot name="tree"><link name="base"/><link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="b"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="c"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="ja" type="revolute"><parent link="base"/><child link="a"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
<joint name="jb" type="prismatic"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
<joint name="jc" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 0"/></joint></robot>
