<?xml version="1.0" encoding="utf-8"?>
<!-- Written for the ikopt fuzz corpus: a 7-joint arm with a fixed flange, a tool frame and a
     two-finger gripper whose second finger mimics the first; masses on most links, numbers in
     plain and scientific notation, and tags ikopt ignores (dynamics, safety_controller). -->
<robot name="arm_with_mimic_gripper">
  <link name="base">
    <inertial><origin xyz="-2.5e-2 0 4e-2" rpy="0 0 0"/><mass value="2.0"/>
      <inertia ixx="3e-3" ixy="0" ixz="0" iyy="4e-3" iyz="0" izz="4e-3"/></inertial>
  </link>
  <link name="l1"><inertial><origin xyz="0 0.01 -0.06"/><mass value="3.0"/>
    <inertia ixx="0.7" ixy="0" ixz="0" iyy="0.7" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 -0.05 0.01"/><mass value="1.5"/>
    <inertia ixx="0.008" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.02 0.02 -0.1"/><mass value="2.5"/>
    <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.01"/></inertial></link>
  <link name="l4"><inertial><origin xyz="-0.04 0.12 0.0"/><mass value="2.0"/>
    <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0 0.05 -0.1"/><mass value="1.0"/>
    <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0.04 0 -0.02"/><mass value="0.8"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial></link>
  <link name="l7"/>
  <link name="flange"/>
  <link name="hand"><inertial><origin xyz="0 0 0.04"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/></inertial></link>
  <link name="tool"/>
  <link name="finger_a"><inertial><mass value="0.02"/>
    <inertia ixx="3e-6" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="1e-6"/></inertial></link>
  <link name="finger_b"><inertial><mass value="0.02"/>
    <inertia ixx="3e-6" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="1e-6"/></inertial></link>

  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2"/>
    <dynamics damping="0.01" friction="0"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.8" upper="1.8" effort="80" velocity="2"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-1.8" soft_upper_limit="1.8"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 -0.3 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="8e-2 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="-0.1" effort="80" velocity="2"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="-8e-2 0.4 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="2.5"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="3.7" effort="12" velocity="2.5"/></joint>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/>
    <origin xyz="0.09 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="2.5"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="l7"/><child link="flange"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="hand_joint" type="fixed"><parent link="flange"/><child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="hand"/><child link="tool"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="finger_a_joint" type="prismatic"><parent link="hand"/><child link="finger_a"/>
    <origin xyz="0 0 0.06"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" effort="20" velocity="0.1"/></joint>
  <joint name="finger_b_joint" type="prismatic"><parent link="hand"/><child link="finger_b"/>
    <origin xyz="0 0 0.06"/><axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" effort="20" velocity="0.1"/>
    <mimic joint="finger_a_joint"/></joint>
</robot>
