<?xml version="1.0"?>
<!-- Written for the ikopt fuzz corpus: a branching tree (a torso on a waist joint, two arms of
     four joints, a head on two joints), joints declared before their links and out of tree
     order, axes that are not unit length, and a link with a zero mass. -->
<robot name="two_arm_torso_tree">
  <joint name="waist" type="revolute"><parent link="pelvis"/><child link="torso"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 3"/><limit lower="-1" upper="1" effort="100" velocity="1"/></joint>
  <joint name="l_shoulder_pitch" type="revolute"><parent link="torso"/><child link="l_upper"/>
    <origin xyz="0 0.2 0.4" rpy="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="1" effort="50" velocity="2"/></joint>
  <joint name="r_shoulder_pitch" type="revolute"><parent link="torso"/><child link="r_upper"/>
    <origin xyz="0 -0.2 0.4" rpy="-0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="1" effort="50" velocity="2"/></joint>
  <joint name="l_shoulder_roll" type="revolute"><parent link="l_upper"/><child link="l_upper2"/>
    <axis xyz="1 0 0"/><limit lower="-0.5" upper="2.5" effort="50" velocity="2"/></joint>
  <joint name="r_shoulder_roll" type="revolute"><parent link="r_upper"/><child link="r_upper2"/>
    <axis xyz="-1 0 0"/><limit lower="-0.5" upper="2.5" effort="50" velocity="2"/></joint>
  <joint name="l_elbow" type="revolute"><parent link="l_upper2"/><child link="l_fore"/>
    <origin xyz="0 0 -0.3"/><axis xyz="0 0.5 0.5"/><limit lower="-2.5" upper="0" effort="30" velocity="2"/></joint>
  <joint name="r_elbow" type="revolute"><parent link="r_upper2"/><child link="r_fore"/>
    <origin xyz="0 0 -0.3"/><axis xyz="0 0.5 -0.5"/><limit lower="-2.5" upper="0" effort="30" velocity="2"/></joint>
  <joint name="l_wrist" type="continuous"><parent link="l_fore"/><child link="l_hand"/>
    <origin xyz="0 0 -0.25"/><axis xyz="0 0 1"/></joint>
  <joint name="r_wrist" type="continuous"><parent link="r_fore"/><child link="r_hand"/>
    <origin xyz="0 0 -0.25"/><axis xyz="0 0 1"/></joint>
  <joint name="neck_yaw" type="revolute"><parent link="torso"/><child link="neck"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-1.2" upper="1.2" effort="10" velocity="3"/></joint>
  <joint name="neck_pitch" type="revolute"><parent link="neck"/><child link="head"/>
    <origin xyz="0 0 0.05" rpy="0 0.1 0"/><axis xyz="0 1 0"/><limit lower="-0.6" upper="0.9" effort="10" velocity="3"/></joint>
  <joint name="l_palm" type="fixed"><parent link="l_hand"/><child link="l_palm_frame"/>
    <origin xyz="0 0.02 -0.08" rpy="0 1.5707963267948966 0"/></joint>
  <link name="pelvis"><inertial><mass value="9"/><origin xyz="0 0 0.05"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="torso"><inertial><mass value="20"/><origin xyz="0 0 0.25"/>
    <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.3"/></inertial></link>
  <link name="l_upper"/><link name="r_upper"/>
  <link name="l_upper2"><inertial><mass value="2"/><origin xyz="0 0 -0.15"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.002"/></inertial></link>
  <link name="r_upper2"><inertial><mass value="2"/><origin xyz="0 0 -0.15"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.002"/></inertial></link>
  <link name="l_fore"><inertial><mass value="1.2"/><origin xyz="0 0 -0.12"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial></link>
  <link name="r_fore"><inertial><mass value="1.2"/><origin xyz="0 0 -0.12"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial></link>
  <link name="l_hand"><inertial><mass value="0.4"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="r_hand"><inertial><mass value="0"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="l_palm_frame"/>
  <link name="neck"/>
  <link name="head"><inertial><mass value="4.5"/><origin xyz="0.02 0 0.1"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
</robot>
