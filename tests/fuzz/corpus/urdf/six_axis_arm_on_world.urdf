<?xml version="1.0"?>
<!-- Written for the ikopt fuzz corpus: a six-axis arm under a "world" link, its base turned by
     pi about z, shoulder and elbow offsets along y, a wrist of three crossing axes, a tool
     flange, primitive visual and collision geometry and an unresolvable mesh reference. -->
<robot name="six_axis_arm_on_world">
  <link name="world"/>
  <link name="base_link">
    <visual><geometry><cylinder radius="0.08" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.08" length="0.1"/></geometry></collision>
    <inertial><mass value="5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="shoulder"><inertial><mass value="3.0"/><origin xyz="0 0.01 0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.007"/></inertial></link>
  <link name="upper_arm"><inertial><mass value="6.0"/><origin xyz="-0.22 0 0.12"/>
    <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.13" iyz="0" izz="0.015"/></inertial>
    <visual><geometry><mesh filename="package://nowhere/upper_arm.stl" scale="0.001 0.001 0.001"/></geometry></visual></link>
  <link name="forearm"><inertial><mass value="2.0"/><origin xyz="-0.18 0 0.03"/>
    <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.004"/></inertial>
    <collision><geometry><box size="0.4 0.07 0.07"/></geometry></collision></link>
  <link name="wrist_1"><inertial><mass value="1.0"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <link name="wrist_2"><inertial><mass value="0.9"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="wrist_3"><inertial><mass value="0.3"/>
    <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <link name="flange"/>
  <link name="tool0"/>

  <joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <joint name="shoulder_pan" type="revolute"><parent link="base_link"/><child link="shoulder"/>
    <origin xyz="0 0 0.15" rpy="0 0 3.141592653589793"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14"/></joint>
  <joint name="shoulder_lift" type="revolute"><parent link="shoulder"/><child link="upper_arm"/>
    <origin xyz="0 0 0" rpy="1.570796327 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="-0.45 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.14"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm"/><child link="wrist_1"/>
    <origin xyz="-0.35 0 0.12" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="6.28"/></joint>
  <joint name="wrist_2_joint" type="continuous"><parent link="wrist_1"/><child link="wrist_2"/>
    <origin xyz="0 -0.09 0" rpy="1.570796327 0 0"/><axis xyz="0 0 2"/></joint>
  <joint name="wrist_3_joint" type="continuous"><parent link="wrist_2"/><child link="wrist_3"/>
    <origin xyz="0 0.08 0" rpy="1.570796327 3.141592653589793 3.141592653589793"/><axis xyz="0 0 1"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="wrist_3"/><child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/></joint>
  <joint name="tool0_joint" type="fixed"><parent link="flange"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/></joint>
</robot>
