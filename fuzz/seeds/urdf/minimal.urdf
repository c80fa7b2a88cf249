<?xml version="1.0"?>
<robot name="minimal">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="10"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><box size="0.2 0.3 0.4"/></geometry></visual></link>
  <joint name="arm" type="revolute"><parent link="base"/><child link="arm_link"/><origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="50" velocity="2"/></joint>
  <link name="arm_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><cylinder radius="0.03" length="0.3"/></geometry></visual></link>
  <joint name="r_sole_joint" type="fixed"><parent link="base"/><child link="r_sole"/><origin xyz="0 -0.1 -0.5" rpy="0 0 0"/></joint>
  <link name="r_sole"><collision><geometry><box size="0.2 0.1 0.001"/></geometry></collision></link>
  <joint name="l_sole_joint" type="fixed"><parent link="base"/><child link="l_sole"/><origin xyz="0 0.1 -0.5" rpy="0 0 0"/></joint>
  <link name="l_sole"><collision><geometry><box size="0.2 0.1 0.001"/></geometry></collision></link>
  <joint name="r_hand_contact_joint" type="fixed"><parent link="arm_link"/><child link="r_hand_contact"/><origin xyz="0 -0.1 0.3" rpy="0 0 0"/></joint>
  <link name="r_hand_contact"/>
  <joint name="l_hand_contact_joint" type="fixed"><parent link="arm_link"/><child link="l_hand_contact"/><origin xyz="0 0.1 0.3" rpy="0 0 0"/></joint>
  <link name="l_hand_contact"/>
  <joint name="r_wrist_ft_joint" type="fixed"><parent link="arm_link"/><child link="r_wrist_ft"/><origin xyz="0 -0.1 0.3" rpy="0 0 0"/></joint>
  <link name="r_wrist_ft"/>
  <joint name="l_wrist_ft_joint" type="fixed"><parent link="arm_link"/><child link="l_wrist_ft"/><origin xyz="0 0.1 0.3" rpy="0 0 0"/></joint>
  <link name="l_wrist_ft"/>
  <joint name="r_ankle_ft_joint" type="fixed"><parent link="base"/><child link="r_ankle_ft"/><origin xyz="0 -0.1 -0.5" rpy="0 0 0"/></joint>
  <link name="r_ankle_ft"/>
  <joint name="l_ankle_ft_joint" type="fixed"><parent link="base"/><child link="l_ankle_ft"/><origin xyz="0 0.1 -0.5" rpy="0 0 0"/></joint>
  <link name="l_ankle_ft"/>
</robot>
