<?xml version="1.0"?>
<robot name="every_joint_type">
  <link name="base"><inertial><mass value="1"/><origin xyz="0 0 0.1"/></inertial></link>
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>
  <joint name="rev" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3" rpy="0.1 -0.2 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="cont" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="pris" type="prismatic"><parent link="b"/><child link="c"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="mim" type="prismatic"><parent link="b"/><child link="d"/>
    <axis xyz="-1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/>
    <mimic joint="pris" multiplier="2" offset="0.01"/></joint>
  <joint name="fix" type="fixed"><parent link="c"/><child link="e"/><origin xyz="0 0 0.05"/></joint>
</robot>
