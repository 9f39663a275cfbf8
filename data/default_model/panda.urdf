<?xml version="1.0"?>
<!--
  ikopt's embedded default model: the Franka Emika Panda arm with the Franka Hand.

  Written by hand for ikopt (Copyright ikopt authors, SPDX-License-Identifier: Apache-2.0) from
  the kinematic parameters Franka publishes; no URDF, xacro or mesh file was copied. Numbers are
  facts, each marked with where it comes from:

  [DH]   Franka Control Interface documentation, page "Robot and interface specifications",
         section "Denavit-Hartenberg parameters": the modified (Craig) DH table

             frame     a (m)     d (m)    alpha (rad)   theta (rad)
             joint 1   0         0.333    0             q1
             joint 2   0         0        -pi/2         q2
             joint 3   0         0.316    pi/2          q3
             joint 4   0.0825    0        pi/2          q4
             joint 5   -0.0825   0.384    -pi/2         q5
             joint 6   0         0        pi/2          q6
             joint 7   0.088     0        pi/2          q7
             flange    0         0.107    0             0

  [LIM]  the same page, section "Limits for Panda": joint position limits q_min, q_max (rad),
         velocity limits dq_max (rad/s) and torque limits tau_j_max (N m) of joints 1-7.
  [EE]   the same page and libfranka's robot state (F_T_EE, the end-effector frame of the
         Franka Hand): the hand is mounted on the flange rotated by -pi/4 about the flange's z
         axis, and its TCP lies 0.1034 m along that axis.
  [HAND] Franka Hand technical data: stroke 80 mm, i.e. each finger slides 0 .. 0.04 m, the two
         symmetrically (the second finger mimics the first). The fingers' effort (70 N) and
         velocity (0.05 m/s) are the data sheet's gripping force and speed as we recall them,
         not re-checked: urdfdom requires the attributes, ikopt reads neither.
  [REF]  one number is not in Franka's pages: the finger joints sit 0.0584 m along the hand's z
         axis. It is the finger frames' offset of the shared reference model
         (../shared/models/panda/panda.urdf), kept so that the finger frames agree with it.

  How the DH rows become URDF joints: the row of joint i maps frame i-1 to frame i by
  RotX(alpha) TransX(a) RotZ(theta) TransZ(d). A revolute URDF joint applies its origin, then
  the rotation about its axis z, so the origin is RotX(alpha) TransX(a) TransZ(d):
  xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0), axis (0 0 1). With alpha = +-pi/2
  the offset d lies exactly on -+y (cos(pi/2) = 0 is written as 0, not as the rounding residue of
  the double nearest pi/2). Angles are written to full double precision: pi/2 =
  1.5707963267948966, pi/4 = 0.7853981633974483.

  Names: links panda_link0 .. panda_link8, panda_hand, panda_hand_tcp, panda_leftfinger,
  panda_rightfinger; joints panda_joint1 .. panda_joint7 (revolute), panda_joint8 (the fixed
  flange), panda_hand_joint, panda_hand_tcp_joint (fixed), panda_finger_joint1 and
  panda_finger_joint2 (prismatic, the second a mimic of the first). They follow the naming of the
  Franka ROS description, so goal files written for ../shared/models/panda/panda.urdf run on
  this model unchanged; tests/default_model_test.cc checks that every frame of the two models
  agrees to 1e-9 m and rad at random configurations, and that limits and DOF order match.

  Kinematics only: no <visual> or <collision> (no meshes) and no <inertial>. Masses, centres of
  mass and inertias are not published kinematic parameters, so this model weighs nothing: goals
  on the centre of mass (support_polygon) need a model with masses, e.g. the shared panda.urdf.
-->
<robot name="panda">
  <link name="panda_link0"/>
  <link name="panda_link1"/>
  <link name="panda_link2"/>
  <link name="panda_link3"/>
  <link name="panda_link4"/>
  <link name="panda_link5"/>
  <link name="panda_link6"/>
  <link name="panda_link7"/>
  <link name="panda_link8"/>
  <link name="panda_hand"/>
  <link name="panda_hand_tcp"/>
  <link name="panda_leftfinger"/>
  <link name="panda_rightfinger"/>

  <!-- Joints 1-7: origin from [DH], limits from [LIM]. -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>

  <!-- The flange, d = 0.107 m [DH]. -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>

  <!-- The Franka Hand on the flange, rotated by -pi/4 about z; its TCP 0.1034 m further [EE]. -->
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>

  <!-- The fingers: 0 .. 0.04 m each along +-y of the hand, the right one mimicking the left
       [HAND]; their origin 0.0584 m along z [REF]. -->
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="70"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="70"/>
    <mimic joint="panda_finger_joint1" multiplier="1" offset="0"/>
  </joint>
</robot>
