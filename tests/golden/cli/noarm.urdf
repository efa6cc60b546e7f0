<robot name="noarm">
  <link name="base"><inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial><collision><geometry><box size="0.04 0.04 0.1"/></geometry></collision></link>
  <link name="hand"><inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial><collision><geometry><box size="0.04 0.04 0.1"/></geometry></collision></link>
  <joint name="hand_fix" type="fixed"><parent link="base"/><child link="hand"/><origin xyz="0 0 0.05"/><axis xyz="0 0 1"/></joint>
  <link name="left"><inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial><collision><geometry><box size="0.01 0.02 0.05"/></geometry></collision></link>
  <joint name="left_j" type="prismatic"><parent link="hand"/><child link="left"/><origin xyz="0 0 0.05"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="50" velocity="2"/></joint>
  <link name="right"><inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial><collision><geometry><box size="0.01 0.02 0.05"/></geometry></collision></link>
  <joint name="right_j" type="prismatic"><parent link="hand"/><child link="right"/><origin xyz="0 0 0.05"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="50" velocity="2"/></joint>
</robot>
